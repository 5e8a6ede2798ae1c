//! `huntmap continue`: pseudo-arclength continuation of the period-1 hunting orbit found by
//! simulation, in any parameter, with its special points; writes the branch, a table of special
//! points and a plot.

use crate::output::{f, write_atomic, Csv};
use crate::params::ParamArgs;
use clap::Args;
use huntmap_analysis::branch_start::{branch_start, BranchStart, FormulationChoice, StartRequest};
use huntmap_analysis::branches::Formulation;
use huntmap_analysis::{bogie_surfaces, follow_from};
use huntmap_detect::orbits::{OrbitBranch, OrbitPoint};
use huntmap_detect::Kind;
use huntmap_model::Param;
use huntmap_plot::{save_figure, Annotation, Figure, Series, Style};

#[derive(Args, Debug)]
#[command(allow_negative_numbers = true)]
pub struct ContinueArgs {
    /// The continued parameter (v, K_py, K_px, mu, lambda, K_py2, ...).
    #[arg(long, default_value = "v")]
    pub axis: String,
    /// Start value (the period-1 attractor is found by simulation there).
    #[arg(long)]
    pub from: f64,
    /// The branch is followed towards this value (and stops there).
    #[arg(long)]
    pub to: f64,
    #[command(flatten)]
    pub params: ParamArgs,
    /// Where the start orbit comes from: `simulate` (the attractor at --from, from y_w1 = 5 mm),
    /// `hopf` (branch switching at the Hopf point of the centred equilibrium between --from and
    /// --to: the orbit born there, followed within [--from, --to]) or a branch file of an
    /// earlier run (`DIR/branch.json`): its point nearest --from is shot again at that
    /// parameter, or, with --switch, the branch born at its special point nearest --from.
    #[arg(long, default_value = "simulate")]
    pub start: String,
    /// With --start FILE: switch at the file's special point of this kind nearest --from onto
    /// the branch born there: `period-doubling` (the doubled orbit, two returns to sigma_t) or
    /// `pitchfork` (the asymmetric orbit); followed within [--from, --to].
    #[arg(long)]
    pub switch: Option<String>,
    /// Size of the first orbit of a switched branch: max |x| on sigma_t at a Hopf point [m, rad,
    /// m/s]; the step relative to the orbit at a period doubling or pitchfork.
    #[arg(long, default_value_t = huntmap_analysis::branch_start::SWITCH_SIZE)]
    pub switch_size: f64,
    /// Continue symmetric orbits on the half-period map (through their pitchfork) or on the
    /// full return map: auto (symmetric when the start orbit is), symmetric, full.
    #[arg(long, default_value = "auto")]
    pub formulation: String,
    /// Print the special points as JSON.
    #[arg(long)]
    pub json: bool,
    #[command(flatten)]
    pub output: crate::output::OutDir,
}

pub fn run(a: &ContinueArgs) -> Result<(), String> {
    let base = a.params.resolve()?;
    let axis = Param::from_name(&a.axis).map_err(|e| format!("--axis: {e}"))?;
    a.params
        .check(axis, a.from)
        .map_err(|e| format!("--from: {e}"))?;
    a.params
        .check(axis, a.to)
        .map_err(|e| format!("--to: {e}"))?;
    if a.from == a.to {
        return Err(format!(
            "--to = {} equals --from: nothing to continue",
            a.to
        ));
    }
    if !(a.switch_size.is_finite() && a.switch_size > 0.0) {
        return Err(format!(
            "--switch-size = {}: must be positive",
            a.switch_size
        ));
    }
    if a.switch.is_some() && (a.start == "simulate" || a.start == "hopf") {
        return Err(format!(
            "--switch needs --start FILE (a branch with the special point), not --start {}",
            a.start
        ));
    }
    // Held until the branch is written: another command's folder, or a second run, refused.
    let _claim = a.output.claim("continue")?;
    let range = (a.from.min(a.to), a.from.max(a.to));
    let dir = if a.to > a.from { 1.0 } else { -1.0 };
    let formulation = FormulationChoice::parse(&a.formulation)?;
    let req = request(a)?;
    let BranchStart {
        begin,
        formulation,
        returns: n_returns,
        origin,
    } = branch_start(&base, axis, &req, formulation).map_err(|e| match &req {
        StartRequest::Point { .. } | StartRequest::Switch { .. } => {
            format!("--start {}: {e}", a.start)
        }
        _ => e.to_string(),
    })?;
    let started = std::time::Instant::now();
    let mut count = 0usize;
    let br = follow_from(
        &base,
        axis,
        &begin,
        formulation,
        n_returns,
        dir,
        range,
        bogie_surfaces(base.eta),
        None,
        huntmap_analysis::branches::STEPS,
        &mut |o, _| {
            count += 1;
            eprint!("\r{} = {:.6}  ({count} points)   ", axis.name(), o.p);
            true
        },
    )?;
    eprintln!();
    write_outputs(a, axis, &br)?;
    crate::output::write_run_meta(&a.output.out, "continue")?;
    let specials: Vec<serde_json::Value> = br
        .special
        .iter()
        .map(|s| serde_json::json!({ "kind": s.kind.name(), "param": s.param, "precision": s.precision, "wheelset": s.wheelset.map(|w| w + 1), "jump": s.jump, "multipliers": s.spectrum.iter().take(4).collect::<Vec<_>>() }))
        .collect();
    if a.json {
        crate::output::print_json(
            &serde_json::json!({ "axis": axis.name(), "start": origin, "returns": n_returns, "points": br.points.len(), "end": br.end, "special": specials }),
        )?;
    } else {
        crate::say!(
            "{} points from {origin} in {:.1} s ({}{}), ended: {}",
            br.points.len(),
            started.elapsed().as_secs_f64(),
            if formulation == Formulation::Symmetric {
                "half-period map"
            } else {
                "full return map"
            },
            if n_returns > 1 {
                format!(", {n_returns} returns")
            } else {
                String::new()
            },
            br.end
        );
        for s in &br.special {
            crate::say!(
                "  {:<15} {} = {:.6} (±{:.1e}){}{}",
                s.kind.name(),
                axis.name(),
                s.param,
                s.precision,
                s.wheelset
                    .map(|w| format!(", wheelset {}", w + 1))
                    .unwrap_or_default(),
                if s.jump {
                    ", a jump of the multipliers (grazing), not a smooth crossing"
                } else {
                    ""
                }
            );
        }
    }
    Ok(())
}

/// The start request of the flags (`--start`, `--switch`, `--switch-size`, `--from`, `--to`).
fn request(a: &ContinueArgs) -> Result<StartRequest, String> {
    match a.start.as_str() {
        "simulate" => return Ok(StartRequest::Simulate { from: a.from }),
        "hopf" => {
            return Ok(StartRequest::Hopf {
                from: a.from,
                to: a.to,
                size: a.switch_size,
            })
        }
        _ => {}
    }
    let text =
        std::fs::read_to_string(&a.start).map_err(|e| format!("--start {}: {e}", a.start))?;
    let branch: OrbitBranch = serde_json::from_str(&text)
        .map_err(|e| format!("--start {}: not a branch file ({e})", a.start))?;
    let Some(kind) = &a.switch else {
        return Ok(StartRequest::Point {
            branch,
            from: a.from,
        });
    };
    let kind = match kind.as_str() {
        "period-doubling" | "pd" => Kind::PeriodDoubling,
        "pitchfork" | "pf" => Kind::Pitchfork,
        other => {
            return Err(format!(
                "--switch {other:?}: expected period-doubling or pitchfork"
            ))
        }
    };
    Ok(StartRequest::Switch {
        branch,
        kind,
        from: a.from,
        size: a.switch_size,
    })
}

fn max_mult(o: &OrbitPoint) -> f64 {
    o.multipliers
        .iter()
        .map(|z| z.0.hypot(z.1))
        .fold(0.0, f64::max)
}

fn write_outputs(a: &ContinueArgs, axis: Param, br: &OrbitBranch) -> Result<(), String> {
    let name = axis.name();
    let json = serde_json::to_string(br).map_err(|e| e.to_string())?;
    write_atomic(&a.output.out.join("branch.json"), json.as_bytes())?;
    // The same branch in bincode, with a length and checksum (huntmap_scan::store).
    write_atomic(
        &a.output.out.join("branch.bin"),
        &huntmap_scan::store::encode_with(b"HMBRANCH", br),
    )?;
    let mut csv = Csv::new(&[
        name,
        "period",
        "stable",
        "symmetric",
        "max_abs_y_w1",
        "max_abs_y_w2",
        "max_abs_y_w3",
        "p_w1",
        "q_w1",
        "p_w2",
        "q_w2",
        "p_w3",
        "q_w3",
        "max_multiplier",
    ]);
    for o in &br.points {
        let mut row = vec![
            f(o.p),
            f(o.period),
            o.stable.to_string(),
            o.symmetric.to_string(),
        ];
        // Surfaces come in pairs per wheelset: (+eta: right, q), (-eta: left, p).
        row.extend((0..3).map(|i| f(o.max_abs[2 * i])));
        for i in 0..3 {
            row.push(o.contacts[2 * i + 1].to_string());
            row.push(o.contacts[2 * i].to_string());
        }
        row.push(f(max_mult(o)));
        csv.row(row);
    }
    csv.write(&a.output.out.join("branch.csv"))?;
    let mut sp = Csv::new(&[
        "kind",
        name,
        "precision",
        "wheelset",
        "jump",
        "multiplier_1",
        "multiplier_2",
    ]);
    for s in &br.special {
        let m = |k: usize| {
            s.spectrum
                .get(k)
                .map(|z| format!("{:.6}{:+.6}i", z.0, z.1))
                .unwrap_or_default()
        };
        sp.row([
            s.kind.name().to_string(),
            f(s.param),
            f(s.precision),
            s.wheelset.map(|w| (w + 1).to_string()).unwrap_or_default(),
            s.jump.to_string(),
            m(0),
            m(1),
        ]);
    }
    sp.write(&a.output.out.join("special.csv"))?;
    // Plot: max |y_w1| along the branch, stable solid, unstable dashed, special points marked.
    let (scale, unit) = axis.display();
    let mut fig = Figure::new(
        &format!("Period-1 branch in {name}"),
        &format!("{name} [{unit}]"),
        "max |y_w1| [mm]",
    );
    let mut seg: Vec<(f64, f64)> = vec![];
    let mut seg_stable = br.points.first().map(|o| o.stable).unwrap_or(true);
    let flush = |fig: &mut Figure, seg: &mut Vec<(f64, f64)>, stable: bool| {
        if seg.len() > 1 {
            let s = if stable {
                Series::line(seg.clone())
            } else {
                Series::dashed(seg.clone())
            };
            fig.series
                .push(s.with_color(if stable { (20, 60, 200) } else { (200, 40, 40) }));
        }
    };
    for o in &br.points {
        let pt = (o.p * scale, o.max_abs[0] * 1e3);
        if o.stable != seg_stable {
            seg.push(pt);
            flush(&mut fig, &mut seg, seg_stable);
            seg = vec![pt];
            seg_stable = o.stable;
        } else {
            seg.push(pt);
        }
    }
    flush(&mut fig, &mut seg, seg_stable);
    let at = |p: f64| -> f64 {
        br.points
            .iter()
            .min_by(|x, y| (x.p - p).abs().total_cmp(&(y.p - p).abs()))
            .map(|o| o.max_abs[0] * 1e3)
            .unwrap_or(0.0)
    };
    let marks: Vec<(f64, f64)> = br
        .special
        .iter()
        .map(|s| (s.param * scale, at(s.param)))
        .collect();
    if !marks.is_empty() {
        fig.series.push(Series {
            label: Some("special points".into()),
            points: marks,
            style: Style::Markers { size: 5 },
            color: Some((0, 0, 0)),
        });
    }
    for s in &br.special {
        let label = match s.wheelset {
            Some(w) => format!("G{}", w + 1),
            None => match s.kind.name() {
                "fold" => "SN".into(),
                "period-doubling" => "PD".into(),
                "pitchfork" => "PF".into(),
                "neimark-sacker" => "NS".into(),
                k => k.to_string(),
            },
        };
        fig.annotations.push(Annotation {
            x: s.param * scale,
            y: at(s.param),
            text: label,
        });
    }
    save_figure(&fig, &a.output.out.join("branch")).map_err(|e| e.to_string())?;
    Ok(())
}
