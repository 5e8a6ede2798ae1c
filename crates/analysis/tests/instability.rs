//! The instability speed of period-1 hunting for the criterion parameters (new wheels), checked
//! against independent simulations on both sides of every located speed.

use huntmap_analysis::{instability, ramp_check, InstabilitySettings};
use huntmap_model::state::*;
use huntmap_model::{Bogie, Params};
use huntmap_scan::diagram::attractor_at;
use huntmap_scan::{Attractor, ClassifySettings, Kind, SimSettings};

fn attractor(v: f64, x0: &[f64; DIM], transient: f64) -> Attractor {
    attractor_of(&Params::criterion(), v, x0, transient)
}

/// Worn wheels at (K_px, K_py) and their instability speed (the match's settings: no way
/// down, the library's default of no family listing).
fn worn_design(k_px: f64, k_py: f64) -> (Params, huntmap_analysis::Instability) {
    let mut p = Params::preset(huntmap_model::Preset::Worn);
    p.set(huntmap_model::Param::K_px, k_px).unwrap();
    p.set(huntmap_model::Param::K_py, k_py).unwrap();
    let s = InstabilitySettings {
        down: false,
        ..InstabilitySettings::default()
    };
    let r = instability(&p, &s).unwrap();
    (p, r)
}

/// The attractor of `p` at speed v from x0, after `transient` s, from a 20 s record.
fn attractor_of(p: &Params, v: f64, x0: &[f64], transient: f64) -> Attractor {
    let mut p = p.clone();
    p.v = v;
    let s = SimSettings {
        transient,
        record: 20.0,
        lyapunov: false,
        ..SimSettings::default()
    };
    let x0: [f64; DIM] = x0.to_vec().try_into().unwrap();
    attractor_at(&Bogie::new(p), &x0, &s, &ClassifySettings::default())
        .unwrap()
        .0
}

#[test]
fn criterion_new_wheels_against_simulation() {
    let r = instability(&Params::criterion(), &InstabilitySettings::default()).unwrap();
    eprintln!("{r:?}");
    let (vi, vsb, vnc) = (
        r.v_instability.unwrap(),
        r.v_symmetry_breaking.unwrap(),
        r.v_nonlinear_critical.unwrap(),
    );
    assert_eq!(r.instability_kind.as_deref(), Some("period-doubling"));
    assert!(
        vnc < r.v_linear && r.v_linear < vsb && vsb < vi,
        "{vnc} < {} < {vsb} < {vi}",
        r.v_linear
    );
    assert!(r.precision < 1e-5);
    let x0 = huntmap_model::state::hunting_start();
    // Symmetric period 1 below the pitchfork, asymmetric period 1 between it and the period
    // doubling, period 2 above.
    let below = attractor(vsb - 0.3, &x0, 80.0);
    assert_eq!(
        (below.n, below.symmetric),
        (Some(1), Some(true)),
        "{below:?}"
    );
    let between = attractor(0.5 * (vsb + vi), &x0, 80.0);
    assert_eq!(
        (between.n, between.symmetric),
        (Some(1), Some(false)),
        "{between:?}"
    );
    let above = attractor(vi + 0.3, &x0, 80.0);
    assert_eq!(above.n, Some(2), "{above:?}");
    // Period-1 hunting just above the fold, none just below it (started on the orbit).
    // Started on the fold orbit itself.
    let fold = r
        .branches
        .iter()
        .filter(|(n, _)| n.starts_with("down"))
        .flat_map(|(_, b)| b.special.iter())
        .find(|s| s.kind == huntmap_detect::Kind::Fold && (s.param - vnc).abs() < 1e-6)
        .expect("the fold");
    let start: [f64; DIM] = huntmap_analysis::branches::sigma_t()
        .embed(&fold.u)
        .try_into()
        .unwrap();
    let just_above = attractor(vnc + 0.1, &start, 40.0);
    assert_eq!(just_above.n, Some(1), "{just_above:?}");
    let just_below = attractor(vnc - 0.1, &start, 40.0);
    assert_eq!(just_below.kind, Kind::Stationary, "{just_below:?}");
}

/// The nonlinear critical speed by True's definition, the lowest speed at which stable hunting
/// exists over every family found: at K_py = 4 MN/m (new wheels) the family reached at the
/// onset ends at its fold near 106.6 m/s, but a large-amplitude family that the ramp from above
/// reaches hunts lower, to its fold at the speed the quick map's critical.csv gives for that
/// line (`results/quick-vkpy/critical.csv`, v_fold 87.95676 m/s, found from the scan's own down
/// ramp). Simulations agree: from that family's lowest stable orbit the bogie hunts just above
/// v_nc and the motion dies out 0.3 m/s below it.
#[test]
fn nonlinear_critical_is_the_lowest_stable_hunting_of_any_family() {
    use huntmap_analysis::nonlinear_critical::NonlinearCriticalKind;
    let mut p = Params::criterion();
    p.set(huntmap_model::Param::K_py, 4e6).unwrap();
    let with_families = InstabilitySettings {
        families: true,
        ..InstabilitySettings::default()
    };
    let r = instability(&p, &with_families).unwrap();
    let vnc = r.v_nonlinear_critical.unwrap();
    assert_eq!(r.nonlinear_critical_kind, Some(NonlinearCriticalKind::Fold));
    let scan_fold = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../results/quick-vkpy/critical.csv"
    ))
    .unwrap()
    .lines()
    .find(|l| l.starts_with("4e6,"))
    .and_then(|l| l.split(',').nth(2).map(|v| v.parse::<f64>().unwrap()))
    .unwrap();
    assert!((vnc - scan_fold).abs() < 1e-3, "{vnc} vs {scan_fold}");
    // The family reached at the onset ends far higher, at its fold near 106.6 m/s: the check
    // below the lowest end is what finds the lower hunting, even without the family search.
    let used = r
        .lower_ends
        .iter()
        .find(|e| e.family == "the family used")
        .unwrap();
    assert!(used.v > 100.0, "{used:?}");
    let alone = instability(&p, &InstabilitySettings::default()).unwrap();
    let check = &alone.nonlinear_critical.as_ref().unwrap().ramp;
    assert!(check.hunting_below && check.checked_at > 100.0, "{check:?}");
    assert!((alone.v_nonlinear_critical.unwrap() - vnc).abs() < 1e-3);
    // Simulations from the lowest stable orbit of the family that ends lowest.
    let (from, x) = r
        .lower_ends
        .iter()
        .filter(|e| (e.v - vnc).abs() < 1e-9)
        .find_map(|e| e.lowest_stable.clone())
        .expect("the lowest family's lowest stable orbit");
    assert!(from >= vnc && from < vnc + 0.5, "{from} vs {vnc}");
    let above = attractor_of(&p, from, &x, 40.0);
    assert_eq!(
        (above.kind, above.n),
        (Kind::Periodic, Some(1)),
        "{above:?}"
    );
    let below = attractor_of(&p, vnc - 0.3, &x, 100.0);
    assert_eq!(below.kind, Kind::Stationary, "{below:?}");
}

/// The built-in ramp cross-check agrees within its step (a long test: `make test-long`).
#[test]
#[ignore]
fn ramp_check_agrees_for_new_wheels() {
    let p = Params::criterion();
    let r = instability(&p, &InstabilitySettings::default()).unwrap();
    let c = ramp_check(&p, &r, 0.1).unwrap();
    assert!(c.agree, "{c:?} vs {r:?}");
}

/// A worn-wheel design whose period-1 family the continuation once crawled along (its scale
/// was the orbit's section point, where the yaw rates cross zero: 2000 points from 73.5 to
/// 88.3 m/s, then reported stable to v_max = 400 m/s). Followed at the orbit's own scale, the
/// family loses stability at a located bifurcation, and simulations on both sides agree.
#[test]
fn worn_design_loses_period_one_at_a_located_bifurcation() {
    let (p, r) = worn_design(2.263157894736842e7, 3.2631578947368423e6);
    let vi = r.v_instability.unwrap();
    let kind = r.instability_kind.clone().unwrap();
    assert!(
        ["period-doubling", "neimark-sacker", "fold", "pitchfork"].contains(&kind.as_str()),
        "{kind} at {vi}: {:?}",
        r.notes
    );
    assert!(vi < 150.0 && r.precision < 1e-5, "{vi} ± {}", r.precision);
    let followed: usize = r.branches.iter().map(|(_, b)| b.points.len()).sum();
    assert!(followed < 500, "{followed} points");
    // Period 1 just below, on the family's last point; not period 1 just above.
    let last = r.branches.last().unwrap().1.points.last().unwrap();
    let sim = |v: f64| attractor_of(&p, v, &last.x, 80.0);
    let below = sim(vi - 0.5);
    assert_eq!(below.n, Some(1), "{below:?}");
    let above = sim(vi + 0.5);
    assert_ne!(
        (above.kind, above.n),
        (Kind::Periodic, Some(1)),
        "{above:?}"
    );
}

/// A bubble of asymmetric orbits (worn wheels, K_px = 17.47, K_py = 6.21 MN/m): the
/// symmetric family loses stability at a pitchfork near 125.1 m/s, the asymmetric pair born
/// there stays stable up to about 133.2 m/s, where it meets the symmetric family again at a
/// second pitchfork and turns back (stable through the turn, on the mirror image). The chase
/// must leave the bubble there onto the restabilised symmetric orbit, as an up-ramp does,
/// instead of going round the bubble (the former result: v_instability = the first
/// pitchfork, after 2000 points around the loop). Simulations check each stretch.
#[test]
fn bubble_of_asymmetric_orbits_is_left_on_the_symmetric_family() {
    let (p, r) = worn_design(1.747e7, 6.21e6);
    let vi = r.v_instability.unwrap();
    let vsb = r.v_symmetry_breaking.unwrap();
    assert!((vsb - 125.126).abs() < 0.01, "{vsb}");
    assert!(vi > 140.0, "{vi} {:?}: {:?}", r.instability_kind, r.notes);
    let asym = r.branch("asymmetric").expect("the asymmetric branch");
    let turn = asym.points.iter().map(|o| o.p).fold(0.0, f64::max);
    assert!((turn - 133.23).abs() < 0.1, "turns at {turn}");
    // Loops no more: the asymmetric branch goes up once.
    assert!(asym.points.len() < 200, "{} points", asym.points.len());
    let after = &r
        .branches
        .iter()
        .skip_while(|(n, _)| !n.ends_with("asymmetric"))
        .nth(1)
        .expect("a branch after the bubble")
        .1;
    assert!(after.points[0].symmetric && after.points[0].p > turn);
    let sim = |v: f64, x0: &[f64]| attractor_of(&p, v, x0, 80.0);
    // Inside the bubble the motion is asymmetric period 1; beyond it, from the orbit where
    // the chase went on, symmetric period 1 with that orbit's period.
    let inside = sim(0.5 * (vsb + turn), &asym.points[asym.points.len() / 2].x);
    assert_eq!(
        (inside.n, inside.symmetric),
        (Some(1), Some(false)),
        "{inside:?}"
    );
    let o = &after.points[after.points.len().min(3) - 1];
    let beyond = sim(o.p, &o.x);
    assert_eq!(
        (beyond.n, beyond.symmetric),
        (Some(1), Some(true)),
        "{beyond:?}"
    );
    assert!(
        (beyond.period.unwrap() - o.period).abs() < 1e-4 * o.period,
        "{beyond:?}"
    );
}

/// A turn the branch reaches going back is no bubble's end (worn wheels, K_px = 2, K_py =
/// 3.26 MN/m): the asymmetric branch switched at the pitchfork near 72.94 m/s first turns at
/// a small fold just below it, then goes up, stable, to a fold at 74.35 m/s. Read as a
/// bubble's end, the chase went back onto the symmetric orbit below the pitchfork and stopped
/// there (v_instability = the pitchfork); simulations show asymmetric period 1 up to the fold.
#[test]
fn a_turn_reached_going_back_is_passed() {
    let (p, r) = worn_design(2e6, 3.2631578947368423e6);
    let vi = r.v_instability.unwrap();
    assert_eq!(r.instability_kind.as_deref(), Some("fold"), "{:?}", r.notes);
    assert!((vi - 74.3477).abs() < 1e-3, "{vi}");
    let x0 = huntmap_model::state::hunting_start();
    for v in [73.5, vi - 0.15] {
        let a = attractor_of(&p, v, &x0, 100.0);
        assert_eq!((a.n, a.symmetric), (Some(1), Some(false)), "{v}: {a:?}");
    }
}

/// The arclength scale of a branch is each coordinate's amplitude over the orbit: against the
/// state sampled at 1000 evenly spaced times of one period (the criterion orbit at 112 m/s).
#[test]
fn orbit_scale_is_the_orbits_amplitude_per_coordinate() {
    use huntmap_analysis::branches::{orbit_scale, section_point, sigma_t};
    let mut p = Params::criterion();
    p.v = 112.0;
    let b = Bogie::new(p);
    let x0 = huntmap_model::state::hunting_start();
    let guess = section_point(&b, &x0, 40.0).unwrap();
    let st = huntmap_analysis::start_orbit(&b, &guess, 112.0).unwrap();
    let scale = orbit_scale(&b, &st.orbit.x0).unwrap();
    let period = st.orbit.period;
    let mut amp = vec![0.0_f64; DIM];
    let mut run = huntmap_ode::Dop853::new(
        b.clone(),
        0.0,
        &st.orbit.x0,
        period,
        huntmap_ode::Settings::default(),
    )
    .unwrap();
    for k in 1..=1000 {
        run.set_t_end(period * k as f64 / 1000.0).unwrap();
        run.run_to_end().unwrap();
        for (a, x) in amp.iter_mut().zip(run.state()) {
            *a = a.max(x.abs());
        }
    }
    let amp = sigma_t().reduce(&amp);
    let u0 = sigma_t().reduce(&st.orbit.x0);
    assert_eq!(scale.len(), amp.len());
    for i in 0..amp.len() {
        assert!(
            (scale[i] - amp[i]).abs() <= 0.03 * amp[i] && scale[i] >= u0[i].abs(),
            "coordinate {i}: scale {} against the amplitude {} (|u0| {})",
            scale[i],
            amp[i],
            u0[i].abs()
        );
    }
}

/// The other period-1 families of the criterion window: each listed once (a mirror image or
/// a second start on the same orbit is not listed again), each stable interval around the
/// speed it was found at, each confirmed by an independent simulation from its start there
/// (period 1, the same symmetry and period), and the listing the same with 1 and 2 threads
/// (the candidates are followed in parallel, and listed in their order).
#[test]
fn other_families_are_listed_once_confirmed_and_independent_of_threads() {
    let s = InstabilitySettings {
        families: true,
        ..InstabilitySettings::default()
    };
    let run = |threads: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| instability(&Params::criterion(), &s).unwrap())
    };
    let (one, two) = (run(1), run(2));
    let key = |r: &huntmap_analysis::Instability| -> Vec<String> {
        r.other_families.iter().map(|o| format!("{o:?}")).collect()
    };
    assert_eq!(key(&one), key(&two));
    assert_eq!(one.v_instability, two.v_instability);
    // The nonlinear critical speed over every family (and the ramp from above, run beside
    // them) is the same too, and with the family search it is no higher than the family used's.
    assert_eq!(one.v_nonlinear_critical, two.v_nonlinear_critical);
    assert_eq!(one.nonlinear_critical_kind, two.nonlinear_critical_kind);
    let fams = &one.other_families;
    eprintln!("{fams:#?}");
    assert!(
        fams.iter().any(|o| o.symmetric) && fams.iter().any(|o| !o.symmetric),
        "a symmetric and an asymmetric family beside the one used: {fams:?}"
    );
    for (i, o) in fams.iter().enumerate() {
        assert!(
            o.stable_from <= o.found_at && o.found_at <= o.stable_to,
            "{o:?}"
        );
        // Not the family used: that one is unstable above its period doubling.
        assert!(
            o.found_at > one.v_instability.unwrap() || o.stable_to < one.v_start,
            "{o:?}"
        );
        for q in &fams[..i] {
            assert!(
                q.found_at != o.found_at || (q.period - o.period).abs() > 1e-6 * o.period,
                "listed twice (a mirror image or the same orbit): {q:?} {o:?}"
            );
        }
        let mut x0 = [0.0; DIM];
        x0[y_w(0)] = if o.found_from == "y_w1 = 5 mm" {
            0.005
        } else {
            0.009
        };
        let a = attractor(o.found_at, &x0, 80.0);
        assert_eq!(
            (a.n, a.symmetric),
            (Some(1), Some(o.symmetric)),
            "{o:?}: {a:?}"
        );
        let t = a.period.unwrap();
        assert!((t - o.period).abs() < 1e-5 * o.period, "{o:?}: period {t}");
    }
}
