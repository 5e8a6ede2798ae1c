//! `huntmap trace`: a two-parameter curve of special points traced by pseudo-arclength
//! continuation in the plane. Kinds: `hopf` (the centred equilibrium's Hopf curve, v_L
//! against a second parameter) and `grazing` (a wheelset's grazing on the period-1 family, in
//! (v, second parameter)).

use crate::output::{ensure_dir, f, Csv};
use crate::params::ParamArgs;
use clap::Args;
use huntmap_analysis::curves::{
    bogie_grazing_curve, bogie_hopf_curve, bogie_singular_curve, Singular,
};
use huntmap_model::Param;
use huntmap_plot::{save_figure, Figure, Series};
use std::path::PathBuf;

#[derive(Args, Debug)]
#[command(allow_negative_numbers = true)]
pub struct TraceArgs {
    /// The curve's kind: hopf (the Hopf curve of the centred equilibrium in (axis, v)),
    /// grazing (where a wheelset's flange contacts change on the period-1 family, in (v, axis)),
    /// or the instability search's fold (nonlinear critical speed), pitchfork (symmetry
    /// breaking) or period-doubling (instability speed), each in (v, axis).
    #[arg(long, default_value = "hopf")]
    pub kind: String,
    /// Grazing: the wheelset (1, 2, 3).
    #[arg(long, default_value_t = 1)]
    pub wheelset: usize,
    /// Grazing: the period-1 attractor is found by simulation at this speed [m/s] and followed
    /// in v (towards --v-dir) to the wheelset's first grazing, which seeds the curve.
    #[arg(long, default_value_t = 111.67)]
    pub v_start: f64,
    /// Grazing: up or down from --v-start.
    #[arg(long, default_value = "down")]
    pub v_dir: String,
    /// The second parameter (K_py, K_px, mu, lambda, ...); the first is v.
    #[arg(long)]
    pub axis: String,
    /// The curve is seeded at this value of --axis and traced towards --to.
    #[arg(long)]
    pub from: f64,
    /// The end of the traced range of --axis.
    #[arg(long)]
    pub to: f64,
    /// Speeds searched for the seed and kept in the plane [m/s], e.g. 20,400.
    #[arg(long, default_value = "20,400")]
    pub v_range: String,
    #[command(flatten)]
    pub params: ParamArgs,
    /// Print the curve as JSON.
    #[arg(long)]
    pub json: bool,
    /// Output directory (curves.csv, curve.png/svg).
    #[arg(long)]
    pub out: PathBuf,
}

pub fn run(a: &TraceArgs) -> Result<(), String> {
    let base = a.params.resolve()?;
    let singular = match a.kind.as_str() {
        "fold" => Some(Singular::Fold),
        "pitchfork" => Some(Singular::Pitchfork),
        "period-doubling" => Some(Singular::PeriodDoubling),
        "hopf" | "grazing" => None,
        other => {
            return Err(format!(
                "--kind {other:?}: expected hopf, grazing, fold, pitchfork or period-doubling"
            ))
        }
    };
    let axis = Param::from_name(&a.axis).map_err(|e| format!("--axis: {e}"))?;
    axis.check(a.from).map_err(|e| format!("--from: {e}"))?;
    axis.check(a.to).map_err(|e| format!("--to: {e}"))?;
    if a.from == a.to {
        return Err(format!("--to = {} equals --from: nothing to trace", a.to));
    }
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
    ensure_dir(&a.out)?;
    if a.kind == "grazing" {
        return grazing(a, base, axis, (vr[0], vr[1]));
    }
    if let Some(kind) = singular {
        return singular_curve(a, base, axis, kind, (vr[0], vr[1]));
    }
    let started = std::time::Instant::now();
    let c = bogie_hopf_curve(&base, axis, (a.from, a.to), (vr[0], vr[1]))?;
    let name = axis.name();
    let mut csv = Csv::new(&[name, "v_linear", "frequency_hz"]);
    for q in &c.points {
        csv.row([f(q.p1), f(q.p2), f(q.omega / (2.0 * std::f64::consts::PI))]);
    }
    csv.write(&a.out.join("curves.csv"))?;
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
    save_figure(&fig, &a.out.join("curve")).map_err(|e| e.to_string())?;
    if a.json {
        crate::say!(
            "{}",
            serde_json::to_string_pretty(&c).map_err(|e| e.to_string())?
        );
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
    mut base: huntmap_model::Params,
    axis: Param,
    v_range: (f64, f64),
) -> Result<(), String> {
    if !(1..=3).contains(&a.wheelset) {
        return Err(format!("--wheelset {}: expected 1, 2 or 3", a.wheelset));
    }
    let dir = match a.v_dir.as_str() {
        "up" => 1.0,
        "down" => -1.0,
        other => return Err(format!("--v-dir {other:?}: expected up or down")),
    };
    base.set(axis, a.from).map_err(|e| format!("--from: {e}"))?;
    let started = std::time::Instant::now();
    let (v_seed, c) =
        bogie_grazing_curve(&base, axis, a.to, a.wheelset - 1, (a.v_start, dir), v_range)?;
    let pts: Vec<(f64, f64)> = c.points.iter().map(|q| (q.p1, q.p2)).collect();
    let what = format!("grazing of wheelset {}", a.wheelset);
    write_v_curve(a, axis, &what, v_seed, &pts, &c.end, started)
}

fn singular_curve(
    a: &TraceArgs,
    mut base: huntmap_model::Params,
    axis: Param,
    kind: Singular,
    v_range: (f64, f64),
) -> Result<(), String> {
    base.set(axis, a.from).map_err(|e| format!("--from: {e}"))?;
    let started = std::time::Instant::now();
    let (v_seed, c) = bogie_singular_curve(&base, axis, a.to, kind, v_range)?;
    let pts: Vec<(f64, f64)> = c.points.iter().map(|q| (q.p1, q.p2)).collect();
    write_v_curve(a, axis, &a.kind, v_seed, &pts, &c.end, started)
}

/// Writes a curve (v, axis) seeded at v_seed: curves.csv, curve.png/svg, and the JSON or the
/// one-line summary.
fn write_v_curve(
    a: &TraceArgs,
    axis: Param,
    what: &str,
    v_seed: f64,
    pts: &[(f64, f64)],
    end: &str,
    started: std::time::Instant,
) -> Result<(), String> {
    let name = axis.name();
    let mut csv = Csv::new(&["v", name]);
    for &(v, p) in pts {
        csv.row([f(v), f(p)]);
    }
    csv.write(&a.out.join("curves.csv"))?;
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
    save_figure(&fig, &a.out.join("curve")).map_err(|e| e.to_string())?;
    if a.json {
        crate::say!(
            "{}",
            serde_json::to_string_pretty(&serde_json::json!({ "kind": a.kind, "seed_v": v_seed, "points": pts.iter().map(|&(v, p)| serde_json::json!({"v": v, name: p})).collect::<Vec<_>>(), "end": end }))
                .map_err(|e| e.to_string())?
        );
    } else {
        crate::say!(
            "{what} (seed v = {v_seed:.6} at {name} = {}): {} points to {name} = {} in {:.1} s, ended: {end}",
            a.from,
            pts.len(),
            pts.last().map_or(f64::NAN, |q| q.1),
            started.elapsed().as_secs_f64(),
        );
    }
    Ok(())
}
