//! `huntmap match`: the paper's section-4 suspension matching, automated: the instability speed
//! of period-1 hunting over a box of (K_px, K_py), refined around its maximum, for new and/or
//! worn wheels (the objective is the smallest over the wheel states).

use crate::output::{f, opt, write_atomic, Csv};
use crate::params::ParamArgs;
use clap::Args;
use huntmap_analysis::sweep::suspension_match;
use huntmap_analysis::InstabilitySettings;
use huntmap_model::{Params, Preset};
use huntmap_plot::{save_region_map, ClassStyle, RegionMap};
use std::path::PathBuf;

#[derive(Args, Debug)]
#[command(allow_negative_numbers = true)]
pub struct MatchArgs {
    #[command(flatten)]
    pub params: ParamArgs,
    /// Wheel states: new, worn or both (the objective is the smallest instability speed).
    #[arg(long, default_value = "both")]
    pub wheels: String,
    /// K_px range [N/m], e.g. 2e6,100e6.
    #[arg(long, default_value = "2e6,100e6")]
    pub kpx: String,
    /// K_py range [N/m], e.g. 2e6,10e6.
    #[arg(long, default_value = "2e6,10e6")]
    pub kpy: String,
    /// Points per side of each grid.
    #[arg(long, default_value_t = 6)]
    pub grid: usize,
    /// Rounds of zooming on the best cell.
    #[arg(long, default_value_t = 2)]
    pub rounds: usize,
    /// Print JSON.
    #[arg(long)]
    pub json: bool,
    /// Output directory.
    #[arg(long)]
    pub out: PathBuf,
    /// Replace the results of another command (a scan, a diagram) in --out.
    #[arg(long)]
    pub force: bool,
}

fn range(name: &str, s: &str) -> Result<(f64, f64), String> {
    let v: Vec<f64> = s
        .split(',')
        .map(|x| x.trim().parse::<f64>())
        .collect::<Result<_, _>>()
        .map_err(|_| format!("--{name} {s:?}: expected two numbers A,B"))?;
    if v.len() != 2 || !v.iter().all(|x| x.is_finite() && *x >= 0.0) || v[0] >= v[1] {
        return Err(format!(
            "--{name} {s:?}: expected two stiffnesses 0 <= A < B [N/m]"
        ));
    }
    Ok((v[0], v[1]))
}

pub fn run(a: &MatchArgs) -> Result<(), String> {
    let base = a.params.resolve()?;
    let kpx = range("kpx", &a.kpx)?;
    let kpy = range("kpy", &a.kpy)?;
    if !(2..=50).contains(&a.grid) {
        return Err(format!("--grid = {}: must lie in [2, 50]", a.grid));
    }
    if a.rounds > 10 {
        return Err(format!("--rounds = {}: at most 10", a.rounds));
    }
    let with_lambda = |preset: Preset| -> Params {
        let mut p = base.clone();
        p.lambda = Params::preset(preset).lambda;
        p
    };
    let (names, states): (Vec<&str>, Vec<Params>) = match a.wheels.as_str() {
        "new" => (vec!["new"], vec![with_lambda(Preset::New)]),
        "worn" => (vec!["worn"], vec![with_lambda(Preset::Worn)]),
        "both" => (
            vec!["new", "worn"],
            vec![with_lambda(Preset::New), with_lambda(Preset::Worn)],
        ),
        w => return Err(format!("--wheels {w:?}: expected new, worn or both")),
    };
    let _claim = crate::output::claim(&a.out, "match", crate::output::LOCK_FILE, a.force)?;
    let started = std::time::Instant::now();
    let m = suspension_match(
        &states,
        kpx,
        kpy,
        a.grid,
        a.rounds,
        &InstabilitySettings::default(),
    );
    let wall = started.elapsed().as_secs_f64();
    let mut header = vec!["K_px", "K_py", "objective"];
    let cols: Vec<String> = names.iter().map(|n| format!("v_instability_{n}")).collect();
    header.extend(cols.iter().map(String::as_str));
    let mut csv = Csv::new(&header);
    for p in &m.points {
        let mut row = vec![f(p.k_px), f(p.k_py), opt(p.objective)];
        row.extend(p.v_instability.iter().map(|v| opt(*v)));
        csv.row(row);
    }
    csv.write(&a.out.join("surface.csv"))?;
    let json = serde_json::json!({ "wheels": names, "k_px_box": kpx, "k_py_box": kpy, "best": m.best, "k_px_range_within_1ms": m.k_px_range, "k_py_range_within_1ms": m.k_py_range, "runs": m.runs, "wall_time_s": wall });
    write_atomic(
        &a.out.join("match.json"),
        serde_json::to_string_pretty(&json)
            .map_err(|e| e.to_string())?
            .as_bytes(),
    )?;
    draw(a, &m, kpx, kpy)?;
    crate::output::write_run_meta(&a.out, "match")?;
    if a.json {
        crate::say!(
            "{}",
            serde_json::to_string_pretty(&json).map_err(|e| e.to_string())?
        );
    } else {
        match &m.best {
            Some(b) => crate::say!(
                "best: K_px = {:.3} MN/m, K_py = {:.3} MN/m, instability speed {:.4} m/s ({})",
                b.k_px * 1e-6,
                b.k_py * 1e-6,
                b.objective.unwrap_or(f64::NAN),
                names.join(" and ")
            ),
            None => crate::say!("no point of the box has a located instability speed"),
        }
        if let (Some(x), Some(y)) = (m.k_px_range, m.k_py_range) {
            crate::say!(
                "within 1 m/s of it: K_px in [{:.3}, {:.3}] MN/m, K_py in [{:.3}, {:.3}] MN/m",
                x.0 * 1e-6,
                x.1 * 1e-6,
                y.0 * 1e-6,
                y.1 * 1e-6
            );
        }
        crate::say!(
            "{} instability runs in {:.1} s, written to {}",
            m.runs,
            wall,
            a.out.display()
        );
    }
    Ok(())
}

/// The first-round grid as a map of 2 m/s bands of the objective, the best point marked.
fn draw(
    a: &MatchArgs,
    m: &huntmap_analysis::sweep::Match,
    kpx: (f64, f64),
    kpy: (f64, f64),
) -> Result<(), String> {
    let n = a.grid;
    let gx: Vec<f64> = (0..n)
        .map(|i| kpx.0 + (kpx.1 - kpx.0) * i as f64 / (n - 1) as f64)
        .collect();
    let gy: Vec<f64> = (0..n)
        .map(|i| kpy.0 + (kpy.1 - kpy.0) * i as f64 / (n - 1) as f64)
        .collect();
    let at = |x: f64, y: f64| {
        m.points
            .iter()
            .find(|p| p.k_px == x && p.k_py == y)
            .and_then(|p| p.objective)
    };
    let band = |v: f64| (v / 2.0).floor() as i64 * 2;
    let mut labels: Vec<String> = vec![];
    let mut cells = vec![];
    for &y in &gy {
        for &x in &gx {
            let label = match at(x, y) {
                Some(v) => format!("{}-{} m/s", band(v), band(v) + 2),
                None => "unresolved".to_string(),
            };
            let k = labels.iter().position(|l| *l == label).unwrap_or_else(|| {
                labels.push(label.clone());
                labels.len() - 1
            });
            cells.push(k);
        }
    }
    let classes: Vec<ClassStyle> = labels
        .iter()
        .map(|l| {
            if l == "unresolved" {
                ClassStyle::new(l, (160, 160, 160))
            } else {
                // A blue-to-red ramp over 60-200 m/s.
                let v: f64 = l
                    .split('-')
                    .next()
                    .and_then(|s| s.parse().ok())
                    .unwrap_or(100.0);
                let t = ((v - 60.0) / 140.0).clamp(0.0, 1.0);
                ClassStyle::new(l, ((40.0 + 200.0 * t) as u8, 60, (240.0 - 200.0 * t) as u8))
            }
        })
        .collect();
    let mut map = RegionMap::new(
        "Instability speed of period-1 hunting (2 m/s bands)",
        "K_px [MN/m]",
        "K_py [MN/m]",
        gx.iter().map(|v| v * 1e-6).collect(),
        gy.iter().map(|v| v * 1e-6).collect(),
        cells,
        classes,
    );
    if let Some(b) = &m.best {
        let (x, y) = (b.k_px * 1e-6, b.k_py * 1e-6);
        let (dx, dy) = ((kpx.1 - kpx.0) * 1e-6 / 60.0, (kpy.1 - kpy.0) * 1e-6 / 60.0);
        map = map
            .with_boundary(vec![(x - dx, y - dy), (x + dx, y + dy)])
            .with_boundary(vec![(x - dx, y + dy), (x + dx, y - dy)]);
    }
    save_region_map(&map, &a.out.join("surface")).map_err(|e| e.to_string())?;
    Ok(())
}
