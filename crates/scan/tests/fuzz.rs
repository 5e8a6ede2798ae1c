//! Property ("fuzz") test of the two paths a user's numbers take: simulation + n-p-q
//! classification (what `huntmap simulate` runs, `diagram::attractor_at`) and shooting
//! (`huntmap_shooting::shoot`) from a simulated section point.
//!
//! Random parameter sets (a few of the bogie's parameters perturbed within their physical
//! range, somewhat outside it, or to edge values: 0, negative, tiny, huge, NaN, +-inf) and
//! random initial states (small, past the flange, huge enough to blow up, non-finite, the
//! centred equilibrium), drawn by a xorshift generator with a fixed seed, so every run sees
//! the same cases. The properties:
//!
//! - nothing panics (each case runs under `catch_unwind`; a panic fails with the case's seed);
//! - `Params::validate`, `Params::set`, `Params::apply_assignment` (`--set`),
//!   `Params::from_toml_str` (parameter files) and a scan file's `[params]` agree with the
//!   physical ranges written out below (an independent table), and refuse a bad value with
//!   one line naming the field and the value;
//! - `simulate` refuses exactly the invalid inputs (bad parameters, bad settings, a
//!   non-finite initial state), with one line; for every valid input it returns an outcome,
//!   whatever the numerics do (blow-up, step-size underflow, step limit are `diverged` or
//!   `unresolved` cells), and the classified attractor is consistent with its recording;
//! - shooting returns either an orbit that re-integrates to itself or one of its error values
//!   (Newton divergence, no return, integration failure...), never a panic.
//!
//! `fuzz_simulate_and_shoot` (40 cases, short simulated times) runs with `cargo test`;
//! `fuzz_simulate_and_shoot_long` (400 cases, longer times, wider perturbations) is ignored
//! and runs with `make test-long`.

// The checks are written so that NaN fails them (`!(x <= limit)`, `ensure!(a < b)`).
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use huntmap_model::state::{self, DIM, Y_T};
use huntmap_model::{Bogie, ModelError, Param, Params};
use huntmap_ode::{Direction, Dop853, Section, Settings};
use huntmap_scan::diagram::attractor_at;
use huntmap_scan::simulate::STEP_LIMIT;
use huntmap_scan::{ClassifySettings, EarlyStop, Kind, Outcome, ScanError, SimSettings};
use huntmap_shooting::{shoot, PoincareSection, ShootingError, ShootingSettings};
use huntmap_testkit::panic_message;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::time::{Duration, Instant};

/// xorshift64* (Vigna 2016), the workspace's test generator.
use huntmap_testkit::XorShift as Rng;

/// The physical range of a parameter, written out independently of the model crate.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Range {
    Positive,
    NonNegative,
    Finite,
    Angle,
}

fn range_of(p: Param) -> Range {
    match p.name() {
        "m_t" | "m_w" | "I_tx" | "I_tz" | "I_wz" | "b1" | "b2" | "r0" | "eta" | "b" | "mu"
        | "W" | "v" => Range::Positive,
        "h1" | "h2" | "eps0" | "sigma" | "d_e" => Range::Finite,
        "delta0" => Range::Angle,
        _ => Range::NonNegative,
    }
}

fn admissible(r: Range, v: f64) -> bool {
    v.is_finite()
        && match r {
            Range::Positive => v > 0.0,
            Range::NonNegative => v >= 0.0,
            Range::Finite => true,
            Range::Angle => (0.0..std::f64::consts::FRAC_PI_2).contains(&v),
        }
}

/// Every field of `Params` (the alias `K_py` left out).
fn fields() -> Vec<Param> {
    Param::ALL
        .iter()
        .copied()
        .filter(|&p| p != Param::K_py)
        .collect()
}

/// Sets a field without validation, by name (the struct's fields are public).
fn set_raw(p: &mut Params, which: Param, v: f64) {
    match which.name() {
        "m_t" => p.m_t = v,
        "m_w" => p.m_w = v,
        "I_tx" => p.I_tx = v,
        "I_tz" => p.I_tz = v,
        "I_wy" => p.I_wy = v,
        "I_wz" => p.I_wz = v,
        "K_px" => p.K_px = v,
        "K_py1" => p.K_py1 = v,
        "K_py2" => p.K_py2 = v,
        "K_py3" => p.K_py3 = v,
        "K_pz" => p.K_pz = v,
        "C_px" => p.C_px = v,
        "C_py" => p.C_py = v,
        "C_pz" => p.C_pz = v,
        "K_sx" => p.K_sx = v,
        "K_sy" => p.K_sy = v,
        "K_sz" => p.K_sz = v,
        "C_sx" => p.C_sx = v,
        "C_sy" => p.C_sy = v,
        "C_sz" => p.C_sz = v,
        "b1" => p.b1 = v,
        "b2" => p.b2 = v,
        "l1" => p.l1 = v,
        "h1" => p.h1 = v,
        "h2" => p.h2 = v,
        "r0" => p.r0 = v,
        "eta" => p.eta = v,
        "b" => p.b = v,
        "mu" => p.mu = v,
        "K_r" => p.K_r = v,
        "lambda" => p.lambda = v,
        "W" => p.W = v,
        "f11" => p.f11 = v,
        "f22" => p.f22 = v,
        "f23" => p.f23 = v,
        "f33" => p.f33 = v,
        "delta0" => p.delta0 = v,
        "eps0" => p.eps0 = v,
        "sigma" => p.sigma = v,
        "d_e" => p.d_e = v,
        "v" => p.v = v,
        other => panic!("test table lacks parameter {other}"),
    }
}

/// Writes a parameter without validation (the alias `K_py` writes the three per-wheelset
/// stiffnesses), as a deserialised or hand-built `Params` would hold it.
fn put(p: &mut Params, which: Param, v: f64) {
    if which == Param::K_py {
        for q in [Param::K_py1, Param::K_py2, Param::K_py3] {
            put(p, q, v);
        }
        return;
    }
    set_raw(p, which, v);
    assert_eq!(
        p.get(which).to_bits(),
        v.to_bits(),
        "set_raw({})",
        which.name()
    );
}

/// The lengths and widths of one fuzz run.
struct Config {
    cases: usize,
    seed: u64,
    /// Range of the transient and the record [s].
    transient: (f64, f64),
    record: (f64, f64),
    /// "Somewhat outside" the range: the typical value times 10^u, |u| <= this.
    decades: f64,
    /// Time allowed for the whole run (a hang is a failure too).
    budget: Duration,
}

/// How a parameter value was drawn.
#[derive(Clone, Copy, Debug, PartialEq)]
enum How {
    Within,
    Outside,
    Edge,
}

/// A magnitude typical of the parameter (its default, or a plausible one where that is 0).
fn typical(p: Param) -> f64 {
    let d = Params::criterion().get(p);
    if d != 0.0 {
        d.abs()
    } else if p.name().starts_with("C_") {
        5e4
    } else {
        0.05
    }
}

fn draw_value(rng: &mut Rng, p: Param, cfg: &Config) -> (f64, How) {
    let d = Params::criterion().get(p);
    let t = typical(p);
    let u = rng.unit();
    if u < 0.5 {
        // Within the physical range: the default times a factor in [1/2, 2] (or, for a zero
        // default, a value of the typical size, signed where the range allows).
        let base = if d != 0.0 {
            d
        } else if range_of(p) == Range::Finite {
            t * rng.uniform(-1.0, 1.0)
        } else {
            t * rng.unit()
        };
        let mut v = base * 2f64.powf(rng.uniform(-1.0, 1.0));
        if range_of(p) == Range::Angle {
            v = v.min(1.2);
        }
        (v, How::Within)
    } else if u < 0.75 {
        let mut v = t * 10f64.powf(rng.uniform(-cfg.decades, cfg.decades));
        if rng.chance(0.2) {
            v = -v;
        }
        (v, How::Outside)
    } else {
        let v = rng.pick(&[
            0.0,
            -0.0,
            -t,
            -f64::MIN_POSITIVE,
            f64::MIN_POSITIVE,
            1e-300,
            1e300,
            -1e300,
            f64::MAX,
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            std::f64::consts::FRAC_PI_2,
        ]);
        (v, How::Edge)
    }
}

/// A random initial state, and what kind it is.
fn draw_state(rng: &mut Rng) -> ([f64; DIM], &'static str) {
    let mut x = [0.0; DIM];
    let kind = match rng.below(10) {
        0..=3 => {
            x[state::y_w(0)] = rng.uniform(-0.01, 0.01);
            for (i, xi) in x.iter_mut().enumerate() {
                if rng.chance(0.3) {
                    *xi = if i < DIM / 2 {
                        rng.uniform(-0.05, 0.05)
                    } else {
                        rng.uniform(-1e-3, 1e-3)
                    };
                }
            }
            "small"
        }
        4 | 5 => {
            let i = rng.below(3);
            x[state::y_w(i)] = rng.uniform(0.01, 0.08) * if rng.chance(0.5) { 1.0 } else { -1.0 };
            x[state::vy_w(i)] = rng.uniform(-1.0, 1.0);
            "past the flange"
        }
        6 | 7 => {
            let i = rng.below(DIM);
            x[i] = 10f64.powf(rng.uniform(1.0, 300.0)) * if rng.chance(0.5) { 1.0 } else { -1.0 };
            "huge"
        }
        8 => {
            x = state::hunting_start();
            x[rng.below(DIM)] = rng.pick(&[f64::NAN, f64::INFINITY, f64::NEG_INFINITY]);
            "non-finite"
        }
        _ => "centred",
    };
    (x, kind)
}

/// Random simulation settings; sometimes one invalid field (returned by name).
fn draw_settings(rng: &mut Rng, cfg: &Config) -> (SimSettings, Option<&'static str>) {
    let mut s = SimSettings {
        transient: if rng.chance(0.2) {
            0.0
        } else {
            rng.uniform(cfg.transient.0, cfg.transient.1)
        },
        record: rng.uniform(cfg.record.0, cfg.record.1),
        rtol: 10f64.powf(rng.uniform(-10.0, -6.0)),
        atol: 1e-10,
        lyapunov: rng.chance(0.5),
        lyapunov_renorm: 0.5,
        derail: 0.1,
        sample_dt: if rng.chance(0.2) { 0.01 } else { 0.0 },
        early_stop: rng.chance(0.3).then_some(EarlyStop {
            tol: 1e-6,
            n_max: 8,
        }),
    };
    let bad = if rng.chance(0.06) {
        Some(match rng.below(4) {
            0 => {
                s.record = f64::NAN;
                "record"
            }
            1 => {
                s.transient = -1.0;
                "transient"
            }
            2 => {
                s.rtol = 0.5;
                "rtol"
            }
            _ => {
                s.derail = 0.0;
                "derail"
            }
        })
    } else {
        None
    };
    (s, bad)
}

fn toml_float(v: f64) -> String {
    if v.is_nan() {
        "nan".into()
    } else if v == f64::INFINITY {
        "inf".into()
    } else if v == f64::NEG_INFINITY {
        "-inf".into()
    } else {
        format!("{v:e}")
    }
}

/// Tallies of what the cases exercised.
#[derive(Default, Debug)]
struct Tally {
    params_rejected: usize,
    settings_rejected: usize,
    state_rejected: usize,
    simulated: usize,
    kinds: std::collections::BTreeMap<String, usize>,
    step_limit: usize,
    shoot_ok: usize,
    shoot_err: std::collections::BTreeMap<&'static str, usize>,
    slowest: (Duration, usize, u64),
}

fn one_line(what: &str, msg: &str) -> Result<(), String> {
    if msg.is_empty() || msg.contains('\n') {
        return Err(format!("{what}: not one line: {msg:?}"));
    }
    Ok(())
}

/// The message names one of the invalid (field, value) pairs.
fn names_a_bad_pair(what: &str, msg: &str, bad: &[(Param, f64)]) -> Result<(), String> {
    one_line(what, msg)?;
    // The alias K_py is stored (and reported by `validate`) as K_py1..3; a value may be
    // written plainly or, when long, in exponent form.
    let names = |p: Param| -> Vec<&'static str> {
        if p == Param::K_py {
            vec!["K_py", "K_py1", "K_py2", "K_py3"]
        } else {
            vec![p.name()]
        }
    };
    if bad.iter().any(|&(p, v)| {
        names(p).iter().any(|n| {
            msg.contains(&format!(" {n} = {v}:")) || msg.contains(&format!(" {n} = {v:e}:"))
        })
    }) {
        Ok(())
    } else {
        Err(format!(
            "{what}: {msg:?} names none of the bad values {:?}",
            bad.iter().map(|(p, v)| (p.name(), *v)).collect::<Vec<_>>()
        ))
    }
}

macro_rules! ensure {
    ($cond:expr, $($fmt:tt)*) => {
        if !$cond {
            return Err(format!($($fmt)*));
        }
    };
}

/// The parameter checks of one case: `validate`, `set`, `apply_assignment` and the TOML
/// reader agree with the range table and name what they refuse.
fn check_params(draws: &[(Param, f64)], raw: &Params) -> Result<bool, String> {
    let bad: Vec<(Param, f64)> = draws
        .iter()
        .copied()
        .filter(|&(p, v)| !admissible(range_of(p), v))
        .collect();
    let valid = bad.is_empty();
    match raw.validate() {
        Ok(()) => ensure!(valid, "validate accepted {bad:?}"),
        Err(e) => {
            ensure!(!valid, "validate refused valid values: {e}");
            ensure!(
                matches!(e, ModelError::InvalidParameter { .. }),
                "validate: {e:?}"
            );
            names_a_bad_pair("validate", &e.to_string(), &bad)?;
        }
    }
    // Params::set and the CLI's --set NAME=VALUE, one value at a time.
    let mut by_set = Params::criterion();
    let mut by_assignment = Params::criterion();
    for &(p, v) in draws {
        let ok = admissible(range_of(p), v);
        let before = by_set.clone();
        match by_set.set(p, v) {
            Ok(()) => ensure!(ok, "set({}, {v}) accepted", p.name()),
            Err(e) => {
                ensure!(!ok, "set({}, {v}) refused: {e}", p.name());
                names_a_bad_pair("set", &e.to_string(), &[(p, v)])?;
                ensure!(
                    by_set == before,
                    "a refused set({}) changed Params",
                    p.name()
                );
            }
        }
        match by_assignment.apply_assignment(&format!("{}={v}", p.name())) {
            Ok(()) => ensure!(ok, "--set {}={v} accepted", p.name()),
            Err(e) => {
                ensure!(!ok, "--set {}={v} refused: {e}", p.name());
                names_a_bad_pair("--set", &e.to_string(), &[(p, v)])?;
            }
        }
    }
    ensure!(by_set.validate().is_ok(), "set let an invalid value in");
    ensure!(by_set == by_assignment, "set and --set disagree");
    // A parameter file with the same keys.
    let text: String = draws
        .iter()
        .map(|(p, v)| format!("{} = {}\n", p.name(), toml_float(*v)))
        .collect();
    match Params::from_toml_str(&text) {
        Ok(q) => {
            ensure!(valid, "parameter file accepted {bad:?}:\n{text}");
            ensure!(&q == raw, "parameter file read as {q:?}, wanted {raw:?}");
        }
        Err(e) => {
            ensure!(!valid, "parameter file refused valid values: {e}\n{text}");
            names_a_bad_pair("parameter file", &e.to_string(), &bad)?;
        }
    }
    // The same keys as a scan file's [params] (`huntmap scan`): by default also inside the
    // physical ranges (`Param::physical`), with `allow_unphysical = true` as above.
    let physical = valid
        && draws.iter().all(|&(p, v)| {
            let (lo, hi) = p.physical();
            (lo..=hi).contains(&v)
        });
    match huntmap_scan::scanfile::parse(&format!("{QUICK_SCAN}\n[params]\n{text}")) {
        Ok(_) => ensure!(physical, "scan file accepted unphysical values:\n{text}"),
        Err(e) => {
            ensure!(!physical, "scan file refused physical values: {e}\n{text}");
            ensure!(!e.to_string().contains('\n'), "scan file: two lines: {e}");
        }
    }
    let spec = format!("allow_unphysical = true\n{QUICK_SCAN}\n[params]\n{text}");
    match huntmap_scan::scanfile::parse(&spec) {
        Ok(sp) => {
            ensure!(valid, "scan file accepted {bad:?}:\n{text}");
            ensure!(
                sp.params == *raw,
                "scan file [params] read as {:?}",
                sp.params
            );
        }
        Err(e) => {
            ensure!(!valid, "scan file refused valid values: {e}\n{text}");
            names_a_bad_pair("scan file", &e.to_string(), &bad)?;
        }
    }
    Ok(valid)
}

/// A valid scan file (the one tests/scan_cli.rs runs), for its [params] table.
const QUICK_SCAN: &str = include_str!("../../../scans/quick-test.toml");

/// Consistency of a classified outcome with its recording.
fn check_outcome(
    att: &huntmap_scan::Attractor,
    out: &Outcome,
    sim: &SimSettings,
    cls: &ClassifySettings,
) -> Result<(), String> {
    ensure!(
        att.wheelsets.len() == 3,
        "{} wheelsets",
        att.wheelsets.len()
    );
    let t_end = sim.transient + sim.record + 1e-9;
    match out {
        Outcome::Diverged { t, reason, partial } => {
            one_line("diverged reason", reason)?;
            ensure!(
                t.is_finite() && *t >= 0.0 && *t <= t_end,
                "diverged at t = {t}"
            );
            if reason.starts_with(STEP_LIMIT) {
                ensure!(att.kind == Kind::Unresolved, "step limit -> {:?}", att.kind);
            } else {
                ensure!(att.kind == Kind::Diverged, "{reason} -> {:?}", att.kind);
                ensure!(
                    att.diverged.as_deref() == Some(reason.as_str()),
                    "diverged reason lost"
                );
                ensure!(
                    att.wheelsets.iter().all(|w| w.symbol == "diverged"),
                    "diverged symbols"
                );
            }
            if let Some(rest) = reason.strip_prefix("|y_w") {
                let i: usize = rest[..1].parse().map_err(|_| reason.clone())?;
                let y = partial.final_state[state::y_w(i - 1)];
                ensure!(
                    !(y.abs() <= sim.derail),
                    "{reason}, but y_w{i} = {y} at the end"
                );
            }
        }
        Outcome::Finished(rec) => {
            ensure!(
                att.kind != Kind::Diverged,
                "finished run classified diverged"
            );
            ensure!(
                rec.t0 <= rec.t1 && rec.t1 <= t_end,
                "record [{}, {}]",
                rec.t0,
                rec.t1
            );
            ensure!(
                rec.final_state.iter().all(|v| v.is_finite()),
                "non-finite final state"
            );
            let within = |t: f64| t >= rec.t0 - 1e-9 && t <= rec.t1 + 1e-9;
            for (points, rising) in [(&rec.sigma_t, true), (&rec.sigma_t_falling, false)] {
                for w in points.windows(2) {
                    ensure!(w[0].t <= w[1].t, "section points out of order");
                }
                for p in points.iter() {
                    ensure!(
                        within(p.t),
                        "section point at t = {} outside the record",
                        p.t
                    );
                    ensure!(
                        p.x.iter().all(|v| v.is_finite()),
                        "non-finite section point"
                    );
                    let (y, yd) = (p.x[Y_T], p.x[state::VY_T]);
                    ensure!(
                        y.abs() <= 1e-7 * (1.0 + yd.abs()),
                        "sigma_t point off the section: y_t = {y}"
                    );
                    ensure!(
                        if rising { yd >= -1e-9 } else { yd <= 1e-9 },
                        "crossing of y_t = 0 in the wrong direction: ydot_t = {yd}"
                    );
                }
            }
            for m in &rec.impacts {
                ensure!(within(m.t) && m.wheelset < 3, "impact {m:?}");
                let sign = match m.side {
                    huntmap_scan::Side::Right => 1.0,
                    huntmap_scan::Side::Left => -1.0,
                };
                ensure!(m.velocity * sign >= -1e-9, "impact {m:?} against its side");
            }
            for (i, w) in att.wheelsets.iter().enumerate() {
                ensure!(
                    w.max_abs_y.is_finite() && w.max_abs_y >= 0.0 && w.max_abs_y < 2.0 * sim.derail,
                    "wheelset {i}: max |y| = {} in a run that stayed on the track",
                    w.max_abs_y
                );
            }
            if let Some(l) = att.lyapunov {
                ensure!(l.is_finite(), "Lyapunov exponent {l}");
            }
        }
    }
    match att.kind {
        Kind::Periodic => {
            let n = att.n.ok_or("periodic without n")?;
            ensure!((1..=cls.n_max).contains(&n), "n = {n}");
            let t = att.period.ok_or("periodic without a period")?;
            ensure!(t > 0.0 && t <= sim.record + 1e-9, "period {t}");
            ensure!(
                att.sigma_t.len() == n,
                "{} sigma_t values for n = {n}",
                att.sigma_t.len()
            );
            ensure!(att.symmetric.is_some(), "periodic without S/AS");
            for w in &att.wheelsets {
                let (p, q) = (w.p.ok_or("no p")?, w.q.ok_or("no q")?);
                ensure!(w.symbol == format!("{n}-{p}-{q}"), "symbol {}", w.symbol);
                ensure!(
                    w.impact_velocities_left.len() == p && w.impact_velocities_right.len() == q,
                    "impact velocities do not match {}",
                    w.symbol
                );
            }
        }
        Kind::Stationary => ensure!(
            att.wheelsets.iter().all(|w| w.symbol == "SHM"),
            "stationary but not SHM"
        ),
        Kind::Chaotic | Kind::QuasiPeriodic => {
            let l = att.lyapunov.ok_or("gray class without an exponent")?;
            ensure!(
                (l > cls.chaos_threshold) == (att.kind == Kind::Chaotic),
                "exponent {l} classified {:?}",
                att.kind
            );
        }
        Kind::UnstableEquilibrium => {
            let g = att
                .growth
                .ok_or("unstable equilibrium without a growth rate")?;
            ensure!(g > 0.0 && g.is_finite(), "growth rate {g}");
        }
        Kind::Unresolved | Kind::Diverged => {}
    }
    Ok(())
}

fn shooting_settings(rng: &mut Rng) -> ShootingSettings {
    ShootingSettings {
        rtol: 1e-9,
        atol: 1e-11,
        newton_tol: 1e-7,
        max_iter: 5,
        min_damping: 0.125,
        t_max: 2.0,
        segments: if rng.chance(0.25) { 2 } else { 1 },
        max_steps: 20_000,
        trivial_tol: 1e-4,
        ..ShootingSettings::default()
    }
}

/// Shoots from `guess`: an orbit must re-integrate to itself, an error must be a numerical
/// failure (one line), not a complaint about the (valid) settings.
fn check_shoot(
    bogie: &Bogie,
    guess: &[f64; DIM],
    n: usize,
    s: &ShootingSettings,
    tally: &mut Tally,
) -> Result<(), String> {
    let section = PoincareSection::rising(Y_T, 0.0);
    match shoot(bogie.clone(), section, guess, n, s) {
        Ok(o) => {
            ensure!(
                o.x0.len() == DIM && o.x0.iter().all(|v| v.is_finite()),
                "orbit x0 {:?}",
                o.x0
            );
            ensure!(
                o.x0[Y_T].abs() <= 1e-9,
                "orbit off the section: y_t = {}",
                o.x0[Y_T]
            );
            ensure!(
                o.period.is_finite() && o.period > 0.0 && o.period <= s.t_max * n as f64,
                "period {}",
                o.period
            );
            ensure!(o.residual < s.newton_tol, "residual {}", o.residual);
            ensure!(
                o.multipliers.len() == DIM,
                "{} multipliers",
                o.multipliers.len()
            );
            ensure!(
                o.trivial_multiplier_error <= s.trivial_tol,
                "trivial multiplier off by {}",
                o.trivial_multiplier_error
            );
            // Independent check: integrate the orbit's point for n returns to sigma_t.
            let settings = Settings {
                rtol: 1e-11,
                atol: 1e-13,
                max_steps: 1_000_000,
                ..Settings::default()
            };
            let mut ode = Dop853::new(bogie.clone(), 0.0, &o.x0, 1.5 * o.period + 0.1, settings)
                .and_then(|d| d.with_sections(vec![Section::terminal(Y_T, 0.0, Direction::Rising)]))
                .map_err(|e| format!("re-integration: {e}"))?;
            let mut t = 0.0;
            for k in 0..n {
                t = ode
                    .step_to_event(0)
                    .map_err(|e| format!("re-integration: {e}"))?
                    .ok_or(format!(
                        "the orbit does not return a {}th time by t = {} (n = {n}, period {}, \
                         ydot_t = {:e}, |mu|max = {:e}, x0 = {:?}, {} iterations, residual {:e}, \
                         params {:?})",
                        k + 1,
                        ode.t(),
                        o.period,
                        o.x0[state::VY_T],
                        o.max_nontrivial_modulus(),
                        o.x0,
                        o.iterations,
                        o.residual,
                        bogie.params
                    ))?;
            }
            let growth = o.max_nontrivial_modulus().max(1.0);
            ensure!(
                (t - o.period).abs() <= 1e-6 * growth * o.period,
                "orbit returns at {t}, period {}",
                o.period
            );
            let err = ode
                .state()
                .iter()
                .zip(&o.x0)
                .map(|(a, b)| (a - b).abs() / (1.0 + b.abs()))
                .fold(0.0, f64::max);
            ensure!(err <= 1e-5 * growth, "orbit does not close: {err:e}");
            tally.shoot_ok += 1;
        }
        Err(e) => {
            one_line("shooting error", &e.to_string())?;
            let name = match e {
                ShootingError::NewtonDiverged { .. } => "Newton diverged",
                ShootingError::NoReturn { .. } => "no return",
                ShootingError::SingularJacobian { .. } => "singular Jacobian",
                ShootingError::Degenerate { .. } => "degenerate",
                ShootingError::Collapsed { .. } => "collapsed",
                ShootingError::Eigenvalues { .. } => "eigenvalues",
                ShootingError::Integration(_) => "integration",
                other => return Err(format!("shooting refused valid settings: {other}")),
            };
            *tally.shoot_err.entry(name).or_default() += 1;
        }
    }
    Ok(())
}

/// One case: parameters, settings, initial state, then simulation and shooting.
fn case(seed: u64, cfg: &Config, tally: &mut Tally) -> Result<(), String> {
    let mut rng = Rng::new(seed);
    // A few distinct parameters, the alias K_py first (as a parameter file applies it).
    let all = Param::ALL;
    let mut chosen: Vec<Param> = Vec::new();
    let k = 1 + rng.below(4);
    while chosen.len() < k {
        let p = rng.pick(all);
        if !chosen.contains(&p) {
            chosen.push(p);
        }
    }
    if rng.chance(0.7) && !chosen.contains(&Param::v) {
        chosen.push(Param::v); // the speed `huntmap simulate --v` sets
    }
    chosen.sort_by_key(|p| (*p != Param::K_py, p.name()));
    let mut draws = Vec::new();
    let mut raw = Params::criterion();
    for &p in &chosen {
        let (v, _how) = if p == Param::v && rng.chance(0.8) {
            (rng.uniform(20.0, 250.0), How::Within)
        } else {
            draw_value(&mut rng, p, cfg)
        };
        draws.push((p, v));
        put(&mut raw, p, v);
    }
    let valid = check_params(&draws, &raw)?;
    let (x0, state_kind) = draw_state(&mut rng);
    let (sim, bad_setting) = draw_settings(&mut rng, cfg);
    let cls = ClassifySettings::default();
    let bogie = Bogie::new(raw.clone());
    let result = attractor_at(&bogie, &x0, &sim, &cls);
    let finite = x0.iter().all(|v| v.is_finite());
    let shoot_s = shooting_settings(&mut rng);
    let guess = match (&result, bad_setting, valid, finite) {
        (_, Some(field), _, _) => {
            let e = result.err().ok_or(format!("setting {field} accepted"))?;
            ensure!(
                matches!(e, ScanError::InvalidSetting { field: f, .. } if f == field),
                "bad {field}: {e:?}"
            );
            one_line("setting error", &e.to_string())?;
            tally.settings_rejected += 1;
            return Ok(());
        }
        (Err(e), None, false, _) => {
            let bad: Vec<_> = draws
                .iter()
                .copied()
                .filter(|&(p, v)| !admissible(range_of(p), v))
                .collect();
            names_a_bad_pair("simulate", &e.to_string(), &bad)?;
            tally.params_rejected += 1;
            // Shooting does not know the bogie's ranges: the raw field must still not panic it.
            finite.then_some((x0, 1))
        }
        (Ok(_), None, false, _) => return Err(format!("simulate accepted invalid {draws:?}")),
        (Err(e), None, true, false) => {
            one_line("initial state error", &e.to_string())?;
            tally.state_rejected += 1;
            None
        }
        (Ok(_), None, true, false) => return Err("simulate accepted a non-finite state".into()),
        (Err(e), None, true, true) => {
            return Err(format!(
                "simulate failed instead of classifying ({state_kind} state, {draws:?}): {e}"
            ))
        }
        (Ok((att, out)), None, true, true) => {
            check_outcome(att, out, &sim, &cls)
                .map_err(|e| format!("{e} ({state_kind} state, {draws:?}, {sim:?})"))?;
            tally.simulated += 1;
            *tally.kinds.entry(format!("{:?}", att.kind)).or_default() += 1;
            if matches!(out, Outcome::Diverged { reason, .. } if reason.starts_with(STEP_LIMIT)) {
                tally.step_limit += 1;
            }
            match out {
                Outcome::Finished(rec) => Some(match rec.sigma_t.last() {
                    Some(p) => (p.x, att.n.unwrap_or(1).min(2)),
                    None => (rec.final_state, 1),
                }),
                Outcome::Diverged { .. } => Some((x0, 1)),
            }
        }
    };
    if let Some((g, n)) = guess {
        check_shoot(&bogie, &g, n, &shoot_s, tally)?;
    }
    Ok(())
}

fn run(cfg: Config) {
    let start = Instant::now();
    let mut tally = Tally::default();
    let mut failures = Vec::new();
    let mut seeder = Rng::new(cfg.seed);
    // HUNTMAP_FUZZ_SEED=0x... reruns the one case of that seed (as printed by a failure).
    let only = std::env::var("HUNTMAP_FUZZ_SEED")
        .ok()
        .and_then(|s| u64::from_str_radix(s.trim_start_matches("0x"), 16).ok());
    for k in 0..cfg.cases {
        let seed = seeder.next();
        if only.is_some_and(|s| s != seed) {
            continue;
        }
        let t = Instant::now();
        let r = catch_unwind(AssertUnwindSafe(|| case(seed, &cfg, &mut tally)));
        let took = t.elapsed();
        if took > tally.slowest.0 {
            tally.slowest = (took, k, seed);
        }
        match r {
            Ok(Ok(())) => {}
            Ok(Err(e)) => failures.push(format!("case {k} (seed {seed:#x}): property: {e}")),
            Err(p) => {
                let msg = panic_message(&*p);
                failures.push(format!("case {k} (seed {seed:#x}): PANIC: {msg}"));
            }
        }
        assert!(
            start.elapsed() < cfg.budget,
            "fuzz run over its time budget ({:?}) after case {k}",
            cfg.budget
        );
    }
    println!(
        "{} cases in {:.1} s: {tally:?}",
        cfg.cases,
        start.elapsed().as_secs_f64()
    );
    assert!(
        failures.is_empty(),
        "{} failing cases:\n{}",
        failures.len(),
        failures.join("\n")
    );
    if only.is_some() {
        return;
    }
    // The generator must have reached every path the properties are about.
    assert!(
        tally.params_rejected > 0,
        "no invalid parameter set drawn: {tally:?}"
    );
    assert!(
        tally.state_rejected > 0,
        "no non-finite state drawn: {tally:?}"
    );
    assert!(
        tally.kinds.get("Diverged").copied().unwrap_or(0) > 0,
        "nothing diverged: {tally:?}"
    );
    assert!(
        tally
            .kinds
            .iter()
            .any(|(k, _)| k == "Periodic" || k == "Stationary"),
        "no attractor classified: {tally:?}"
    );
    assert!(
        !tally.shoot_err.is_empty(),
        "shooting never failed: {tally:?}"
    );
}

#[test]
fn fuzz_simulate_and_shoot() {
    run(Config {
        cases: 40,
        seed: 0x5eed_0007,
        transient: (0.2, 1.0),
        record: (0.5, 1.0),
        decades: 2.0,
        budget: Duration::from_secs(45),
    });
}

#[test]
#[ignore = "long: make test-long"]
fn fuzz_simulate_and_shoot_long() {
    run(Config {
        cases: 400,
        seed: 0x1077_0007,
        transient: (0.5, 5.0),
        record: (1.0, 5.0),
        decades: 4.0,
        budget: Duration::from_secs(1800),
    });
}

/// Every field against every kind of edge value (the random cases pick a few fields each).
#[test]
fn every_field_is_range_checked_by_name() {
    let probes = [
        -1.0,
        -0.0,
        0.0,
        f64::MIN_POSITIVE,
        1.0,
        std::f64::consts::FRAC_PI_2,
        1e300,
        f64::NAN,
        f64::INFINITY,
        f64::NEG_INFINITY,
    ];
    for p in fields() {
        for v in probes {
            let mut raw = Params::criterion();
            put(&mut raw, p, v);
            let draws = [(p, v)];
            let valid = check_params(&draws, &raw).unwrap_or_else(|e| panic!("{}: {e}", p.name()));
            assert_eq!(valid, admissible(range_of(p), v), "{} = {v}", p.name());
        }
    }
}
