//! Special points of periodic branches on systems with known answers:
//! - a self-excited oscillator whose limit cycle is exactly the circle x^2 + x'^2 = a^2, with a
//!   dead-band spring beyond |x| = e: it grazes the dead band at a = e exactly, whatever the
//!   continuation step;
//! - the Rössler system (a = b = 0.2): its period-1 cycle period-doubles near c = 2.83; the
//!   doubled branch switched there is the simulated period-2 attractor at c = 3.5;
//! - the Bautin normal form: a fold of cycles at mu = -1/4, a subcritical Hopf point at 0.

use huntmap_continuation::{ContSettings, PeriodicProblem, Start};
use huntmap_detect::orbits::{
    continue_orbit, GrazingSurface, OrbitBranch, OrbitPoint, OrbitProblem, OrbitSettings,
};
use huntmap_detect::switching::{branch_direction, hopf_direction};
use huntmap_detect::{Kind, SpecialPoint};
use huntmap_ode::{Direction, Dop853, Section, Settings};
use huntmap_shooting::{shoot, PoincareSection, ReturnMap, ShootingSettings};
use huntmap_system::{Mode, Symmetric, VectorField};

/// The orbits of `problem` continued from u0 at p0, every point kept.
fn follow<P: OrbitProblem>(problem: P, u0: &[f64], p0: f64, s: &OrbitSettings) -> OrbitBranch {
    let mut all = |_: &OrbitPoint, _: &[SpecialPoint]| true;
    continue_orbit(problem, Start::At { u0, p0 }, &[], s, &mut all).unwrap()
}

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
        huntmap_testkit::band_edge(k, x[0], self.e)
    }
}

impl Circle {
    /// J·V on the piece `mode`, for `Linearize`.
    fn jv(&self, x: &[f64], mode: Mode, v: &[f64], m: usize, jv: &mut [f64]) {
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
huntmap_testkit::linearize_from_jac!(Circle, jv);

impl Symmetric for Circle {
    fn apply_symmetry(&self, x: &[f64], out: &mut [f64]) {
        out[0] = -x[0];
        out[1] = -x[1];
    }
}

fn circle_a(f: &mut Circle, a: f64) -> Result<(), String> {
    f.a = a;
    Ok(())
}

fn circle_k(f: &mut Circle, k: f64) -> Result<(), String> {
    f.k = k;
    Ok(())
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
    let set = circle_a;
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
    let br = follow(
        PeriodicProblem::new(map, set, 1),
        &sec.reduce(&orbit.x0),
        0.5,
        &s,
    );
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

impl Rossler {
    /// J·V on the piece `mode`, for `Linearize`.
    fn jv(&self, x: &[f64], _mode: Mode, v: &[f64], m: usize, jv: &mut [f64]) {
        for col in 0..m {
            let (v0, v1, v2) = (v[col], v[m + col], v[2 * m + col]);
            jv[col] = -v1 - v2;
            jv[m + col] = v0 + self.a * v1;
            jv[2 * m + col] = x[2] * v0 + (x[0] - self.c) * v2;
        }
    }
}
huntmap_testkit::linearize_from_jac!(Rossler, jv);

/// The identity is a (trivial) symmetry of any field; no orbit of Rössler is mapped onto itself
/// by it with a half-period shift, so every orbit reads as asymmetric.
impl Symmetric for Rossler {
    fn apply_symmetry(&self, x: &[f64], out: &mut [f64]) {
        out.copy_from_slice(x);
    }
}

/// The Rössler attractor's point on y = 0 (falling) after 300 s from (1, 1, 0).
fn rossler_attractor(c: f64) -> Vec<f64> {
    let sys = Rossler { a: 0.2, b: 0.2, c };
    let mut st = Dop853::new(sys, 0.0, &[1.0, 1.0, 0.0], 300.0, Settings::default())
        .unwrap()
        .with_sections(vec![Section::terminal(1, 0.0, Direction::Falling)])
        .unwrap();
    st.run_to_end().unwrap();
    st.set_t_end(1e3).unwrap();
    st.step_to_event(0).unwrap();
    st.state().to_vec()
}

fn rossler_c(f: &mut Rossler, c: f64) -> Result<(), String> {
    f.c = c;
    Ok(())
}

/// Rössler's orbits continued in c from 2.4 up to `c_max`.
fn rossler_up_to(c_max: f64) -> OrbitSettings {
    OrbitSettings {
        cont: ContSettings {
            ds0: 0.01,
            ds_max: 0.05,
            p_min: 2.4,
            p_max: c_max,
            ..ContSettings::default()
        },
        ..OrbitSettings::default()
    }
}

/// The period-1 branch of Rössler from c = 2.5 up to 3.2.
fn rossler_period_1() -> OrbitBranch {
    let sys = Rossler {
        a: 0.2,
        b: 0.2,
        c: 2.5,
    };
    let sec = PoincareSection::falling(1, 0.0);
    let ss = ShootingSettings::default();
    let orbit = shoot(sys.clone(), sec, &rossler_attractor(2.5), 1, &ss).unwrap();
    let map = ReturnMap::new(sys, sec, &ss).unwrap();
    let set = rossler_c;
    let s = rossler_up_to(3.2);
    follow(
        PeriodicProblem::new(map, set, 1),
        &sec.reduce(&orbit.x0),
        2.5,
        &s,
    )
}

#[test]
fn rossler_first_period_doubling() {
    let br = rossler_period_1();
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

/// The Bautin normal form in Cartesian coordinates: with r^2 = x^2 + y^2 and
/// g = mu + r^2 - r^4, x' = g x - y, y' = g y + x. Its cycles are the circles g = 0 (period
/// 2 pi): r^2 = (1 ± sqrt(1 + 4 mu)) / 2, meeting in a fold at mu = -1/4 (r^2 = 1/2); the
/// small one shrinks onto the origin at the subcritical Hopf point mu = 0. The multiplier of the
/// cycle r is exp(2 pi · 2 r^2 (1 - 2 r^2)).
#[derive(Clone)]
struct Bautin {
    mu: f64,
    /// The r^2 coefficient (1 in the tests above; its fold curve is mu = -beta^2 / 4).
    beta: f64,
}

impl VectorField for Bautin {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&self, _t: f64, x: &[f64], _m: Mode, out: &mut [f64]) {
        let r2 = x[0] * x[0] + x[1] * x[1];
        let g = self.mu + self.beta * r2 - r2 * r2;
        out[0] = g * x[0] - x[1];
        out[1] = g * x[1] + x[0];
    }
}

impl Bautin {
    /// J·V on the piece `mode`, for `Linearize`.
    fn jv(&self, x: &[f64], _mode: Mode, v: &[f64], m: usize, jv: &mut [f64]) {
        let r2 = x[0] * x[0] + x[1] * x[1];
        let g = self.mu + self.beta * r2 - r2 * r2;
        let dg = self.beta - 2.0 * r2; // dg/d(r^2)
        for col in 0..m {
            let (v0, v1) = (v[col], v[m + col]);
            let dr2 = 2.0 * (x[0] * v0 + x[1] * v1);
            jv[col] = g * v0 + dg * dr2 * x[0] - v1;
            jv[m + col] = g * v1 + dg * dr2 * x[1] + v0;
        }
    }
}
huntmap_testkit::linearize_from_jac!(Bautin, jv);

impl Symmetric for Bautin {
    fn apply_symmetry(&self, x: &[f64], out: &mut [f64]) {
        out[0] = -x[0];
        out[1] = -x[1];
    }
}

type BautinLens = fn(&mut Bautin, f64) -> Result<(), String>;

fn bautin_mu(f: &mut Bautin, mu: f64) -> Result<(), String> {
    f.mu = mu;
    Ok(())
}

/// The cycles of Bautin (beta = 1) on y = 0 rising, continued in mu within ±0.5 going
/// `direction`: the problem at mu = 0 and the settings.
fn bautin_in_mu(direction: f64) -> (PeriodicProblem<Bautin, BautinLens>, OrbitSettings) {
    let sys = Bautin { mu: 0.0, beta: 1.0 };
    let map = ReturnMap::new(sys, bautin_section(), &ShootingSettings::default()).unwrap();
    let s = OrbitSettings {
        cont: ContSettings {
            ds0: 0.01,
            ds_max: 0.05,
            p_min: -0.5,
            p_max: 0.5,
            p_scale: 1.0,
            direction,
            ..ContSettings::default()
        },
        ..OrbitSettings::default()
    };
    (PeriodicProblem::new(map, bautin_mu as BautinLens, 1), s)
}

fn bautin_section() -> PoincareSection {
    PoincareSection::rising(1, 0.0)
}

#[test]
fn bautin_fold_of_cycles_is_where_the_branch_turns_and_the_branch_ends_at_the_hopf_point() {
    let (problem, s) = bautin_in_mu(-1.0);
    // Start on the big cycle r = 1 at mu = 0 and go down in mu.
    let br = follow(problem, &[1.0], 0.0, &s);
    // Every point is a circle g = 0 with the closed-form multiplier (the return map's residual
    // is about 2 pi g r, converged to 1e-10).
    for o in &br.points {
        let r2 = o.x[0] * o.x[0] + o.x[1] * o.x[1];
        let g = o.p + r2 - r2 * r2;
        assert!((g * r2.sqrt()).abs() < 1e-10, "not a cycle: {o:?}");
        let m = (2.0 * std::f64::consts::PI * 2.0 * r2 * (1.0 - 2.0 * r2)).exp();
        assert!(
            (o.multipliers[0].0 - m).abs() < 1e-6 * m.max(1.0),
            "multiplier {:?} vs {m} at r^2 = {r2}",
            o.multipliers[0]
        );
    }
    let kinds: Vec<Kind> = br.special.iter().map(|s| s.kind).collect();
    assert_eq!(kinds, vec![Kind::Fold], "{:?}", br.special);
    let fold = &br.special[0];
    assert!(
        (fold.param + 0.25).abs() < 1e-6,
        "fold at mu = {}",
        fold.param
    );
    assert!((fold.spectrum[0].0 - 1.0).abs() < 1e-3 && !fold.jump);
    // Past the fold the small cycle shrinks onto the origin at mu = 0 and the branch ends there.
    assert!(
        br.end.to_string().contains("shrank onto the equilibrium"),
        "{}",
        br.end
    );
    let last = br.points.last().unwrap();
    assert!(
        last.p < 0.0 && last.p > -2e-3,
        "last point at mu = {}",
        last.p
    );
}

#[test]
fn rossler_doubled_branch_switched_at_the_period_doubling_is_the_simulated_period_2_attractor() {
    let br = rossler_period_1();
    let pd = br
        .special
        .iter()
        .find(|s| s.kind == Kind::PeriodDoubling)
        .expect("a period doubling");
    let sec = PoincareSection::falling(1, 0.0);
    let ss = ShootingSettings::default();
    let sys = Rossler {
        a: 0.2,
        b: 0.2,
        c: pd.param,
    };
    // The eigenvector of DP for -1 at the period doubling.
    let mut single =
        PeriodicProblem::new(ReturnMap::new(sys.clone(), sec, &ss).unwrap(), rossler_c, 1);
    let (mu, w) = branch_direction(&mut single, &pd.u, pd.param, -1.0).unwrap();
    assert!(
        (mu + 1.0).abs() < 1e-4,
        "multiplier {mu} at the period doubling"
    );
    let s = rossler_up_to(3.5);
    let mut all = |_: &OrbitPoint, _: &[SpecialPoint]| true;
    let doubled = continue_orbit(
        PeriodicProblem::new(ReturnMap::new(sys, sec, &ss).unwrap(), rossler_c, 2),
        Start::Switch {
            u_b: &pd.u,
            p_b: pd.param,
            dir: &w,
            eps: 0.01,
        },
        &[],
        &s,
        &mut all,
    )
    .unwrap();
    // It leaves the period doubling towards larger c (the cascade's side), with twice the
    // period of the period-1 orbit there, and lands on c = 3.5.
    let first = &doubled.points[0];
    let t1 = br.points[pd.index].period;
    assert!(first.p > pd.param - 1e-9, "starts at c = {}", first.p);
    assert!(
        (first.period - 2.0 * t1).abs() < 0.05 * t1,
        "period {} vs 2 x {t1}",
        first.period
    );
    let last = doubled.points.last().unwrap();
    assert!((last.p - 3.5).abs() < 1e-9, "{} at {}", doubled.end, last.p);
    // The orbit there is the simulated period-2 attractor: the attractor's section point is one
    // of the orbit's two points (the branch point or its image).
    let x_sim = rossler_attractor(3.5);
    let mut map = ReturnMap::new(
        Rossler {
            a: 0.2,
            b: 0.2,
            c: 3.5,
        },
        sec,
        &ss,
    )
    .unwrap();
    let image = map.eval(&last.x, 1).unwrap().point.x;
    let d = huntmap_testkit::distance_to_nearest(&x_sim, &[&last.x, &image]);
    assert!(
        d < 1e-6,
        "the branch's orbit is {d} from the simulated attractor"
    );
    // And it is not a period-1 orbit: its two points differ.
    assert!(huntmap_testkit::max_abs_diff(&last.x, &image) > 0.1);
    eprintln!(
        "Rössler doubled branch: c = {:.6} to 3.5, {} points, |x_sim - x| = {d:.1e}",
        first.p,
        doubled.points.len()
    );
}

#[test]
fn bautin_branch_switched_at_the_hopf_point_turns_at_the_fold_onto_the_big_cycle() {
    let sec = bautin_section();
    let seed = hopf_direction(&Bautin { mu: 0.0, beta: 1.0 }, &[0.0, 0.0], &sec).unwrap();
    // The linear orbit of x' = -y, y' = x crosses y = 0 rising at x > 0.
    assert!((seed.omega - 1.0).abs() < 1e-12 && seed.real_part.abs() < 1e-12);
    assert!((seed.direction[0] - 1.0).abs() < 1e-12 && seed.direction[1] == 0.0);
    let (problem, s) = bautin_in_mu(1.0);
    let mut all = |_: &OrbitPoint, _: &[SpecialPoint]| true;
    let br = continue_orbit(
        problem,
        Start::Switch {
            u_b: &sec.reduce(&[0.0, 0.0]),
            p_b: 0.0,
            dir: &sec.reduce(&seed.direction),
            eps: 0.05,
        },
        &[],
        &s,
        &mut all,
    )
    .unwrap();
    // The first orbit is the small cycle r = 0.05 (subcritical: at mu = -r^2 + r^4 < 0).
    let first = &br.points[0];
    let r2 = first.x[0] * first.x[0];
    assert!((first.x[0] - 0.05).abs() < 1e-9, "{first:?}");
    assert!((first.p + r2 - r2 * r2).abs() < 1e-9);
    let kinds: Vec<Kind> = br.special.iter().map(|s| s.kind).collect();
    assert_eq!(kinds, vec![Kind::Fold], "{:?}", br.special);
    assert!((br.special[0].param + 0.25).abs() < 1e-6);
    // Then up the big cycle to mu = 0.5: r^2 = (1 + sqrt 3) / 2.
    let last = br.points.last().unwrap();
    assert!((last.p - 0.5).abs() < 1e-9, "{} at {}", br.end, last.p);
    let r2 = last.x[0] * last.x[0];
    assert!((r2 - (1.0 + 3f64.sqrt()) / 2.0).abs() < 1e-9, "r^2 = {r2}");
    assert!(last.stable);
}

#[test]
fn dead_band_grazing_curve_is_the_closed_form_line() {
    // Seed: the located grazing a = e = 0.6 at k = 50; trace it in (a, k) down to k = 10, and
    // in (a, eps). The cycle is the circle of radius a whatever k and eps: it grazes at a = e.
    let g = grazing_of_circle(0.05);
    let sp = &g[0];
    let sec = PoincareSection::rising(0, 0.0);
    let ss = ShootingSettings::default();
    let sys = Circle {
        a: sp.param,
        eps: 0.5,
        k: 50.0,
        e: 0.6,
    };
    let surface = GrazingSurface {
        coord: 0,
        rate: 1,
        level: 0.6,
        label: 0,
    };
    let s = ContSettings {
        ds0: 0.02,
        ds_max: 0.1,
        p_min: 10.0,
        p_max: 50.0,
        p_scale: 50.0,
        direction: -1.0,
        newton_tol: 1e-11,
        ..ContSettings::default()
    };
    let c = huntmap_detect::codim2::grazing_curve(
        ReturnMap::new(sys.clone(), sec, &ss).unwrap(),
        1,
        circle_a,
        circle_k,
        surface,
        (&sp.u, sp.param, 50.0),
        (0.3, 1.0),
        (&[], 1.0),
        s,
    )
    .unwrap();
    assert!(c.points.len() > 5, "{c:?}");
    for q in &c.points {
        assert!((q.p1 - 0.6).abs() < 1e-7, "a = {} at k = {}", q.p1, q.p2);
        // The section point of the circle of radius a: x' = a at x = 0.
        assert!((q.x[1] - 0.6).abs() < 1e-7);
    }
    let last = c.points.last().unwrap();
    assert!(
        (last.p2 - 10.0).abs() < 1e-9,
        "{} at k = {}",
        c.end,
        last.p2
    );
}

#[test]
fn bautin_fold_curve_is_mu_equals_minus_beta_squared_over_four() {
    let map = ReturnMap::new(
        Bautin {
            mu: -0.25,
            beta: 1.0,
        },
        bautin_section(),
        &ShootingSettings::default(),
    )
    .unwrap();
    type L = BautinLens;
    let set = huntmap_continuation::Plane {
        first: bautin_mu as L,
        second: (|f: &mut Bautin, beta: f64| {
            f.beta = beta;
            Ok(())
        }) as L,
        p2: 1.0,
    };
    let set2 = |pr: &mut PeriodicProblem<Bautin, huntmap_continuation::Plane<L, L>>, b: f64| {
        pr.lens_mut().p2 = b
    };
    let s = ContSettings {
        ds0: 0.01,
        ds_max: 0.05,
        p_min: 0.5,
        p_max: 1.5,
        p_scale: 1.0,
        direction: 1.0,
        ..ContSettings::default()
    };
    // Seed slightly off the fold: Palc corrects it at fixed beta = 1.
    let c = huntmap_detect::codim2::singular_curve(
        PeriodicProblem::new(map, set, 1),
        set2,
        0.0,
        (&[0.5_f64.sqrt() + 0.01], -0.249, 1.0),
        (-1.0, 0.0),
        (&[], 1.0),
        s,
    )
    .unwrap();
    assert!(c.points.len() > 5, "{c:?}");
    for q in &c.points {
        let b = q.p2;
        assert!(
            (q.p1 + b * b / 4.0).abs() < 1e-6,
            "mu {} vs {} at beta {b}",
            q.p1,
            -b * b / 4.0
        );
        assert!(
            (q.u[0] * q.u[0] - b / 2.0).abs() < 1e-5,
            "r^2 {} at beta {b}",
            q.u[0] * q.u[0]
        );
    }
    let last = c.points.last().unwrap();
    assert!((last.p2 - 1.5).abs() < 1e-9, "{} at {}", c.end, last.p2);
}
