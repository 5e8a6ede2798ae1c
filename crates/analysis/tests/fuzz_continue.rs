//! Property ("fuzz") test of the continuation path a user's numbers take (what
//! `huntmap continue` runs): a section point by simulation (`branches::section_point`), the
//! start orbit by shooting (`branches::start_orbit`) and the period-1 branch through it
//! (`branches::follow`, the half-period map for a symmetric start, the full return map
//! otherwise), over a short speed range.
//!
//! Random parameter sets (a few of the bogie's parameters perturbed within a plausible band
//! around the criterion values, or wildly but still inside their physical range so that
//! `Params::validate` passes), a random starting speed v in [90, 140] m/s and a range of
//! ±2 m/s around it, drawn by a xorshift generator with a fixed seed, so every run sees the
//! same cases. The properties:
//!
//! - nothing panics (each case runs under `catch_unwind`; a panic fails with the case);
//! - each case ends either with an `Err(String)` of one non-empty line (from any of the three
//!   steps), or with a branch whose `end` is non-empty and whose points all have a finite
//!   parameter within the range (±1e-9), a finite section point, a finite period > 0 and
//!   finite multipliers.
//!
//! `fuzz_continue` (6 cases) runs with `cargo test`; `fuzz_continue_long` (40 cases) is
//! ignored and runs with `make test-long`.

// The checks are written so that NaN fails them (`!(x > 0.0)`).
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use huntmap_analysis::branches::{follow, section_point, start_orbit};
use huntmap_analysis::Formulation;
use huntmap_detect::orbits::{OrbitBranch, OrbitPoint};
use huntmap_detect::SpecialPoint;
use huntmap_model::{Bogie, Param, Params};
use huntmap_testkit::panic_message;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::time::Instant;

/// xorshift64* (Vigna 2016), the workspace's test generator.
use huntmap_testkit::XorShift as Rng;

/// The parameters that are perturbed, and whether 0 is in their physical range.
const PERTURBED: &[(Param, bool)] = &[
    (Param::m_t, false),
    (Param::m_w, false),
    (Param::I_tz, false),
    (Param::I_wz, false),
    (Param::K_px, true),
    (Param::K_py, true),
    (Param::K_sy, true),
    (Param::C_sy, true),
    (Param::C_py, true),
    (Param::mu, false),
    (Param::lambda, true),
    (Param::eta, false),
    (Param::K_r, true),
    (Param::W, false),
    (Param::f11, true),
    (Param::f22, true),
    (Param::h1, true),
    (Param::delta0, true),
];

/// One drawn case.
#[derive(Clone, Debug)]
struct Case {
    params: Params,
    /// What was changed, for the failure message.
    changes: Vec<String>,
    v: f64,
    direction: f64,
    range: (f64, f64),
}

fn draw_case(rng: &mut Rng, wild: f64) -> Case {
    let mut params = Params::criterion();
    let mut changes = vec![];
    for _ in 0..1 + rng.below(3) {
        let (p, zero_ok) = PERTURBED[rng.below(PERTURBED.len())];
        let old = params.get(p);
        let new = if rng.chance(wild) {
            // Wild: a factor 1/30..30 (log-uniform), or 0 where allowed; a zero default
            // (C_py) becomes a large damping instead.
            if zero_ok && rng.chance(0.2) {
                0.0
            } else if old == 0.0 {
                rng.uniform(0.0, 2.0e5)
            } else {
                old * 30f64.powf(rng.uniform(-1.0, 1.0))
            }
        } else if old == 0.0 {
            rng.uniform(0.0, 2.0e4)
        } else {
            old * rng.uniform(0.85, 1.15)
        };
        // Keep angles inside [0, pi/2).
        let new = if p == Param::delta0 {
            new.min(1.4)
        } else {
            new
        };
        if params.set(p, new).is_ok() {
            changes.push(format!("{}={new:e}", p.name()));
        }
    }
    let v = rng.uniform(90.0, 140.0);
    let direction = if rng.chance(0.5) { 1.0 } else { -1.0 };
    Case {
        params,
        changes,
        v,
        direction,
        range: (v - 2.0, v + 2.0),
    }
}

/// What a case ended with.
enum Ending {
    Refused(String),
    Branch(OrbitBranch),
}

fn run_case(c: &Case, sim_time: f64) -> Ending {
    let go = || -> Result<OrbitBranch, String> {
        let mut params = c.params.clone();
        params.set(Param::v, c.v).map_err(|e| e.to_string())?;
        let b = Bogie::new(params);
        let x0 = huntmap_model::state::hunting_start();
        let guess = section_point(&b, &x0, sim_time)?;
        let start = start_orbit(&b, &guess, c.v)?;
        let formulation = if start.symmetric {
            Formulation::Symmetric
        } else {
            Formulation::Full
        };
        let mut all = |_: &OrbitPoint, _: &[SpecialPoint]| true;
        follow(
            &c.params,
            Param::v,
            &start,
            formulation,
            c.direction,
            c.range,
            vec![],
            None,
            &mut all,
        )
        .map_err(String::from)
    };
    match go() {
        Ok(br) => Ending::Branch(br),
        Err(e) => Ending::Refused(e),
    }
}

/// The invariants of an ending; Err names the first one broken.
fn check(c: &Case, end: &Ending) -> Result<(), String> {
    match end {
        Ending::Refused(e) => {
            if e.trim().is_empty() || e.contains('\n') {
                return Err(format!("error is not one non-empty line: {e:?}"));
            }
        }
        Ending::Branch(br) => {
            if br.end == huntmap_continuation::End::Open || br.end.to_string().trim().is_empty() {
                return Err(format!("branch without an end: {:?}", br.end));
            }
            let (lo, hi) = c.range;
            for (i, pt) in br.points.iter().enumerate() {
                let bad = |what: String| Err(format!("point {i}: {what}"));
                if !(pt.p >= lo - 1e-9 && pt.p <= hi + 1e-9) {
                    return bad(format!("p = {} outside [{lo}, {hi}]", pt.p));
                }
                if !pt.x.iter().all(|v| v.is_finite()) {
                    return bad(format!("non-finite section point {:?}", pt.x));
                }
                if !(pt.period > 0.0 && pt.period.is_finite()) {
                    return bad(format!("period {}", pt.period));
                }
                if !pt
                    .multipliers
                    .iter()
                    .all(|(re, im)| re.is_finite() && im.is_finite())
                {
                    return bad(format!("multipliers {:?}", pt.multipliers));
                }
            }
        }
    }
    Ok(())
}

fn fuzz(seed: u64, cases: usize, wild: f64, sim_time: f64) {
    let mut rng = Rng::new(seed);
    let t_all = Instant::now();
    let mut failures = vec![];
    let (mut refused, mut branches, mut points) = (0, 0, 0);
    for k in 0..cases {
        let c = draw_case(&mut rng, wild);
        c.params
            .validate()
            .unwrap_or_else(|e| panic!("case {k}: drew invalid parameters: {e}"));
        let t0 = Instant::now();
        let r = catch_unwind(AssertUnwindSafe(|| run_case(&c, sim_time)));
        let dt = t0.elapsed().as_secs_f64();
        let what = match &r {
            Err(_) => "PANIC".to_string(),
            Ok(Ending::Refused(e)) => format!("Err: {e}"),
            Ok(Ending::Branch(br)) => format!(
                "{} points, {} special, end: {}",
                br.points.len(),
                br.special.len(),
                br.end
            ),
        };
        println!(
            "case {k}: v = {:.3} dir {:+} [{}] {dt:.2} s: {what}",
            c.v,
            c.direction,
            c.changes.join(", ")
        );
        match r {
            Err(p) => {
                let msg = panic_message(&*p);
                failures.push(format!("case {k} ({c:?}): panicked: {msg}"));
            }
            Ok(end) => {
                match &end {
                    Ending::Refused(_) => refused += 1,
                    Ending::Branch(br) => {
                        branches += 1;
                        points += br.points.len();
                    }
                }
                if let Err(e) = check(&c, &end) {
                    failures.push(format!("case {k} ({c:?}): {e}"));
                }
            }
        }
    }
    println!(
        "{cases} cases in {:.1} s: {branches} branches ({points} points), {refused} refused",
        t_all.elapsed().as_secs_f64()
    );
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn fuzz_continue() {
    fuzz(0x5eed_c0de_2026, 6, 0.4, 30.0);
}

#[test]
#[ignore]
fn fuzz_continue_long() {
    fuzz(0xb09e_1e55_0040, 40, 0.5, 60.0);
}
