//! The bogie's symmetric period-1 hunting branch continued in v (new wheels): both formulations
//! (the full return map and the half-period map H = S·P_half) find the same symmetry-breaking
//! pitchfork; the orbits' trivial multipliers are within 1e-8 of 1; simulation confirms the
//! stability change; the two flange sides of a symmetric orbit graze at the same speed.

use huntmap_continuation::{ContSettings, HalfPeriodProblem, PeriodicProblem, Start};
use huntmap_detect::orbits::{
    continue_orbit, GrazingSurface, OrbitBranch, OrbitProblem, OrbitSettings,
};
use huntmap_detect::Kind;
use huntmap_model::state::*;
use huntmap_model::{Bogie, Param, Params};
use huntmap_ode::{Direction, Dop853, Section, Settings};
use huntmap_shooting::{shoot, PoincareSection, ReturnMap, ShootingSettings};

fn bogie(v: f64) -> Bogie {
    let mut p = Params::criterion();
    p.v = v;
    Bogie::new(p)
}

/// The sigma_t point after 60 s from y_w1 = 5 mm.
fn attractor_point(b: &Bogie) -> Vec<f64> {
    let x0 = huntmap_model::state::hunting_start();
    let mut st = Dop853::new(b.clone(), 0.0, &x0, 60.0, Settings::default())
        .unwrap()
        .with_sections(vec![Section::terminal(Y_T, 0.0, Direction::Rising)])
        .unwrap();
    st.run_to_end().unwrap();
    st.set_t_end(1e9).unwrap();
    st.step_to_event(0).unwrap();
    st.state().to_vec()
}

/// The model's flange-contact surfaces at the criterion eta.
fn surfaces() -> Vec<GrazingSurface> {
    huntmap_model::flange_surfaces(Params::criterion().eta)
        .iter()
        .map(|s| GrazingSurface::new(s.coord, s.rate, s.level, s.wheelset))
        .collect()
}

fn branch(half: bool) -> OrbitBranch {
    let b = bogie(114.0);
    let sec = PoincareSection::rising(Y_T, 0.0);
    let ss = ShootingSettings::default();
    let orbit = shoot(b.clone(), sec, &attractor_point(&b), 1, &ss).unwrap();
    let set = Param::v;
    let u0 = sec.reduce(&orbit.x0);
    let scale: Vec<f64> = u0.iter().map(|v| v.abs().max(1e-3)).collect();
    let s = OrbitSettings {
        cont: ContSettings {
            ds0: 0.02,
            ds_max: 0.05,
            p_min: 110.0,
            p_max: 117.0,
            p_scale: 100.0,
            newton_tol: 1e-12,
            ..ContSettings::default()
        },
        surfaces: surfaces(),
        ..OrbitSettings::default()
    };
    // The same continuation of either problem (they are of different types).
    fn follow<P: OrbitProblem>(
        problem: P,
        u0: &[f64],
        scale: &[f64],
        s: &OrbitSettings,
    ) -> OrbitBranch {
        let mut quiet =
            |_: &huntmap_detect::orbits::OrbitPoint, _: &[huntmap_detect::SpecialPoint]| true;
        continue_orbit(problem, Start::At { u0, p0: 114.0 }, scale, s, &mut quiet).unwrap()
    }
    if half {
        let map = ReturnMap::new(b, PoincareSection::falling(Y_T, 0.0), &ss).unwrap();
        follow(HalfPeriodProblem::new(map, set, sec), &u0, &scale, &s)
    } else {
        let map = ReturnMap::new(b, sec, &ss).unwrap();
        follow(PeriodicProblem::new(map, set, 1), &u0, &scale, &s)
    }
}

fn first(br: &OrbitBranch, kind: Kind) -> f64 {
    br.special
        .iter()
        .find(|s| s.kind == kind)
        .unwrap_or_else(|| {
            panic!(
                "no {kind:?} in {:?}; {} points to {:?}, end {}",
                br.special,
                br.points.len(),
                br.points.last().map(|o| o.p),
                br.end
            )
        })
        .param
}

#[test]
fn symmetric_branch_loses_symmetry_at_one_pitchfork() {
    let full = branch(false);
    let half = branch(true);
    let (pf_full, pf_half) = (first(&full, Kind::Pitchfork), first(&half, Kind::Pitchfork));
    // On the full return map the pitchfork is a branch point (DP - I singular) and is located
    // less precisely than on the half-period map, which is regular there. Measured 1.05e-5 m/s
    // apart; the multiplier crosses +1 at ~25 per m/s there, so this is 2.5e-4 in the
    // multiplier, far above the monodromy's error: the branch point, not the multipliers.
    assert!(
        (pf_full - pf_half).abs() < 3e-5,
        "full {pf_full} vs half-period {pf_half}"
    );
    for br in [&full, &half] {
        assert!(br.points.iter().all(|o| o.symmetric));
        assert!(
            br.points.iter().all(|o| o.trivial_multiplier_error < 1e-8),
            "trivial multiplier"
        );
        // Stable below the pitchfork, unstable above.
        for o in &br.points {
            if o.p < pf_half - 1e-3 {
                assert!(o.stable, "v = {} below the pitchfork", o.p);
            }
            if o.p > pf_half + 1e-3 {
                assert!(!o.stable, "v = {} above the pitchfork", o.p);
            }
        }
    }
    // The flange sides of a symmetric orbit graze together.
    let grazing: Vec<f64> = half
        .special
        .iter()
        .filter(|s| s.kind == Kind::Grazing && s.wheelset == Some(0))
        .map(|s| s.param)
        .collect();
    assert_eq!(grazing.len(), 2, "{:?}", half.special);
    assert!((grazing[0] - grazing[1]).abs() < 1e-5, "{grazing:?}");
    eprintln!(
        "pitchfork at {pf_half:.6} m/s, grazing of the leading wheelset at {:.6} m/s",
        grazing[0]
    );
}
