//! Special points of periodic branches on systems with known answers:
//! - a self-excited oscillator whose limit cycle is exactly the circle x^2 + x'^2 = a^2, with a
//!   dead-band spring beyond |x| = e: it grazes the dead band at a = e exactly, whatever the
//!   continuation step;
//! - the Rössler system (a = b = 0.2): its period-1 cycle period-doubles near c = 2.83.

use huntmap_continuation::{ContSettings, PeriodicProblem};
use huntmap_detect::orbits::{continue_orbit, GrazingSurface, OrbitPoint, OrbitSettings};
use huntmap_detect::{Kind, SpecialPoint};
use huntmap_ode::{Direction, Dop853, Section, Settings};
use huntmap_shooting::{shoot, PoincareSection, ReturnMap, ShootingSettings};
use huntmap_system::{Linearize, Mode, Symmetric, VectorField};

/// x'' = -x + eps (a^2 - x^2 - x'^2) x' - k dz(x), dz the dead-band function of width e.
#[derive(Clone)]
struct Circle {
    a: f64,
    eps: f64,
    k: f64,
    e: f64,
}

impl Circle {
    fn contact(&self, mode: Mode) -> f64 {
        // Bit 0: x > e; bit 1: x > -e.
        if mode & 1 != 0 {
            1.0
        } else if mode & 2 == 0 {
            -1.0
        } else {
            0.0
        }
    }
}

impl VectorField for Circle {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&self, _t: f64, x: &[f64], mode: Mode, out: &mut [f64]) {
        let s = self.contact(mode);
        let dz = if s == 0.0 { 0.0 } else { x[0] - s * self.e };
        out[0] = x[1];
        out[1] =
            -x[0] + self.eps * (self.a * self.a - x[0] * x[0] - x[1] * x[1]) * x[1] - self.k * dz;
    }
    fn n_switch(&self) -> usize {
        2
    }
    fn switch_fn(&self, k: usize, x: &[f64]) -> f64 {
        if k == 0 {
            x[0] - self.e
        } else {
            x[0] + self.e
        }
    }
}

impl Linearize for Circle {
    fn rhs_and_jv(
        &self,
        t: f64,
        x: &[f64],
        mode: Mode,
        v: &[f64],
        m: usize,
        f: &mut [f64],
        jv: &mut [f64],
    ) {
        self.rhs(t, x, mode, f);
        let kk = if self.contact(mode) == 0.0 {
            0.0
        } else {
            self.k
        };
        let (x0, x1) = (x[0], x[1]);
        let j10 = -1.0 - 2.0 * self.eps * x0 * x1 - kk;
        let j11 = self.eps * (self.a * self.a - x0 * x0 - 3.0 * x1 * x1);
        for c in 0..m {
            jv[c] = v[m + c];
            jv[m + c] = j10 * v[c] + j11 * v[m + c];
        }
    }
}

impl Symmetric for Circle {
    fn apply_symmetry(&self, x: &[f64], out: &mut [f64]) {
        out[0] = -x[0];
        out[1] = -x[1];
    }
}

fn grazing_of_circle(ds_max: f64) -> Vec<SpecialPoint> {
    let sys = Circle {
        a: 0.5,
        eps: 0.5,
        k: 50.0,
        e: 0.6,
    };
    let sec = PoincareSection::rising(0, 0.0);
    let ss = ShootingSettings::default();
    let orbit = shoot(sys.clone(), sec, &[0.0, 0.5], 1, &ss).unwrap();
    assert!(
        (orbit.period - 2.0 * std::f64::consts::PI).abs() < 1e-8,
        "period {}",
        orbit.period
    );
    let map = ReturnMap::new(sys, sec, &ss).unwrap();
    let set = |f: &mut Circle, a: f64| {
        f.a = a;
        Ok(())
    };
    let s = OrbitSettings {
        cont: ContSettings {
            ds0: 0.01,
            ds_max,
            p_min: 0.4,
            p_max: 0.8,
            newton_tol: 1e-12,
            ..ContSettings::default()
        },
        surfaces: vec![
            GrazingSurface {
                coord: 0,
                rate: 1,
                level: 0.6,
                label: 0,
            },
            GrazingSurface {
                coord: 0,
                rate: 1,
                level: -0.6,
                label: 0,
            },
        ],
        tol: 1e-9,
        ..OrbitSettings::default()
    };
    let mut all = |_: &OrbitPoint, _: &[SpecialPoint]| true;
    let br = continue_orbit(
        PeriodicProblem::new(map, set, 1),
        &sec.reduce(&orbit.x0),
        0.5,
        &[],
        &s,
        &mut all,
    )
    .unwrap();
    br.special
        .into_iter()
        .filter(|s| s.kind == Kind::Grazing)
        .collect()
}

#[test]
fn dead_band_grazing_is_at_the_closed_form_parameter_for_any_step() {
    for ds_max in [0.05, 0.013] {
        let g = grazing_of_circle(ds_max);
        assert_eq!(g.len(), 2, "both sides graze: {g:?}");
        for s in &g {
            assert!(
                (s.param - 0.6).abs() < 1e-6,
                "ds_max {ds_max}: grazing at a = {} (closed form 0.6)",
                s.param
            );
        }
    }
}

/// Rössler: x' = -y - z, y' = x + a y, z' = b + z (x - c).
#[derive(Clone)]
struct Rossler {
    a: f64,
    b: f64,
    c: f64,
}

impl VectorField for Rossler {
    fn dim(&self) -> usize {
        3
    }
    fn rhs(&self, _t: f64, x: &[f64], _m: Mode, out: &mut [f64]) {
        out[0] = -x[1] - x[2];
        out[1] = x[0] + self.a * x[1];
        out[2] = self.b + x[2] * (x[0] - self.c);
    }
}

impl Linearize for Rossler {
    fn rhs_and_jv(
        &self,
        t: f64,
        x: &[f64],
        mode: Mode,
        v: &[f64],
        m: usize,
        f: &mut [f64],
        jv: &mut [f64],
    ) {
        self.rhs(t, x, mode, f);
        for col in 0..m {
            let (v0, v1, v2) = (v[col], v[m + col], v[2 * m + col]);
            jv[col] = -v1 - v2;
            jv[m + col] = v0 + self.a * v1;
            jv[2 * m + col] = x[2] * v0 + (x[0] - self.c) * v2;
        }
    }
}

/// The identity is a (trivial) symmetry of any field; no orbit of Rössler is mapped onto itself
/// by it with a half-period shift, so every orbit reads as asymmetric.
impl Symmetric for Rossler {
    fn apply_symmetry(&self, x: &[f64], out: &mut [f64]) {
        out.copy_from_slice(x);
    }
}

#[test]
fn rossler_first_period_doubling() {
    let sys = Rossler {
        a: 0.2,
        b: 0.2,
        c: 2.5,
    };
    let mut st = Dop853::new(
        sys.clone(),
        0.0,
        &[1.0, 1.0, 0.0],
        300.0,
        Settings::default(),
    )
    .unwrap()
    .with_sections(vec![Section::terminal(1, 0.0, Direction::Falling)])
    .unwrap();
    st.run_to_end().unwrap();
    st.set_t_end(1e3).unwrap();
    st.step_to_event(0).unwrap();
    let sec = PoincareSection::falling(1, 0.0);
    let ss = ShootingSettings::default();
    let orbit = shoot(sys.clone(), sec, st.state(), 1, &ss).unwrap();
    let map = ReturnMap::new(sys, sec, &ss).unwrap();
    let set = |f: &mut Rossler, c: f64| {
        f.c = c;
        Ok(())
    };
    let s = OrbitSettings {
        cont: ContSettings {
            ds0: 0.01,
            ds_max: 0.05,
            p_min: 2.4,
            p_max: 3.2,
            ..ContSettings::default()
        },
        ..OrbitSettings::default()
    };
    let mut all = |_: &OrbitPoint, _: &[SpecialPoint]| true;
    let br = continue_orbit(
        PeriodicProblem::new(map, set, 1),
        &sec.reduce(&orbit.x0),
        2.5,
        &[],
        &s,
        &mut all,
    )
    .unwrap();
    let pd: Vec<f64> = br
        .special
        .iter()
        .filter(|s| s.kind == Kind::PeriodDoubling)
        .map(|s| s.param)
        .collect();
    assert_eq!(pd.len(), 1, "{:?}", br.special);
    assert!(
        (pd[0] - 2.83).abs() < 0.02,
        "first period doubling at c = {}",
        pd[0]
    );
    eprintln!("Rössler period doubling at c = {:.6}", pd[0]);
}
