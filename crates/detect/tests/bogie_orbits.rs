//! The bogie's symmetric period-1 hunting branch continued in v.

use huntmap_continuation::{ContSettings, PeriodicProblem};
use huntmap_detect::orbits::{continue_orbit, GrazingSurface, OrbitSettings};
use huntmap_model::state::*;
use huntmap_model::{Bogie, Param, Params};
use huntmap_ode::{Direction, Dop853, Section, Settings};
use huntmap_shooting::{shoot, PoincareSection, ReturnMap, ShootingSettings};

fn attractor_point(b: &Bogie) -> Vec<f64> {
    let mut x0 = [0.0; DIM];
    x0[y_w(0)] = 0.005;
    let mut st = Dop853::new(b.clone(), 0.0, &x0, 1e9, Settings::default())
        .unwrap()
        .with_sections(vec![Section::terminal(Y_T, 0.0, Direction::Rising)])
        .unwrap();
    st.set_t_end(60.0).unwrap();
    st.run_to_end().unwrap();
    st.set_t_end(1e9).unwrap();
    st.step_to_event(0).unwrap();
    st.state().to_vec()
}

#[test]
fn symmetric_branch_from_114() {
    let mut p = Params::criterion();
    p.v = 114.0;
    let b = Bogie::new(p);
    let guess = attractor_point(&b);
    let sec = PoincareSection::rising(Y_T, 0.0);
    let ss = ShootingSettings::default();
    let orbit = shoot(b.clone(), sec, &guess, 1, &ss).unwrap();
    eprintln!(
        "period {} trivial err {:e}",
        orbit.period, orbit.trivial_multiplier_error
    );
    let map = ReturnMap::new(b, sec, &ss).unwrap();
    let problem = PeriodicProblem::new(
        map,
        |b: &mut Bogie, v| b.params.set(Param::v, v).map_err(|e| e.to_string()),
        1,
    );
    let eta = 0.0091;
    let surfaces: Vec<GrazingSurface> = (0..3)
        .flat_map(|i| {
            [
                GrazingSurface {
                    coord: y_w(i),
                    rate: vy_w(i),
                    level: eta,
                    label: i,
                },
                GrazingSurface {
                    coord: y_w(i),
                    rate: vy_w(i),
                    level: -eta,
                    label: i,
                },
            ]
        })
        .collect();
    let scale: Vec<f64> = sec
        .reduce(&orbit.x0)
        .iter()
        .map(|v| v.abs().max(1e-3))
        .collect();
    let s = OrbitSettings {
        cont: ContSettings {
            ds0: 0.02,
            ds_max: 0.05,
            p_min: 80.0,
            p_max: 130.0,
            p_scale: 100.0,
            max_steps: 400,
            ..ContSettings::default()
        },
        surfaces,
        ..OrbitSettings::default()
    };
    let t0 = std::time::Instant::now();
    let br = continue_orbit(
        problem,
        &sec.reduce(&orbit.x0),
        114.0,
        &scale,
        &s,
        &mut |o| {
            eprintln!(
                "v {:.4} T {:.5} stable {} sym {} contacts {:?} |mu|max {:.4}",
                o.p,
                o.period,
                o.stable,
                o.symmetric,
                o.contacts,
                o.multipliers[0].0.hypot(o.multipliers[0].1)
            )
        },
    )
    .unwrap();
    eprintln!(
        "{} points in {:?}, end {}",
        br.points.len(),
        t0.elapsed(),
        br.end
    );
    for sp in &br.special {
        eprintln!(
            "{:?} at {:.6} (±{:e}) wheelset {:?}",
            sp.kind, sp.param, sp.precision, sp.wheelset
        );
    }
}
