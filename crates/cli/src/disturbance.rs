//! `huntmap disturbance`: the smallest disturbance that starts hunting, at one speed or along
//! the speed axis, beside the unstable period-1 orbit that separates the two basins.

use crate::output::{f, opt, AxisCurve, Csv};
use crate::params::ParamArgs;
use clap::Args;
use huntmap_analysis::disturbance::{
    self as dist, disturbance, disturbance_curve, Disturbance, DisturbanceCurveRequest,
    DisturbanceSettings, Family,
};
use huntmap_model::error::short;
use huntmap_model::Param;
use serde::Serialize;

#[derive(Args, Debug)]
#[command(allow_negative_numbers = true)]
#[command(mut_arg("axis", |a| a.help("Trace A_min along this axis (only `v`)")))]
#[command(mut_arg("from", |a| a.help("First speed of --axis v [m/s]")))]
#[command(mut_arg("to", |a| a.help("Last speed of --axis v [m/s]")))]
#[command(mut_arg("points", |a| a.help("Speeds of --axis v, from --from to --to").required(false).default_value("21")))]
#[command(mut_arg("out", |a| a.help("Output directory (JSON, CSV and plot; required with --axis)")))]
#[command(mut_arg("force", |a| a.help("Replace the results of another command in --out")))]
pub struct DisturbanceArgs {
    #[command(flatten)]
    pub params: ParamArgs,
    /// Forward speed [m/s] (one speed; or --axis v with --from and --to).
    #[arg(long)]
    pub v: Option<f64>,
    /// The disturbance: `leading` (y_w1 = A), `wheelsets` (y_w1 = y_w2 = y_w3 = A), `bogie`
    /// (y_w1..3 = y_t = A), `velocity` (ydot_w1 = A), `mode` (the least damped linear mode,
    /// max |y_wi| = A) or `direction` (A times the state vector of --direction).
    #[arg(long, default_value = dist::DEFAULT_FAMILY)]
    pub family: String,
    /// With --family direction: the state vector, e.g. y_w1=1,psi_w1=0.002 (names of Eq.(13)).
    #[arg(long)]
    pub direction: Option<String>,
    /// Narrow the amplitude bracket to this relative width.
    #[arg(long, default_value_t = dist::DEFAULT_REL_TOL)]
    pub rel_tol: f64,
    /// Ratio of the walk that brackets the first hunting amplitude.
    #[arg(long, default_value_t = dist::DEFAULT_RATIO)]
    pub ratio: f64,
    /// Simulations allowed per speed.
    #[arg(long, default_value_t = dist::DEFAULT_MAX_SIMULATIONS)]
    pub max_simulations: usize,
    /// Largest amplitude tried (default: 3 eta for a displacement, 4 times the unstable orbit's
    /// extent otherwise).
    #[arg(long)]
    pub max_amplitude: Option<f64>,
    /// Simulated time after which a motion that neither returns nor hunts is undecided [s].
    #[arg(long, default_value_t = dist::DEFAULT_CAP)]
    pub cap: f64,
    /// Skip the two simulations started on the unstable orbit (shrunk and grown by 5 %).
    #[arg(long)]
    pub no_orbit_check: bool,
    #[command(flatten)]
    pub curve: AxisCurve,
    /// Print JSON.
    #[arg(long)]
    pub json: bool,
}

fn settings(a: &DisturbanceArgs) -> Result<DisturbanceSettings, String> {
    let s = DisturbanceSettings {
        rel_tol: a.rel_tol,
        ratio: a.ratio,
        max_simulations: a.max_simulations,
        max_amplitude: a.max_amplitude,
        cap: a.cap,
        orbit_check: !a.no_orbit_check && a.curve.axis.is_none(),
        ..DisturbanceSettings::default()
    };
    s.validate().map_err(|e| e.text(flag))?;
    Ok(s)
}

/// The flag of a setting or input named by its field (`max_amplitude`: `--max-amplitude`).
fn flag(field: &str) -> String {
    format!("--{}", field.replace('_', "-"))
}

/// An answer as the command writes it (JSON): its fields, then its notes worded with the flags.
#[derive(Serialize)]
struct Written<'a> {
    #[serde(flatten)]
    r: &'a Disturbance,
    notes: Vec<String>,
}

fn written(r: &Disturbance) -> Written<'_> {
    Written {
        r,
        notes: r.notes.iter().map(|n| n.text(flag)).collect(),
    }
}

/// The speed range of the model, checked as the other commands check v.
fn check_speed(a: &DisturbanceArgs, name: &str, v: f64) -> Result<(), String> {
    a.params
        .check(Param::v, v)
        .map_err(|e| format!("{name}: {e}"))
}

pub fn run(a: &DisturbanceArgs) -> Result<(), String> {
    let p = a.params.resolve()?;
    let family = Family::parse(&a.family, a.direction.as_deref()).map_err(|e| e.text(flag))?;
    let s = settings(a)?;
    if let Some(axis) = &a.curve.axis {
        if axis != "v" {
            return Err(format!(
                "--axis {axis:?}: only v (map A_min over other planes with a scan file, objective = \"disturbance\")"
            ));
        }
        if a.v.is_some() {
            return Err("--v and --axis v exclude each other".into());
        }
        return curve(a, &p, &family, &s);
    }
    let v = a.v.ok_or("give --v (one speed) or --axis v --from --to")?;
    check_speed(a, "--v", v)?;
    let claim = a.curve.output.claim("disturbance")?;
    let r = disturbance(&p, v, &family, &s)?;
    if let Some((out, _)) = &claim {
        crate::output::write_json(&out.join("disturbance.json"), &written(&r))?;
        separatrix_picture(out, &p, &family, &r)?;
        crate::output::write_run_meta(out, "disturbance")?;
    }
    drop(claim);
    if a.json {
        crate::output::print_json(&written(&r))?;
    } else {
        print_one(&r);
    }
    Ok(())
}

/// `separatrix.png`: y_w1(t) from the two ends of the bracket (a), and from the unstable orbit
/// shrunk and grown by the orbit check's delta (b).
fn separatrix_picture(
    out: &std::path::Path,
    p: &huntmap_model::Params,
    family: &Family,
    r: &Disturbance,
) -> Result<(), String> {
    use huntmap_plot::{save_panels, Figure, Series};
    let (Some(sep), Some(sides)) = (&r.separatrix, dist::basin_sides(p, family, r)?) else {
        return Ok(());
    };
    let delta = sides.delta;
    // What the orbit check found (the pictures simulate the same starts).
    let (inside, outside) = r
        .orbit_check
        .as_ref()
        .map_or(("-", "-"), |c| (c.inside.name(), c.outside.name()));
    let (ab, cd) = (&sides.bracket, &sides.orbit);
    let mm = |v: &[(f64, f64)]| v.iter().map(|(t, y)| (*t, y * 1e3)).collect::<Vec<_>>();
    let (lo, hi) = (r.bracket.0.unwrap_or(0.0), r.bracket.1.unwrap_or(0.0));
    let u = if r.unit == "m" { 1e3 } else { 1.0 };
    let unit = if r.unit == "m" { " mm" } else { "" };
    // The hunting trajectory first, the returning one over it.
    let a = Figure::new(
        &format!("{}: the bracket of A_min", family.name()),
        "t [s]",
        "y_w1 [mm]",
    )
    .with_series(
        Series::line(mm(&ab[1]))
            .with_label(format!("A = {:.3}{unit}: hunting", hi * u))
            .with_color((200, 40, 40)),
    )
    .with_series(
        Series::line(mm(&ab[0]))
            .with_label(format!("A = {:.3}{unit}: centred", lo * u))
            .with_color((20, 60, 200)),
    );
    let b = Figure::new(
        &format!(
            "the unstable orbit (extent {:.3}{unit}), scaled",
            sep.extent * u
        ),
        "t [s]",
        "y_w1 [mm]",
    )
    .with_series(
        Series::line(mm(&cd[1]))
            .with_label(format!("{:.2} x orbit: {outside}", 1.0 + delta))
            .with_color((200, 40, 40)),
    )
    .with_series(
        Series::line(mm(&cd[0]))
            .with_label(format!("{:.2} x orbit: {inside}", 1.0 - delta))
            .with_color((20, 60, 200)),
    );
    save_panels(
        &[a, b],
        1,
        &format!("v = {} m/s: the two sides of the basin boundary", r.v),
        &out.join("separatrix"),
    )
    .map_err(|e| e.to_string())?;
    Ok(())
}

/// The one-line summary of an answer.
fn summary(r: &Disturbance) -> String {
    let u = if r.unit.is_empty() {
        String::new()
    } else {
        format!(" {}", r.unit)
    };
    let fold = r
        .v_fold
        .map(|f| format!("{f:.4}"))
        .unwrap_or_else(|| "-".into());
    let band = format!("fold {fold} m/s, v_L {:.4} m/s", r.v_linear);
    match r.status.as_str() {
        "zero-above-linear-critical" => format!(
            "v = {} m/s: A_min = 0 (above v_L: the centred state is unstable; {band})",
            r.v
        ),
        "none-below-fold" => format!(
            "v = {} m/s: no A_min (below the fold of period-1 hunting; {band})",
            r.v
        ),
        "not-reached" => format!(
            "v = {} m/s: no hunting up to A = {:.4e}{u} ({band})",
            r.v, r.a_max
        ),
        _ => {
            let (lo, hi) = r.bracket;
            let class = r
                .class_reached
                .as_ref()
                .map(|c| format!(", reaches {}", c.join(" / ")))
                .unwrap_or_default();
            let sep = r
                .separatrix
                .as_ref()
                .map(|s| format!(", separatrix extent {:.4e}{u}", s.extent))
                .unwrap_or_default();
            format!(
                "v = {} m/s: A_min = {:.4e}{u} in [{}, {}]{class}{sep}; {} simulations ({band})",
                r.v,
                r.a_min.unwrap_or(f64::NAN),
                lo.map(|a| format!("{a:.4e}")).unwrap_or("-".into()),
                hi.map(|a| format!("{a:.4e}")).unwrap_or("-".into()),
                r.simulations
            )
        }
    }
}

fn print_one(r: &Disturbance) {
    crate::say!("{}", summary(r));
    crate::say!("disturbance: {}", r.family_description);
    if let Some(sep) = &r.separatrix {
        crate::say!(
            "unstable period-1 orbit at {} m/s: period {:.5} s, max |y_wi| {:.3} mm, extent along the disturbance {:.4e}, multiplier {:.4}; A_min / extent = {}",
            sep.v,
            sep.period,
            sep.amplitude * 1e3,
            sep.extent,
            sep.multiplier,
            opt(r.ratio_to_separatrix.map(|x| format!("{x:.3}")))
        );
    }
    if let Some(c) = &r.orbit_check {
        crate::say!(
            "started on the unstable orbit scaled by 1 -/+ {}: {} / {}",
            c.delta,
            c.inside.name(),
            c.outside.name()
        );
    }
    for t in &r.trials {
        crate::say!(
            "  A = {:.5e}: {} after {:.0} s",
            t.amplitude,
            t.fate.name(),
            t.t
        );
    }
    for n in &r.notes {
        crate::say!("note: {}", n.text(flag));
    }
}

/// `--axis v`: A_min over a speed range (one continuation, the speeds in parallel), CSV, JSON
/// and a plot with the fold and v_L marked.
fn curve(
    a: &DisturbanceArgs,
    p: &huntmap_model::Params,
    family: &Family,
    s: &DisturbanceSettings,
) -> Result<(), String> {
    let (from, to) = a
        .curve
        .range("--axis v", |flag, v| check_speed(a, flag, v))?;
    if to <= from {
        return Err(format!(
            "--to = {} must exceed --from = {}",
            short(to),
            short(from)
        ));
    }
    let (speeds, out, _claim) = a.curve.values_into("disturbance", (from, to))?;
    let started = std::time::Instant::now();
    let req = DisturbanceCurveRequest {
        // The family continued to the range's top as given.
        v_top: to,
        settings: s.clone(),
        ..DisturbanceCurveRequest::new(p.clone(), family.clone(), speeds.clone())
    };
    let curve = disturbance_curve(&req)?;
    let b = &curve.band;
    let results: Vec<Result<Disturbance, String>> = curve
        .results
        .into_iter()
        .map(|r| r.map_err(String::from))
        .collect();
    let mut csv = Csv::new(&[
        "v",
        "status",
        "a_min",
        "a_lo",
        "a_hi",
        "class_w1",
        "class_w2",
        "class_w3",
        "separatrix_extent",
        "separatrix_max_abs_y",
        "separatrix_period",
        "simulations",
        "error",
    ]);
    let mut rows = vec![];
    for (v, r) in speeds.iter().zip(&results) {
        match r {
            Ok(r) => {
                let c = r.class_reached.clone().unwrap_or_default();
                let sep = r.separatrix.as_ref();
                csv.row([
                    f(*v),
                    r.status.clone(),
                    opt(r.a_min.map(f)),
                    opt(r.bracket.0.map(f)),
                    opt(r.bracket.1.map(f)),
                    c.first().cloned().unwrap_or_default(),
                    c.get(1).cloned().unwrap_or_default(),
                    c.get(2).cloned().unwrap_or_default(),
                    opt(sep.map(|x| f(x.extent))),
                    opt(sep.map(|x| f(x.amplitude))),
                    opt(sep.map(|x| f(x.period))),
                    r.simulations.to_string(),
                    String::new(),
                ]);
                rows.push(serde_json::to_value(written(r)).map_err(|e| e.to_string())?);
            }
            Err(e) => {
                let mut cells = vec![f(*v), "error".into()];
                cells.extend(std::iter::repeat_n(String::new(), 10));
                cells.push(e.replace(',', ";"));
                csv.row(cells);
                rows.push(serde_json::json!({ "v": v, "error": e }));
            }
        }
    }
    csv.write(&out.join("disturbance.csv"))?;
    let json = serde_json::json!({
        "family": family.name(),
        "family_description": family.describe(),
        "unit": family.unit(),
        "v_linear": b.v_linear,
        "v_fold": b.v_fold,
        "speeds": rows,
    });
    crate::output::write_json(&out.join("disturbance.json"), &json)?;
    plot(out, family, b, &speeds, &results)?;
    crate::output::write_run_meta(out, "disturbance")?;
    if a.json {
        crate::output::print_json(&json)?;
    } else {
        for r in &results {
            match r {
                Ok(r) => crate::say!("{}", summary(r)),
                Err(e) => crate::say!("error: {e}"),
            }
        }
        crate::say!(
            "{} speeds in {:.1} s, written to {}",
            speeds.len(),
            started.elapsed().as_secs_f64(),
            out.display()
        );
    }
    Ok(())
}

fn plot(
    out: &std::path::Path,
    family: &Family,
    b: &huntmap_analysis::disturbance::Band,
    speeds: &[f64],
    results: &[Result<Disturbance, String>],
) -> Result<(), String> {
    use huntmap_plot::{save_figure, Figure, Series};
    // Displacements in mm, velocities in mm/s.
    let (scale, unit) = match family.unit() {
        "m" => (1e3, "mm"),
        "m/s" => (1e3, "mm/s"),
        _ => (1.0, "of the direction"),
    };
    let ok: Vec<&Disturbance> = results.iter().filter_map(|r| r.as_ref().ok()).collect();
    let a_min: Vec<(f64, f64)> = ok
        .iter()
        .filter_map(|r| r.a_min.map(|a| (r.v, a * scale)))
        .collect();
    let extent: Vec<(f64, f64)> = ok
        .iter()
        .filter_map(|r| r.separatrix.as_ref().map(|s| (r.v, s.extent * scale)))
        .collect();
    let none: Vec<(f64, f64)> = ok
        .iter()
        .filter(|r| r.status == "not-reached")
        .map(|r| (r.v, r.a_max * scale))
        .collect();
    let top = a_min
        .iter()
        .chain(&extent)
        .chain(&none)
        .map(|p| p.1)
        .fold(0.0, f64::max)
        .max(1e-9)
        * 1.1;
    let mut fig = Figure::new(
        &format!("A_min: {}", family.describe()),
        "v [m/s]",
        &format!("A [{unit}]"),
    )
    .with_x_range(speeds[0], speeds[speeds.len() - 1])
    .with_y_range(0.0, top);
    fig.series.push(
        Series::line(a_min.clone())
            .with_label("A_min (simulation, bisection)")
            .with_color((200, 40, 40)),
    );
    fig.series
        .push(Series::markers(a_min, 5).with_color((200, 40, 40)));
    fig.series.push(
        Series::dashed(extent)
            .with_label("unstable period-1 orbit: extent along the disturbance")
            .with_color((20, 60, 200)),
    );
    if !none.is_empty() {
        fig.series.push(
            Series::markers(none, 6)
                .with_label("no hunting up to the largest amplitude tried")
                .with_color((90, 90, 90)),
        );
    }
    if let Some(fold) = b.v_fold {
        fig.series.push(
            Series::dashed(vec![(fold, 0.0), (fold, top)])
                .with_label(format!("fold (nonlinear critical) {fold:.2} m/s"))
                .with_color((20, 120, 40)),
        );
    }
    fig.series.push(
        Series::line(vec![(b.v_linear, 0.0), (b.v_linear, top)])
            .with_label(format!("v_L {:.2} m/s", b.v_linear))
            .with_color((0, 0, 0)),
    );
    save_figure(&fig, &out.join("disturbance")).map_err(|e| e.to_string())?;
    Ok(())
}
