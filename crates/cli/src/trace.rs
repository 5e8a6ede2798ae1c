//! `huntmap trace`: a two-parameter curve of special points traced by pseudo-arclength
//! continuation in the plane. Kinds: `hopf` (the centred equilibrium's Hopf curve, v_L
//! against a second parameter).

use crate::output::{ensure_dir, f, Csv};
use crate::params::ParamArgs;
use clap::Args;
use huntmap_analysis::curves::bogie_hopf_curve;
use huntmap_model::Param;
use huntmap_plot::{save_figure, Figure, Series};
use std::path::PathBuf;

#[derive(Args, Debug)]
#[command(allow_negative_numbers = true)]
pub struct TraceArgs {
    /// The curve's kind: hopf (the Hopf curve of the centred equilibrium in (axis, v)).
    #[arg(long, default_value = "hopf")]
    pub kind: String,
    /// The second parameter (K_py, K_px, mu, lambda, ...); the first is v.
    #[arg(long)]
    pub axis: String,
    /// The curve is seeded at this value of --axis and traced towards --to.
    #[arg(long)]
    pub from: f64,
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
    if a.kind != "hopf" {
        return Err(format!("--kind {:?}: expected hopf", a.kind));
    }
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
