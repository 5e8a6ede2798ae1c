//! `huntmap simulate`: one attractor at one speed, classified per wheelset.

use crate::output::{ensure_dir, f, staged, write_json, Csv, OptionalOutDir};
use crate::params::ParamArgs;
use clap::Args;
use huntmap_model::state::{self, DIM};
use huntmap_model::{Bogie, Param};
use huntmap_plot::{save_panels, Figure, Series};
use huntmap_scan::diagram::attractor_split;
use huntmap_scan::{Attractor, ClassifySettings, Outcome, SimSettings};

#[derive(Args, Debug)]
#[command(allow_negative_numbers = true)]
#[command(mut_arg("out", |a| {
    a.help("Write the time series (CSV) and phase portraits (PNG, SVG) here")
}))]
#[command(mut_arg("force", |a| {
    a.help("Replace the results of another command (a diagram, a scan) in --out")
}))]
pub struct SimulateArgs {
    /// Forward speed [m/s].
    #[arg(long)]
    pub v: f64,
    #[command(flatten)]
    pub params: ParamArgs,
    /// Initial state, e.g. yw1=0.005,psit=0.001 (names of Eq.(13): y_w1, ydot_w1, psi_t, ...;
    /// default y_w1 = 5 mm, all else 0).
    #[arg(long)]
    pub init: Option<String>,
    /// Transient discarded [s].
    #[arg(long, default_value_t = 40.0)]
    pub transient: f64,
    /// Time recorded [s].
    #[arg(long, default_value_t = 20.0)]
    pub record: f64,
    /// Relative tolerance of the integrator.
    #[arg(long, default_value_t = 1e-8)]
    pub rtol: f64,
    /// Absolute tolerance of the integrator (with rtol 1e-8 and displacements of a few mm it
    /// is the larger part of the error weight; lower both for a reference solution).
    #[arg(long, default_value_t = 1e-10)]
    pub atol: f64,
    /// Skip the Lyapunov exponent.
    #[arg(long)]
    pub no_lyapunov: bool,
    /// Print JSON.
    #[arg(long)]
    pub json: bool,
    #[command(flatten)]
    pub output: OptionalOutDir,
}

/// Parses `--init`: comma-separated NAME=VALUE over the default y_w1 = 5 mm.
pub fn parse_init(s: Option<&str>) -> Result<[f64; DIM], String> {
    let mut x = state::hunting_start();
    if let Some(s) = s {
        x = [0.0; DIM];
        for item in s.split(',').map(str::trim).filter(|t| !t.is_empty()) {
            let (name, value) = item
                .split_once('=')
                .ok_or_else(|| format!("--init {item:?}: expected NAME=VALUE"))?;
            let i = state::index_of(name.trim()).ok_or_else(|| {
                format!(
                    "--init: unknown state component {:?} (expected one of {})",
                    name.trim(),
                    state::NAMES.join(", ")
                )
            })?;
            let v: f64 = value.trim().parse().map_err(|_| {
                format!("--init {}: {:?} is not a number", name.trim(), value.trim())
            })?;
            if !v.is_finite() {
                return Err(format!("--init {} = {v}: must be finite", name.trim()));
            }
            x[i] = v;
        }
    }
    Ok(x)
}

/// A settings error as a flag's: `--record: setting record = 1e308: ...`.
pub fn flag_error(e: huntmap_scan::ScanError) -> String {
    match e {
        huntmap_scan::ScanError::InvalidSetting { field, .. } => {
            format!("--{}: {e}", field.replace('_', "-"))
        }
        other => other.to_string(),
    }
}

/// The JSON object of an attractor.
pub fn attractor_json(v: f64, a: &Attractor) -> serde_json::Value {
    let wheelsets: Vec<_> = a
        .wheelsets
        .iter()
        .map(|w| {
            serde_json::json!({
                "symbol": w.symbol, "p": w.p, "q": w.q, "symmetric": w.symmetric,
                "impact_velocities_right": w.impact_velocities_right,
                "impact_velocities_left": w.impact_velocities_left,
                "max_abs_y": w.max_abs_y,
            })
        })
        .collect();
    serde_json::json!({
        "v": v, "kind": a.kind, "n": a.n, "period": a.period, "symmetric": a.symmetric,
        "wheelsets": wheelsets, "lyapunov": a.lyapunov, "sigma_t": a.sigma_t, "diverged": a.diverged,
    })
}

pub fn run(a: &SimulateArgs) -> Result<(), String> {
    let mut p = a.params.resolve()?;
    a.params
        .check(Param::v, a.v)
        .map_err(|e| format!("--v: {e}"))?;
    p.set(Param::v, a.v).map_err(|e| e.to_string())?;
    let x0 = parse_init(a.init.as_deref())?;
    let sim = SimSettings {
        transient: a.transient,
        record: a.record,
        rtol: a.rtol,
        atol: a.atol,
        lyapunov: !a.no_lyapunov,
        sample_dt: if a.output.out.is_some() { 0.002 } else { 0.0 },
        ..SimSettings::default()
    };
    sim.validate().map_err(flag_error)?;
    // Held until the outputs are written: another command's folder, or a second run, refused.
    let claim = a.output.claim("simulate")?;
    let bogie = Bogie::new(p);
    let w0 = huntmap_ode::work();
    let (att, outcome) = attractor_split(
        &bogie,
        &x0,
        &sim,
        &ClassifySettings::default(),
        !a.no_lyapunov,
    )
    .map_err(|e| e.to_string())?;
    if let Some((dir, _)) = &claim {
        write_outputs(dir, a.v, bogie.params.eta, &att, &outcome)?;
    }
    let note = unresolved_note(&att, a.record, a.no_lyapunov);
    if a.json {
        let mut j = attractor_json(a.v, &att);
        if let Some(n) = &note {
            j["note"] = serde_json::Value::String(n.clone());
        }
        // The work of the simulation and classification: right-hand-side evaluations.
        j["rhs_evaluations"] =
            serde_json::to_value(huntmap_ode::work().since(w0)).map_err(|e| e.to_string())?;
        crate::output::print_json(&j)?;
    } else {
        print_human(a.v, &att);
        if let Some(n) = &note {
            crate::say!("  {n}");
        }
    }
    Ok(())
}

/// Why an attractor is `unresolved`, where the record says: too few sigma_t crossings to
/// decide, or no exponent to split quasi-periodic from chaotic (--no-lyapunov).
fn unresolved_note(a: &Attractor, record: f64, no_lyapunov: bool) -> Option<String> {
    if a.kind != huntmap_scan::Kind::Unresolved || a.diverged.is_some() {
        return None;
    }
    if a.sigma_t.len() < huntmap_scan::classify::MIN_POINTS_TO_DECIDE {
        Some(format!(
            "record too short: {} sigma_t crossings in {record} s, {} needed to decide; give a longer --record",
            a.sigma_t.len(),
            huntmap_scan::classify::MIN_POINTS_TO_DECIDE
        ))
    } else if no_lyapunov {
        Some("no period found; without the Lyapunov exponent (--no-lyapunov) quasi-periodic and chaotic are not told apart".into())
    } else {
        None
    }
}

fn print_human(v: f64, a: &Attractor) {
    let sym = match a.symmetric {
        Some(true) => " S",
        Some(false) => " AS",
        None => "",
    };
    crate::say!(
        "v = {v} m/s: {:?}{}{}",
        a.kind,
        a.n.map(|n| format!(", n = {n}")).unwrap_or_default(),
        a.period
            .map(|t| format!(", period {t:.5} s"))
            .unwrap_or_default()
    );
    for (i, w) in a.wheelsets.iter().enumerate() {
        let fmt = |v: &[f64]| {
            v.iter()
                .map(|x| format!("{x:.4}"))
                .collect::<Vec<_>>()
                .join(" ")
        };
        crate::say!(
            "  {:<9} {}{sym}  max|y| = {:.3} mm  impacts right [{}] left [{}] m/s",
            ["leading", "middle", "trailing"][i],
            w.symbol,
            w.max_abs_y * 1e3,
            fmt(&w.impact_velocities_right),
            fmt(&w.impact_velocities_left)
        );
    }
    if let Some(l) = a.lyapunov {
        crate::say!("  largest Lyapunov exponent {l:.4} 1/s");
    }
    if let Some(d) = &a.diverged {
        crate::say!("  diverged: {d}");
    }
}

fn write_outputs(
    dir: &std::path::Path,
    v: f64,
    eta: f64,
    a: &Attractor,
    outcome: &Outcome,
) -> Result<(), String> {
    ensure_dir(dir)?;
    let rec = match outcome {
        Outcome::Finished(r) => r,
        Outcome::Diverged { partial, .. } => partial,
    };
    let mut header = vec!["t"];
    header.extend(state::NAMES);
    let mut ts = Csv::new(&header);
    for (t, x) in &rec.samples {
        ts.row(std::iter::once(f(*t)).chain(x.iter().map(|v| f(*v))));
    }
    ts.write(&dir.join("timeseries.csv"))?;
    let mut sec = Csv::new(&["t", "section", "wheelset", "side", "value"]);
    for p in &rec.sigma_t {
        sec.row([
            f(p.t),
            "sigma_t".into(),
            String::new(),
            String::new(),
            f(p.x[state::VY_T]),
        ]);
    }
    for m in &rec.impacts {
        sec.row([
            f(m.t),
            "sigma_w".into(),
            (m.wheelset + 1).to_string(),
            format!("{:?}", m.side).to_lowercase(),
            f(m.velocity),
        ]);
    }
    sec.write(&dir.join("sections.csv"))?;
    write_json(&dir.join("attractor.json"), &attractor_json(v, a))?;
    let names = ["leading", "middle", "trailing"];
    let figs: Vec<Figure> = (0..3)
        .map(|i| {
            let pts: Vec<(f64, f64)> = rec
                .samples
                .iter()
                .map(|(_, x)| (x[state::y_w(i)] * 1e3, x[state::vy_w(i)]))
                .collect();
            let vmax = pts.iter().fold(1e-6_f64, |m, p| m.max(p.1.abs()));
            let mut fig = Figure::new(
                &format!("{} wheelset: {}", names[i], a.wheelsets[i].symbol),
                "y_w [mm]",
                "dy_w/dt [m/s]",
            )
            .with_series(Series::line(pts));
            // The flange clearance +-eta.
            for s in [-1.0, 1.0] {
                fig = fig.with_series(
                    Series::dashed(vec![(s * eta * 1e3, -vmax), (s * eta * 1e3, vmax)])
                        .with_color((150, 150, 150)),
                );
            }
            fig
        })
        .collect();
    staged(dir, |d| {
        save_panels(
            &figs,
            3,
            &format!("Phase portraits at v = {v} m/s"),
            &d.join("phase"),
        )
        .map_err(|e| e.to_string())
    })?;
    Ok(())
}
