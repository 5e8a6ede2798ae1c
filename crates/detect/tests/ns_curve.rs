//! Neimark-Sacker curves by the bialternate-product test, on a flow with closed-form Floquet
//! multipliers: the circle r = 1, z = 0 in R^3, run round at theta' = 1 (period 2 pi), whose
//! transverse dynamics in u = (r - 1, z) are u' = B u - |u|^2 u. The cubic term keeps the
//! cycle where it is and does not touch the linearisation, so the non-trivial multipliers are
//! the eigenvalues of exp(2 pi B) exactly:
//! - rotation, B = a I + w J (J the quarter turn): exp(2 pi (a ± i w)), a Neimark-Sacker
//!   point at a = 0 with theta = 2 pi w;
//! - shear, B = [[a, 1], [-q, a]]: exp(2 pi (a ± i sqrt q)) for q > 0 (theta = 2 pi sqrt q),
//!   the real pair exp(2 pi (a ± sqrt(-q))) for q < 0, with product exp(4 pi a) on both sides:
//!   at a = 0 the pair turns real through the double multiplier 1 at q = 0 (the 1:1
//!   resonance) and the curve a = 0 goes on as a neutral saddle.
//!
//! With a = p1 - p2^2 the Neimark-Sacker curve is the parabola p1 = p2^2.

use huntmap_continuation::{ContSettings, PeriodicProblem, Plane, Start};
use huntmap_detect::codim2::{singular_curve_of, SingularCurve, Singularity};
use huntmap_detect::orbits::{continue_orbit, OrbitPoint, OrbitSettings};
use huntmap_detect::{Kind, SpecialPoint};
use huntmap_shooting::{PoincareSection, ReturnMap, ShootingSettings};
use huntmap_system::{Linearize, Mode, Symmetric, VectorField};
use std::f64::consts::PI;

/// The transverse matrix's non-scalar part.
#[derive(Clone, Copy, Debug)]
enum Twist {
    /// B = a I + w J.
    Rotation(f64),
    /// B = [[a, 1], [-q, a]] with q = p2 - q0.
    Shear(f64),
}

#[derive(Clone)]
struct Torus {
    p1: f64,
    p2: f64,
    twist: Twist,
}

impl Torus {
    /// B, row-major.
    fn b(&self) -> [f64; 4] {
        let a = self.p1 - self.p2 * self.p2;
        match self.twist {
            Twist::Rotation(w) => [a, -w, w, a],
            Twist::Shear(q0) => [a, 1.0, -(self.p2 - q0), a],
        }
    }

    /// (r, rho' and z' of the transverse system, their derivatives in (rho, z)).
    #[allow(clippy::type_complexity)]
    fn transverse(&self, x: &[f64]) -> (f64, [f64; 2], [f64; 4]) {
        let r = x[0].hypot(x[1]);
        let (rho, z) = (r - 1.0, x[2]);
        let b = self.b();
        let s = rho * rho + z * z;
        let g = [
            b[0] * rho + b[1] * z - s * rho,
            b[2] * rho + b[3] * z - s * z,
        ];
        let dg = [
            b[0] - s - 2.0 * rho * rho,
            b[1] - 2.0 * rho * z,
            b[2] - 2.0 * rho * z,
            b[3] - s - 2.0 * z * z,
        ];
        (r, g, dg)
    }
}

impl VectorField for Torus {
    fn dim(&self) -> usize {
        3
    }
    fn rhs(&self, _t: f64, x: &[f64], _m: Mode, out: &mut [f64]) {
        // x' = (x/r) rho' - y, y' = (y/r) rho' + x, z' = z'.
        let (r, g, _) = self.transverse(x);
        out[0] = x[0] / r * g[0] - x[1];
        out[1] = x[1] / r * g[0] + x[0];
        out[2] = g[1];
    }
}

impl Torus {
    /// J·V on the piece `mode`, for `Linearize`.
    fn jv(&self, x: &[f64], _mode: Mode, v: &[f64], m: usize, jv: &mut [f64]) {
        let (r, g, dg) = self.transverse(x);
        let (cx, cy) = (x[0] / r, x[1] / r);
        let r3 = r * r * r;
        // d(x/r) and d(y/r) in (x, y); d rho = (cx, cy).
        let j = [
            x[1] * x[1] / r3 * g[0] + cx * dg[0] * cx,
            -x[0] * x[1] / r3 * g[0] + cx * dg[0] * cy - 1.0,
            cx * dg[1],
            -x[0] * x[1] / r3 * g[0] + cy * dg[0] * cx + 1.0,
            x[0] * x[0] / r3 * g[0] + cy * dg[0] * cy,
            cy * dg[1],
            dg[2] * cx,
            dg[2] * cy,
            dg[3],
        ];
        for c in 0..m {
            for row in 0..3 {
                jv[row * m + c] = (0..3).map(|k| j[row * 3 + k] * v[k * m + c]).sum();
            }
        }
    }
}
huntmap_testkit::linearize_from_jac!(Torus, jv);

/// S = I: no orbit is symmetric (x(T/2) is the cycle's far side), so the orbit branches use
/// the full return map's multipliers only.
impl Symmetric for Torus {
    fn apply_symmetry(&self, x: &[f64], out: &mut [f64]) {
        out.copy_from_slice(x);
    }
}

/// The Jacobian of `rhs_and_jv` against central differences of `rhs`, off the cycle.
#[test]
#[allow(clippy::approx_constant)] // 0.3183 is a rotation angle [rad], not 1/pi
fn torus_jacobian_is_the_derivative_of_its_field() {
    for twist in [Twist::Rotation(0.3183), Twist::Shear(0.05)] {
        let sys = Torus {
            p1: 0.07,
            p2: 0.2,
            twist,
        };
        let x = [1.1, -0.4, 0.15];
        let mut v = [0.0; 9];
        for i in 0..3 {
            v[i * 3 + i] = 1.0;
        }
        let (mut f, mut jv) = ([0.0; 3], [0.0; 9]);
        sys.rhs_and_jv(0.0, &x, 0, &v, 3, &mut f, &mut jv);
        for c in 0..3 {
            let h = 1e-6;
            let (mut xp, mut xm) = (x, x);
            xp[c] += h;
            xm[c] -= h;
            let (mut fp, mut fm) = ([0.0; 3], [0.0; 3]);
            sys.rhs(0.0, &xp, 0, &mut fp);
            sys.rhs(0.0, &xm, 0, &mut fm);
            for r in 0..3 {
                let d = (fp[r] - fm[r]) / (2.0 * h);
                assert!((jv[r * 3 + c] - d).abs() < 1e-8, "{twist:?} J[{r}][{c}]");
            }
        }
    }
}

type TorusLens = fn(&mut Torus, f64) -> Result<(), String>;

/// The orbit problem in the plane (p1, p2) (a [`Plane`] of lenses, p2 its context) on the
/// section y = 0, y' > 0, where the cycle passes through (x, z) = (1, 0).
fn torus_problem(
    twist: Twist,
    p1: f64,
    p2: f64,
) -> PeriodicProblem<Torus, Plane<TorusLens, TorusLens>> {
    let sys = Torus { p1, p2, twist };
    let map = ReturnMap::new(
        sys,
        PoincareSection::rising(1, 0.0),
        &ShootingSettings::default(),
    )
    .unwrap();
    let plane = Plane {
        first: (|f: &mut Torus, v: f64| {
            f.p1 = v;
            Ok(())
        }) as TorusLens,
        second: (|f: &mut Torus, v: f64| {
            f.p2 = v;
            Ok(())
        }) as TorusLens,
        p2,
    };
    PeriodicProblem::new(map, plane, 1)
}

/// The Neimark-Sacker point of the cycle followed in p1 upwards from p2^2 - 0.05 at p2.
fn seed(twist: Twist, p2: f64) -> SpecialPoint {
    let p1 = p2 * p2 - 0.05;
    let s = OrbitSettings {
        cont: ContSettings {
            ds0: 0.01,
            ds_max: 0.02,
            p_min: p1,
            p_max: p1 + 0.1,
            p_scale: 1.0,
            direction: 1.0,
            ..ContSettings::default()
        },
        ..OrbitSettings::default()
    };
    let mut all = |_: &OrbitPoint, _: &[SpecialPoint]| true;
    let br = continue_orbit(
        torus_problem(twist, p1, p2),
        Start::At {
            u0: &[1.0, 0.0],
            p0: p1,
        },
        &[],
        &s,
        &mut all,
    )
    .unwrap();
    let ns: Vec<&SpecialPoint> = br
        .special
        .iter()
        .filter(|s| s.kind == Kind::NeimarkSacker)
        .collect();
    assert_eq!(ns.len(), 1, "{:?}", br.special);
    ns[0].clone()
}

/// Traces the Neimark-Sacker curve of `twist` from the seed at p2_0 towards p2_end.
fn trace(twist: Twist, p2_0: f64, p2_end: f64) -> SingularCurve {
    let sp = seed(twist, p2_0);
    assert!(
        (sp.param - p2_0 * p2_0).abs() < 1e-6,
        "seed at p1 = {}",
        sp.param
    );
    let set2 = |pr: &mut PeriodicProblem<Torus, Plane<TorusLens, TorusLens>>, p2: f64| {
        pr.lens_mut().p2 = p2
    };
    let s = ContSettings {
        ds0: 0.01,
        ds_max: 0.05,
        p_min: p2_0.min(p2_end),
        p_max: p2_0.max(p2_end),
        p_scale: 1.0,
        newton_tol: 1e-10,
        direction: (p2_end - p2_0).signum(),
        ..ContSettings::default()
    };
    singular_curve_of(
        torus_problem(twist, sp.param, p2_0),
        set2,
        Singularity::NeimarkSacker,
        (&sp.u, sp.param, p2_0),
        (-1.0, 2.0),
        (&[], 1.0),
        s,
    )
    .unwrap()
}

#[test]
#[allow(clippy::approx_constant)] // 0.3183 is a rotation angle [rad], not 1/pi
fn torus_neimark_sacker_curve_is_the_parabola_with_the_rotation_angle() {
    let w = 0.3183;
    let started = std::time::Instant::now();
    let c = trace(Twist::Rotation(w), -0.4, 0.8);
    let (mut e_curve, mut e_theta, mut e_u) = (0.0_f64, 0.0_f64, 0.0_f64);
    for q in &c.points {
        e_curve = e_curve.max((q.p1 - q.p2 * q.p2).abs());
        e_theta = e_theta.max((q.theta.unwrap() - 2.0 * PI * w).abs());
        e_u = e_u.max((q.u[0] - 1.0).abs().max(q.u[1].abs()));
        assert!(
            (q.kappa.unwrap() - (2.0 * PI * w).cos()).abs() < 1e-7,
            "{q:?}"
        );
    }
    eprintln!(
        "rotation: {} points in {:.2} s, max |p1 - p2^2| = {e_curve:.1e}, max |theta - 2 pi w| \
         = {e_theta:.1e}, max |u - (1, 0)| = {e_u:.1e}; ended: {}",
        c.points.len(),
        started.elapsed().as_secs_f64(),
        c.end
    );
    assert!(c.points.len() > 10, "{c:?}");
    // DM is exact to the integration's ~1e-11 and the multipliers' product has the derivative
    // 4 pi in p1: the curve stands within Newton's tolerance (1e-10, on g scaled to a distance)
    // of the parabola (measured 1e-10), asserted to 1e-9; theta to the integration's 1e-11.
    assert!(e_curve < 1e-9 && e_theta < 1e-9 && e_u < 1e-9);
    let last = c.points.last().unwrap();
    assert!((last.p2 - 0.8).abs() < 1e-9, "{} at {last:?}", c.end);
    assert!(!c.end.to_string().contains("neutral saddle"), "{}", c.end);
}

#[test]
fn torus_neimark_sacker_curve_ends_where_its_pair_turns_real() {
    // q = p2 - 0.05: the pair e^{±2 pi i sqrt q} meets at 1 at p2 = 0.05 (p1 = 0.0025).
    let q0 = 0.05;
    let started = std::time::Instant::now();
    let c = trace(Twist::Shear(q0), 0.25, -0.3);
    let last = c.points.last().unwrap();
    eprintln!(
        "shear: {} points in {:.2} s, last at p2 = {:.3e} (kappa {:?}); ended: {}",
        c.points.len(),
        started.elapsed().as_secs_f64(),
        last.p2,
        last.kappa,
        c.end
    );
    assert!(
        c.end.to_string().contains("neutral saddle") && c.end.to_string().contains("1:1"),
        "{}",
        c.end
    );
    let (mut e_curve, mut e_theta) = (0.0_f64, 0.0_f64);
    for q in &c.points {
        e_curve = e_curve.max((q.p1 - q.p2 * q.p2).abs());
        assert!(q.p2 >= q0 - 1e-9, "past the resonance: {q:?}");
        let theta = 2.0 * PI * (q.p2 - q0).max(0.0).sqrt();
        e_theta = e_theta.max((q.theta.unwrap() - theta).abs());
    }
    eprintln!("shear: max |p1 - p2^2| = {e_curve:.1e}, max |theta - 2 pi sqrt q| = {e_theta:.1e}");
    assert!(c.points.len() >= 5, "{c:?}");
    // Near the double multiplier its two halves are only ~sqrt(1e-11) accurate (theta to
    // 2 pi sqrt(1e-11) ~ 2e-5, asserted to 1e-4; measured 3e-11 at the points taken), their sum
    // (kappa) stays ~1e-11 accurate: the curve and the resonance to 1e-9 (measured 3e-11).
    assert!(e_curve < 1e-9 && e_theta < 1e-4);
    // The last point is the located resonance: kappa = 1 there.
    assert!((last.p2 - q0).abs() < 1e-9, "{last:?}");
    assert!((last.kappa.unwrap() - 1.0).abs() < 1e-9, "{last:?}");
}
