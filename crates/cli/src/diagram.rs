//! `huntmap diagram`: brute-force bifurcation diagram by ramping one parameter (the paper's
//! Fig. 3 and its kin), in either or both directions.

use crate::output::{claim, f, f7, opt, staged, write_json, Csv, LOCK_FILE};
use crate::params::ParamArgs;
use crate::simulate::parse_init;
use clap::Args;
use huntmap_model::error::short;
use huntmap_model::Param;
use huntmap_plot::{save_panels, Figure, Series};
use huntmap_scan::diagram::{ramp, RampPoint, RampSpec};
use huntmap_scan::diagram_spec::{parse_diagram_spec, Directions};
use huntmap_scan::{ClassifySettings, Side, SimSettings};
use indicatif::{ProgressBar, ProgressStyle};
use std::path::{Path, PathBuf};
use std::time::Instant;

#[derive(Args, Debug)]
#[command(allow_negative_numbers = true)]
pub struct DiagramArgs {
    /// The ramped parameter (a symbol of the paper: v, K_py, K_px, mu, lambda, K_py2, ...).
    #[arg(long, default_value = "v")]
    pub axis: String,
    /// A diagram spec file (TOML; see `scans/diagrams/`): it sets the ramp, the parameters and
    /// the output folder `results/<name>`; flags given on the command line are not allowed with it.
    #[arg(long, conflicts_with_all = ["from", "to", "step", "out"])]
    pub spec: Option<PathBuf>,
    /// First value.
    #[arg(long, required_unless_present = "spec")]
    pub from: Option<f64>,
    /// Last value.
    #[arg(long, required_unless_present = "spec")]
    pub to: Option<f64>,
    /// Step.
    #[arg(long, required_unless_present = "spec")]
    pub step: Option<f64>,
    /// Ramp down, from --to to --from.
    #[arg(long)]
    pub down: bool,
    /// Ramp up and down (in parallel).
    #[arg(long, conflicts_with = "down")]
    pub both: bool,
    #[command(flatten)]
    pub params: ParamArgs,
    /// Initial state at the first value (default y_w1 = 5 mm).
    #[arg(long)]
    pub init: Option<String>,
    /// Transient at the first value [s].
    #[arg(long, default_value_t = 40.0)]
    pub first_transient: f64,
    /// Transient at each following value [s].
    #[arg(long, default_value_t = 10.0)]
    pub transient: f64,
    /// Time recorded at each value [s].
    #[arg(long, default_value_t = 10.0)]
    pub record: f64,
    /// Relative tolerance of the integrator.
    #[arg(long, default_value_t = 1e-8)]
    pub rtol: f64,
    /// Section points kept per step: the last N sigma_t crossings and the impacts since the
    /// first of them (0 = all).
    #[arg(long, default_value_t = 10)]
    pub keep: usize,
    /// Output directory.
    #[arg(long, required_unless_present = "spec")]
    pub out: Option<PathBuf>,
    /// Replace the results of another command (a scan, a simulation) in the output directory.
    #[arg(long)]
    pub force: bool,
}

/// What one diagram run needs, from the flags or from a spec file.
struct Job {
    params: huntmap_model::Params,
    axis: String,
    from: f64,
    to: f64,
    step: f64,
    down: bool,
    both: bool,
    first_transient: f64,
    transient: f64,
    record: f64,
    rtol: f64,
    keep: usize,
    out: PathBuf,
}

fn job(a: &DiagramArgs) -> Result<Job, String> {
    let Some(path) = &a.spec else {
        return Ok(Job {
            params: a.params.resolve()?,
            axis: a.axis.clone(),
            from: a.from.ok_or("--from is required")?,
            to: a.to.ok_or("--to is required")?,
            step: a.step.ok_or("--step is required")?,
            down: a.down,
            both: a.both,
            first_transient: a.first_transient,
            transient: a.transient,
            record: a.record,
            rtol: a.rtol,
            keep: a.keep,
            out: a.out.clone().ok_or("--out is required")?,
        });
    };
    let where_ = path.display();
    let text = std::fs::read_to_string(path).map_err(|e| format!("--spec {where_}: {e}"))?;
    let spec = parse_diagram_spec(&text).map_err(|e| format!("--spec {where_}: {e}"))?;
    let mut args = a.params.clone();
    if args.preset.is_none() {
        args.preset = spec.preset.clone();
    }
    let mut params = args.resolve()?;
    if let Some(t) = &spec.params {
        params
            .apply_table(t)
            .map_err(|e| format!("--spec {where_}: [params] {e}"))?;
        for s in &a.params.set {
            params.apply_assignment(s).map_err(|e| e.to_string())?;
        }
    }
    let (down, both) = match spec.directions {
        Directions::Up => (false, false),
        Directions::Down => (true, false),
        Directions::Both => (false, true),
    };
    Ok(Job {
        params,
        axis: spec.axis,
        from: spec.from,
        to: spec.to,
        step: spec.step,
        down,
        both,
        first_transient: spec.first_transient.unwrap_or(a.first_transient),
        transient: spec.transient.unwrap_or(a.transient),
        record: spec.record.unwrap_or(a.record),
        rtol: spec.rtol.unwrap_or(a.rtol),
        keep: spec.keep.unwrap_or(a.keep),
        out: PathBuf::from("results").join(&spec.name),
    })
}

/// Checks the ramp of a job: low to high (--down ramps down), wider than the float spacing of
/// its values, a first transient of at most 1e5 s, ends inside the axis' physical range.
fn check_job(a: &Job, axis: Param, args: &DiagramArgs) -> Result<(), String> {
    for (flag, v) in [("--from", a.from), ("--to", a.to)] {
        args.params
            .check(axis, v)
            .map_err(|e| format!("{flag}: {e}"))?;
    }
    if a.from > a.to {
        return Err(format!(
            "--from {} is above --to {}: give the range low to high, and --down to ramp down",
            short(a.from),
            short(a.to)
        ));
    }
    let scale = a.from.abs().max(a.to.abs());
    if a.to - a.from <= 1e-9 * scale {
        return Err(format!(
            "--to {} is too close to --from {} (the range must exceed 1e-9 of the values)",
            short(a.to),
            short(a.from)
        ));
    }
    if a.step <= 1e-12 * scale {
        return Err(format!(
            "--step {}: below what {} can resolve near {} (at least {})",
            short(a.step),
            axis.name(),
            short(scale),
            short(1e-12 * scale)
        ));
    }
    if !(a.first_transient >= 0.0 && a.first_transient <= huntmap_scan::simulate::MAX_SIMULATED) {
        return Err(format!(
            "--first-transient {}: must lie in [0, 1e5] s",
            short(a.first_transient)
        ));
    }
    Ok(())
}

pub fn run(args: &DiagramArgs) -> Result<(), String> {
    let x0 = parse_init(args.init.as_deref())?;
    let a = &job(args)?;
    let p = a.params.clone();
    let axis = Param::from_name(&a.axis).map_err(|e| format!("--axis: {e}"))?;
    check_job(a, axis, args)?;
    let sim = SimSettings {
        transient: a.transient,
        record: a.record,
        rtol: a.rtol,
        lyapunov: false,
        ..SimSettings::default()
    };
    sim.validate().map_err(crate::simulate::flag_error)?;
    let (lo, hi) = (a.from.min(a.to), a.from.max(a.to));
    let up = RampSpec {
        axis,
        from: lo,
        to: hi,
        step: a.step,
        first_transient: a.first_transient,
        keep: a.keep,
    };
    let down = RampSpec {
        axis,
        from: hi,
        to: lo,
        step: a.step,
        first_transient: a.first_transient,
        keep: a.keep,
    };
    let total = up.values().map_err(|e| e.to_string())?.len() * if a.both { 2 } else { 1 };
    // Held until the diagram is written: a second run into the folder is refused.
    let _claim = claim(&a.out, "diagram", LOCK_FILE, args.force)?;
    let bar = ProgressBar::new(total as u64);
    bar.set_style(
        ProgressStyle::with_template("{bar:40} {pos}/{len} steps  {per_sec}  eta {eta}")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    let progress = |_: usize, _: usize| bar.inc(1);
    let cls = ClassifySettings::default();
    let started = Instant::now();
    let w0 = huntmap_ode::work();
    let run_one =
        |spec: &RampSpec| ramp(&p, spec, &x0, &sim, &cls, &progress).map_err(|e| e.to_string());
    let mut ramps: Vec<(&str, Vec<RampPoint>)> = Vec::new();
    if a.both {
        let (u, d) = rayon::join(|| run_one(&up), || run_one(&down));
        ramps.push(("up", u?));
        ramps.push(("down", d?));
    } else if a.down {
        ramps.push(("down", run_one(&down)?));
    } else {
        ramps.push(("up", run_one(&up)?));
    }
    bar.finish_and_clear();
    let wall = started.elapsed().as_secs_f64();
    let meta = serde_json::json!({
        "axis": axis.name(), "from": a.from, "to": a.to, "step": a.step,
        "directions": ramps.iter().map(|r| r.0).collect::<Vec<_>>(),
        "params": p, "simulation": sim, "first_transient": a.first_transient,
        "huntmap_version": env!("CARGO_PKG_VERSION"), "git_commit": crate::output::git_commit(),
        "wall_time_s": wall,
        "rhs_evaluations": huntmap_ode::work().since(w0),
    });
    // Every file is written into a staging folder and moved in at the end: a failure (a full
    // disk) leaves the folder as the previous run left it, never half of each.
    staged(&a.out, |dir| {
        let mut files = write_outputs(dir, axis, &ramps)?;
        let path = dir.join("meta.json");
        write_json(&path, &meta)?;
        files.push(path);
        Ok(files)
    })?;
    eprintln!(
        "diagram: {} steps in {:.1} s, written to {}",
        total,
        wall,
        a.out.display()
    );
    Ok(())
}

/// Writes sections.csv, classes.csv and diagram.png/.svg into `dir`; returns their paths.
fn write_outputs(
    dir: &Path,
    axis: Param,
    ramps: &[(&str, Vec<RampPoint>)],
) -> Result<Vec<PathBuf>, String> {
    let name = axis.name();
    let mut sections = Csv::new(&["direction", name, "section", "wheelset", "side", "value"]);
    let mut classes = Csv::new(&[
        "direction",
        name,
        "kind",
        "n",
        "symmetric",
        "symbol_w1",
        "symbol_w2",
        "symbol_w3",
        "max_abs_y_w1",
        "max_abs_y_w2",
        "max_abs_y_w3",
        "lyapunov",
    ]);
    for (dir_name, points) in ramps {
        for pt in points {
            for v in &pt.sigma_t {
                sections.row([
                    dir_name.to_string(),
                    pt.value.to_string(),
                    "sigma_t".into(),
                    String::new(),
                    String::new(),
                    f7(*v),
                ]);
            }
            for m in &pt.impacts {
                let side = if m.side == Side::Left {
                    "left"
                } else {
                    "right"
                };
                sections.row([
                    dir_name.to_string(),
                    pt.value.to_string(),
                    "sigma_w".into(),
                    (m.wheelset + 1).to_string(),
                    side.into(),
                    f7(m.velocity),
                ]);
            }
            let at = &pt.attractor;
            let mut row = vec![
                dir_name.to_string(),
                pt.value.to_string(),
                format!("{:?}", at.kind).to_lowercase(),
                opt(at.n),
                opt(at.symmetric),
            ];
            row.extend(at.wheelsets.iter().map(|w| w.symbol.clone()));
            row.extend(at.wheelsets.iter().map(|w| f(w.max_abs_y)));
            row.push(opt(at.lyapunov));
            classes.row(row);
        }
    }
    sections.write(&dir.join("sections.csv"))?;
    classes.write(&dir.join("classes.csv"))?;
    let (scale, unit) = axis.display();
    let x_label = format!("{name} [{unit}]");
    let colours = [(20, 60, 200), (200, 40, 40)];
    let mut figs = vec![Figure::new(
        "sigma_t: frame crossing velocity",
        &x_label,
        "dy_t/dt at sigma_t [m/s]",
    )];
    for i in 0..3 {
        figs.push(Figure::new(
            &format!("sigma_w{}: right-flange impact velocity", i + 1),
            &x_label,
            "dy_w/dt at y_w = +eta [m/s]",
        ));
    }
    for (k, (dir_name, points)) in ramps.iter().enumerate() {
        let c = colours[k % 2];
        let pts: Vec<(f64, f64)> = points
            .iter()
            .flat_map(|pt| pt.sigma_t.iter().map(move |v| (pt.value * scale, *v)))
            .collect();
        figs[0]
            .series
            .push(Series::points(pts, 2).with_color(c).with_label(*dir_name));
        for i in 0..3 {
            let pts: Vec<(f64, f64)> = points
                .iter()
                .flat_map(|pt| {
                    pt.impacts
                        .iter()
                        .filter(move |m| m.wheelset == i && m.side == Side::Right)
                        .map(move |m| (pt.value * scale, m.velocity))
                })
                .collect();
            figs[i + 1]
                .series
                .push(Series::points(pts, 2).with_color(c).with_label(*dir_name));
        }
    }
    let mut files = save_panels(
        &figs,
        2,
        &format!("Bifurcation diagram in {name}"),
        &dir.join("diagram"),
    )
    .map_err(|e| e.to_string())?;
    files.extend([dir.join("sections.csv"), dir.join("classes.csv")]);
    Ok(files)
}
