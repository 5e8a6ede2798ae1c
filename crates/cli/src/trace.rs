//! `huntmap trace`: a two-parameter curve of special points traced by pseudo-arclength
//! continuation in the plane. Kinds: `hopf` (the centred equilibrium's Hopf curve, v_L
//! against a second parameter) and `grazing` (a wheelset's grazing on the period-1 family, in
//! (v, second parameter)), and the fold, pitchfork and period-doubling curves of the instability
//! search. `--from results/<scan>` seeds the curves from a scan's boundaries instead
//! (`trace_scan`).

use crate::output::{f, Csv, OptionalOutDir};
use crate::params::ParamArgs;
use clap::Args;
use huntmap_analysis::curves::{
    bogie_grazing_curve, bogie_hopf_curve, bogie_ns_curve, bogie_ns_seed, bogie_singular_curve,
    Singular, SingularSeed,
};
use huntmap_model::Param;
use huntmap_plot::{save_figure, Figure, Series};
use std::path::PathBuf;

#[derive(Args, Debug)]
#[command(allow_negative_numbers = true)]
#[command(mut_arg("out", |a| {
    a.help(
        "Output directory (curves.csv, curve.png/svg); with --from a scan it defaults to the \
         scan's directory",
    )
}))]
#[command(mut_arg("force", |a| {
    a.help(
        "Replace the results of another command (a scan, a diagram) in --out (not needed for \
         --from, whose curves are drawn beside the scan's own maps)",
    )
}))]
pub struct TraceArgs {
    /// The curve's kind: hopf (the Hopf curve of the centred equilibrium in (axis, v)),
    /// grazing (where a wheelset's flange contacts change on the period-1 family, in (v, axis)),
    /// or the instability search's fold (nonlinear critical speed), pitchfork (symmetry
    /// breaking) or period-doubling (instability speed), each in (v, axis), or neimark-sacker
    /// (the first torus bifurcation on the period-1 family followed from --v-start).
    /// With --from a scan: all (default) or one of these kinds.
    #[arg(long)]
    pub kind: Option<String>,
    /// Grazing: the wheelset (1, 2, 3; default 1). With --from a scan: only this wheelset's
    /// grazing boundaries (default: every mapped wheelset).
    #[arg(long)]
    pub wheelset: Option<usize>,
    /// Grazing, neimark-sacker: the period-1 attractor is found by simulation at this speed
    /// [m/s] and followed in v (towards --v-dir) to the first such point (for grazing, of the
    /// wheelset), which seeds the curve.
    #[arg(long, default_value_t = 111.67)]
    pub v_start: f64,
    /// Grazing: up or down from --v-start.
    #[arg(long, default_value = "down")]
    pub v_dir: String,
    /// The second parameter (K_py, K_px, mu, lambda, ...); the first is v. With --from a scan:
    /// the scan's line parameter (may be left out).
    #[arg(long)]
    pub axis: Option<String>,
    /// The curve is seeded at this value of --axis and traced towards --to; or a scan's result
    /// directory (with map.bin, ramped in v): the curves are seeded from its boundaries, traced
    /// across its range and drawn over its region maps.
    #[arg(long, required_unless_present = "seed")]
    pub from: Option<String>,
    /// A seed point given by hand, e.g. v=115,K_py=6e6: the second parameter is the axis and
    /// its value the start of the curve (instead of --axis and --from); the attractor at v
    /// (from y_w1 = 5 mm) is followed in --v-dir to the first point of --kind (for fold,
    /// pitchfork and period-doubling too, instead of the instability search's point).
    #[arg(long, conflicts_with_all = ["from", "axis"])]
    pub seed: Option<String>,
    /// The end of the traced range of --axis (not with --from a scan).
    #[arg(long)]
    pub to: Option<f64>,
    /// With --from a scan: trace at most this many boundary groups.
    #[arg(long, default_value_t = 12)]
    pub max_curves: usize,
    /// Speeds searched for the seed and kept in the plane [m/s], e.g. 20,400.
    #[arg(long, default_value = "20,400")]
    pub v_range: String,
    #[command(flatten)]
    pub params: ParamArgs,
    /// Print the curve as JSON.
    #[arg(long)]
    pub json: bool,
    #[command(flatten)]
    pub output: OptionalOutDir,
}

/// The traced range of --axis: --from's number and --to.
struct Range {
    axis: Param,
    from: f64,
    to: f64,
    out: PathBuf,
    /// --seed's speed.
    v_seed: Option<f64>,
}

/// --seed v=..,AXIS=..: (axis, v, axis value).
fn parse_seed(text: &str) -> Result<(Param, f64, f64), String> {
    let bad = || format!("--seed {text:?}: expected v=SPEED,PARAM=VALUE, e.g. v=115,K_py=6e6");
    let mut v = None;
    let mut other = None;
    for part in text.split(',') {
        let (k, x) = part.split_once('=').ok_or_else(bad)?;
        let x: f64 = x.trim().parse().map_err(|_| bad())?;
        let p = Param::from_name(k.trim()).map_err(|e| format!("--seed: {e}"))?;
        p.check(x).map_err(|e| format!("--seed: {e}"))?;
        if p == Param::v {
            v = Some(x);
        } else if other.replace((p, x)).is_some() {
            return Err(bad());
        }
    }
    match (v, other) {
        (Some(v), Some((p, x))) => Ok((p, v, x)),
        _ => Err(bad()),
    }
}

pub fn run(a: &TraceArgs) -> Result<(), String> {
    let vr: Vec<f64> = a
        .v_range
        .split(',')
        .map(|s| s.trim().parse::<f64>())
        .collect::<Result<_, _>>()
        .map_err(|_| {
            format!(
                "--v-range {:?}: expected two speeds, e.g. 20,400",
                a.v_range
            )
        })?;
    if vr.len() != 2 || !(vr[0] > 0.0 && vr[1] > vr[0] && vr[1].is_finite()) {
        return Err(format!(
            "--v-range {:?}: expected two increasing positive speeds, e.g. 20,400",
            a.v_range
        ));
    }
    let hand = a.seed.as_deref().map(parse_seed).transpose()?;
    let from_text = a.from.clone().unwrap_or_default();
    let from = match (hand, from_text.trim().parse::<f64>()) {
        (Some((_, _, value)), _) => value,
        (None, Ok(x)) => x,
        (None, Err(_)) => {
            let dir = std::path::Path::new(&from_text);
            if !dir.is_dir() {
                return Err(format!(
                    "--from {from_text:?}: neither a number nor a scan's result directory"
                ));
            }
            if a.to.is_some() {
                return Err(
                    "--to: with --from a scan the scan's range is traced; leave --to out".into(),
                );
            }
            return crate::trace_scan::run(
                &crate::trace_scan::FromScan {
                    axis: a.axis.as_deref(),
                    kind: a.kind.as_deref(),
                    wheelset: a.wheelset,
                    out: a.output.out.as_deref(),
                    max_curves: a.max_curves,
                },
                dir,
                (vr[0], vr[1]),
            );
        }
    };
    let base = a.params.resolve()?;
    let kind = a.kind.as_deref().unwrap_or("hopf");
    let singular = match kind {
        "fold" => Some(Singular::Fold),
        "pitchfork" => Some(Singular::Pitchfork),
        "period-doubling" => Some(Singular::PeriodDoubling),
        "hopf" | "grazing" | "neimark-sacker" => None,
        other => {
            return Err(format!(
                "--kind {other:?}: expected hopf, grazing, fold, pitchfork, period-doubling or neimark-sacker"
            ))
        }
    };
    let axis = match hand {
        Some((axis, _, _)) => axis,
        None => {
            let axis_name = a
                .axis
                .as_deref()
                .ok_or("--axis: required (the second parameter)")?;
            Param::from_name(axis_name).map_err(|e| format!("--axis: {e}"))?
        }
    };
    let to = a.to.ok_or("--to: required (the end of the traced range)")?;
    a.params
        .check(axis, from)
        .map_err(|e| format!("--from: {e}"))?;
    a.params.check(axis, to).map_err(|e| format!("--to: {e}"))?;
    if from == to {
        return Err(format!("--to = {to} equals --from: nothing to trace"));
    }
    let (out, _claim) = a
        .output
        .claim("trace")?
        .ok_or("--out: required (the output directory)")?;
    let r = Range {
        axis,
        from,
        to,
        out: out.to_path_buf(),
        v_seed: hand.map(|h| h.1),
    };
    if kind == "grazing" {
        return grazing(a, &r, base, (vr[0], vr[1]));
    }
    if kind == "neimark-sacker" {
        return neimark_sacker(a, &r, base, (vr[0], vr[1]));
    }
    if let Some(k) = singular {
        return singular_curve(a, &r, base, k, (vr[0], vr[1]));
    }
    let started = std::time::Instant::now();
    let c = bogie_hopf_curve(&base, r.axis, (r.from, r.to), (vr[0], vr[1]))?;
    let axis = r.axis;
    let name = axis.name();
    let mut csv = Csv::new(&[name, "v_linear", "frequency_hz"]);
    for q in &c.points {
        csv.row([f(q.p1), f(q.p2), f(q.omega / (2.0 * std::f64::consts::PI))]);
    }
    csv.write(&r.out.join("curves.csv"))?;
    crate::output::write_run_meta(&r.out, "trace")?;
    let (scale, unit) = axis.display();
    let mut fig = Figure::new(
        &format!("Hopf curve of the centred equilibrium in ({name}, v)"),
        &format!("{name} [{unit}]"),
        "v_L [m/s]",
    );
    fig.series.push(
        Series::line(c.points.iter().map(|q| (q.p1 * scale, q.p2)).collect())
            .with_label("Hopf (linear critical speed)")
            .with_color((20, 60, 200)),
    );
    save_figure(&fig, &r.out.join("curve")).map_err(|e| e.to_string())?;
    if a.json {
        crate::output::print_json(&c)?;
    } else {
        crate::say!(
            "Hopf curve: {} points, {name} = {} .. {} in {:.2} s, ended: {}",
            c.points.len(),
            c.points.first().map_or(f64::NAN, |q| q.p1),
            c.points.last().map_or(f64::NAN, |q| q.p1),
            started.elapsed().as_secs_f64(),
            c.end
        );
    }
    Ok(())
}

fn grazing(
    a: &TraceArgs,
    r: &Range,
    mut base: huntmap_model::Params,
    v_range: (f64, f64),
) -> Result<(), String> {
    let axis = r.axis;
    let wheelset = a.wheelset.unwrap_or(1);
    if !(1..=3).contains(&wheelset) {
        return Err(format!("--wheelset {wheelset}: expected 1, 2 or 3"));
    }
    let dir = v_direction(&a.v_dir)?;
    base.set(axis, r.from).map_err(|e| format!("--from: {e}"))?;
    let started = std::time::Instant::now();
    let (v_seed, c) = bogie_grazing_curve(
        &base,
        axis,
        r.to,
        wheelset - 1,
        (r.v_seed.unwrap_or(a.v_start), dir),
        v_range,
    )?;
    let pts: Vec<(f64, f64)> = c.points.iter().map(|q| (q.p1, q.p2)).collect();
    let what = format!("grazing of wheelset {wheelset}");
    write_v_curve(a, r, &what, v_seed, &pts, &c.end, started)
}

fn neimark_sacker(
    a: &TraceArgs,
    r: &Range,
    mut base: huntmap_model::Params,
    v_range: (f64, f64),
) -> Result<(), String> {
    let dir = v_direction(&a.v_dir)?;
    base.set(r.axis, r.from)
        .map_err(|e| format!("--from: {e}"))?;
    let started = std::time::Instant::now();
    let (seed, symmetric) = bogie_ns_seed(&base, (r.v_seed.unwrap_or(a.v_start), dir), v_range)?;
    let c = bogie_ns_curve(&base, r.axis, r.to, &seed, symmetric, v_range)?;
    let pts: Vec<(f64, f64)> = c.points.iter().map(|q| (q.p1, q.p2)).collect();
    write_v_curve(a, r, "neimark-sacker", seed.param, &pts, &c.end, started)
}

fn singular_curve(
    a: &TraceArgs,
    r: &Range,
    mut base: huntmap_model::Params,
    kind: Singular,
    v_range: (f64, f64),
) -> Result<(), String> {
    base.set(r.axis, r.from)
        .map_err(|e| format!("--from: {e}"))?;
    let started = std::time::Instant::now();
    let seed = match r.v_seed {
        None => SingularSeed::Instability,
        Some(v) => {
            base.set(Param::v, v).map_err(|e| format!("--seed: {e}"))?;
            SingularSeed::Family(v_direction(&a.v_dir)?)
        }
    };
    let (v_seed, c) = bogie_singular_curve(&base, r.axis, r.to, kind, seed, v_range)?;
    let pts: Vec<(f64, f64)> = c.points.iter().map(|q| (q.p1, q.p2)).collect();
    let what = a.kind.clone().unwrap_or_default();
    write_v_curve(a, r, &what, v_seed, &pts, &c.end, started)
}

/// --v-dir: +1 up, -1 down.
fn v_direction(d: &str) -> Result<f64, String> {
    match d {
        "up" => Ok(1.0),
        "down" => Ok(-1.0),
        other => Err(format!("--v-dir {other:?}: expected up or down")),
    }
}

/// Writes a curve (v, axis) seeded at v_seed: curves.csv, curve.png/svg, and the JSON or the
/// one-line summary.
fn write_v_curve(
    a: &TraceArgs,
    r: &Range,
    what: &str,
    v_seed: f64,
    pts: &[(f64, f64)],
    end: &(impl std::fmt::Display + serde::Serialize),
    started: std::time::Instant,
) -> Result<(), String> {
    let axis = r.axis;
    let name = axis.name();
    let mut csv = Csv::new(&["v", name]);
    for &(v, p) in pts {
        csv.row([f(v), f(p)]);
    }
    csv.write(&r.out.join("curves.csv"))?;
    crate::output::write_run_meta(&r.out, "trace")?;
    let (scale, unit) = axis.display();
    let mut fig = Figure::new(
        &format!("{what} on the period-1 family"),
        "v [m/s]",
        &format!("{name} [{unit}]"),
    );
    fig.series.push(
        Series::line(pts.iter().map(|&(v, p)| (v, p * scale)).collect())
            .with_label(what)
            .with_color((200, 40, 40)),
    );
    save_figure(&fig, &r.out.join("curve")).map_err(|e| e.to_string())?;
    if a.json {
        crate::output::print_json(
            &serde_json::json!({ "kind": what, "seed_v": v_seed, "points": pts.iter().map(|&(v, p)| serde_json::json!({"v": v, name: p})).collect::<Vec<_>>(), "end": end }),
        )?;
    } else {
        crate::say!(
            "{what} (seed v = {v_seed:.6} at {name} = {}): {} points to {name} = {} in {:.1} s, ended: {end}",
            r.from,
            pts.len(),
            pts.last().map_or(f64::NAN, |q| q.1),
            started.elapsed().as_secs_f64(),
        );
    }
    Ok(())
}
