//! `huntmap instability`: the instability speed of period-1 hunting in the paper's sense.

use crate::output::AxisCurve;
use crate::params::ParamArgs;
use clap::Args;
use huntmap_analysis::{instability, ramp_check, InstabilitySettings};
use huntmap_model::error::short;

#[derive(Args, Debug)]
#[command(allow_negative_numbers = true)]
#[command(mut_arg("axis", |a| a.help("Trace the instability speed along this parameter instead (K_py, K_px, mu, lambda, ...)")))]
#[command(mut_arg("from", |a| a.help("First value of --axis")))]
#[command(mut_arg("to", |a| a.help("Last value of --axis")))]
#[command(mut_arg("points", |a| a.help("Values of --axis, from --from to --to").required(false).default_value("9")))]
#[command(mut_arg("out", |a| a.help("Output directory of the --axis curve (CSV and plot)")))]
#[command(mut_arg("force", |a| a.help("Replace the results of another command (a scan, a diagram) in --out")))]
pub struct InstabilityArgs {
    #[command(flatten)]
    pub params: ParamArgs,
    /// Speed of the starting simulation [m/s] (default: tried near v_L).
    #[arg(long)]
    pub v_start: Option<f64>,
    /// Lowest speed followed [m/s].
    #[arg(long, default_value_t = 10.0)]
    pub v_min: f64,
    /// Highest speed followed [m/s].
    #[arg(long, default_value_t = 400.0)]
    pub v_max: f64,
    /// Skip the search for other period-1 families in the window.
    #[arg(long)]
    pub no_families: bool,
    /// Also ramp the simulation up and down across both speeds and compare.
    #[arg(long)]
    pub check: bool,
    /// Step of the --check ramp [m/s].
    #[arg(long, default_value_t = 0.1)]
    pub check_step: f64,
    /// Print JSON.
    #[arg(long)]
    pub json: bool,
    #[command(flatten)]
    pub curve: AxisCurve,
}

pub fn run(a: &InstabilityArgs) -> Result<(), String> {
    let p = a.params.resolve()?;
    for (name, v) in [
        ("--v-min", a.v_min),
        ("--v-max", a.v_max),
        ("--check-step", a.check_step),
    ] {
        if !(v.is_finite() && v > 0.0) {
            return Err(format!("{name} = {}: must be a positive number", short(v)));
        }
    }
    // Each check step is a simulation: below 1e-3 m/s the ramp would run for days.
    if !(1e-3..=10.0).contains(&a.check_step) {
        return Err(format!(
            "--check-step = {}: must lie in [1e-3, 10] m/s",
            short(a.check_step)
        ));
    }
    if a.v_max <= a.v_min {
        return Err(format!(
            "--v-max = {} must exceed --v-min = {}",
            a.v_max, a.v_min
        ));
    }
    if let Some(v) = a.v_start {
        if !(v.is_finite() && v >= a.v_min && v <= a.v_max) {
            return Err(format!("--v-start = {v}: must lie in [--v-min, --v-max]"));
        }
    }
    let s = InstabilitySettings {
        v_min: a.v_min,
        v_max: a.v_max,
        v_start: a.v_start,
        families: !a.no_families,
        ..InstabilitySettings::default()
    };
    if let Some(axis) = &a.curve.axis {
        // A curve's points list no other families (seconds each).
        let s = InstabilitySettings {
            families: false,
            ..s
        };
        return curve(a, &p, axis, &s);
    }
    let w0 = huntmap_ode::work();
    let r = instability(&p, &s)?;
    let w = huntmap_ode::work().since(w0);
    let check = if a.check {
        Some(ramp_check(&p, &r, a.check_step)?)
    } else {
        None
    };
    if a.json {
        let mut j = serde_json::to_value(&r).map_err(|e| e.to_string())?;
        // The work of the continuation (without the check): right-hand-side evaluations.
        j["rhs_evaluations"] = serde_json::to_value(w).map_err(|e| e.to_string())?;
        if let Some(c) = &check {
            j["check"] = serde_json::to_value(c).map_err(|e| e.to_string())?;
        }
        crate::output::print_json(&j)?;
        return Ok(());
    }
    let f = |v: Option<f64>| {
        v.map(|x| format!("{x:.4} m/s"))
            .unwrap_or_else(|| "none".into())
    };
    crate::say!("linear critical speed v_L            {:.4} m/s", r.v_linear);
    if let Some(v) = r.v_onset {
        crate::say!(
            "onset of hunting (up ramp)           {v:.4} m/s: {}",
            r.onset_class.join(" / ")
        );
    }
    if let Some(fam) = &r.family_used {
        crate::say!("family used                          {fam}");
    }
    crate::say!(
        "nonlinear critical speed (fold)      {}",
        f(r.v_nonlinear_critical)
    );
    crate::say!(
        "symmetry breaking (pitchfork)        {}",
        f(r.v_symmetry_breaking)
    );
    crate::say!(
        "instability speed of period 1        {} ({})",
        f(r.v_instability),
        r.instability_kind.as_deref().unwrap_or("-")
    );
    crate::say!(
        "located to                           {:.1e} m/s",
        r.precision
    );
    for o in &r.other_families {
        crate::say!(
            "other period-1 family ({}, found at {:.4} m/s from {}): stable from {:.4} ({}) to {:.4} m/s ({})",
            if o.symmetric { "symmetric" } else { "asymmetric" },
            o.found_at,
            o.found_from,
            o.stable_from,
            o.from_kind,
            o.stable_to,
            o.to_kind
        );
    }
    for n in &r.notes {
        crate::say!("note: {n}");
    }
    if let Some(c) = check {
        crate::say!(
            "ramp check (step {} m/s): period 1 lost at {} going up, last at {} going down: {}",
            c.step,
            f(c.ramp_instability),
            f(c.ramp_nonlinear_critical),
            if c.agree {
                "agrees within one step"
            } else {
                "DISAGREES"
            }
        );
    }
    Ok(())
}

/// `--axis`: the instability speeds along a second parameter, as a CSV and a plot.
fn curve(
    a: &InstabilityArgs,
    p: &huntmap_model::Params,
    axis: &str,
    s: &InstabilitySettings,
) -> Result<(), String> {
    use crate::output::{f, opt, Csv};
    use huntmap_plot::{save_figure, Figure, Series};
    let axis = huntmap_model::Param::from_name(axis).map_err(|e| format!("--axis: {e}"))?;
    if axis == huntmap_model::Param::v {
        return Err(
            "--axis v: the instability speed is a speed; trace it along another parameter".into(),
        );
    }
    let (from, to) = a.curve.range("--axis", |flag, x| {
        a.params.check(axis, x).map_err(|e| format!("{flag}: {e}"))
    })?;
    if (to - from).abs() <= 1e-9 * from.abs().max(to.abs()) {
        return Err(format!(
            "--to = {} is too close to --from = {} (the range must exceed 1e-9 of the values)",
            short(to),
            short(from)
        ));
    }
    let (values, out, _claim) = a.curve.values_into("instability", (from, to))?;
    let started = std::time::Instant::now();
    let pts = huntmap_analysis::sweep::along(p, axis, &values, s);
    let name = axis.name();
    let mut csv = Csv::new(&[
        name,
        "v_instability",
        "instability_kind",
        "v_symmetry_breaking",
        "v_nonlinear_critical",
        "v_linear",
        "error",
    ]);
    for c in &pts {
        let sp = &c.speeds;
        csv.row([
            f(c.value),
            opt(sp.v_instability),
            sp.instability_kind.clone().unwrap_or_default(),
            opt(sp.v_symmetry_breaking),
            opt(sp.v_nonlinear_critical),
            opt(sp.v_linear),
            c.error.clone().unwrap_or_default().replace(',', ";"),
        ]);
    }
    csv.write(&out.join("curve.csv"))?;
    crate::output::write_run_meta(out, "instability")?;
    let (scale, unit) = axis.display();
    let mut fig = Figure::new(
        &format!("Speeds of period-1 hunting along {name}"),
        &format!("{name} [{unit}]"),
        "v [m/s]",
    );
    // A speed: its value at a point, a solid line (or dashed), its label and colour.
    type Speed = (
        fn(&huntmap_analysis::sweep::Speeds) -> Option<f64>,
        bool,
        &'static str,
        (u8, u8, u8),
    );
    let speeds: [Speed; 4] = [
        (
            |s| s.v_instability,
            true,
            "instability speed",
            (200, 40, 40),
        ),
        (
            |s| s.v_symmetry_breaking,
            true,
            "symmetry breaking",
            (120, 60, 160),
        ),
        (
            |s| s.v_nonlinear_critical,
            true,
            "nonlinear critical (fold)",
            (20, 120, 40),
        ),
        (|s| s.v_linear, false, "linear critical v_L", (20, 60, 200)),
    ];
    for (get, solid, label, color) in speeds {
        let points: Vec<(f64, f64)> = pts
            .iter()
            .filter_map(|c| get(&c.speeds).map(|v| (c.value * scale, v)))
            .collect();
        let line = if solid {
            Series::line(points)
        } else {
            Series::dashed(points)
        };
        fig.series.push(line.with_label(label).with_color(color));
    }
    save_figure(&fig, &out.join("curve")).map_err(|e| e.to_string())?;
    if a.json {
        crate::output::print_json(&pts)?;
    } else {
        for c in &pts {
            crate::say!(
                "{name} = {:.6e}: instability {} ({}), nonlinear critical {}, v_L {}{}",
                c.value,
                opt(c.speeds.v_instability.map(|v| format!("{v:.4}"))),
                c.speeds.instability_kind.as_deref().unwrap_or("-"),
                opt(c.speeds.v_nonlinear_critical.map(|v| format!("{v:.4}"))),
                opt(c.speeds.v_linear.map(|v| format!("{v:.4}"))),
                c.error
                    .as_ref()
                    .map(|e| format!("  [{e}]"))
                    .unwrap_or_default()
            );
        }
        crate::say!(
            "{} points in {:.1} s, written to {}",
            pts.len(),
            started.elapsed().as_secs_f64(),
            out.display()
        );
    }
    Ok(())
}
