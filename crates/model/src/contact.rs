//! Wheel-rail contact of one wheel: Eqs.(1)-(9) of the paper, one function per equation.
//!
//! Frame (used throughout the model): x forward, y lateral to the LEFT, z up, angles by the
//! right-hand rule (yaw psi about z, roll phi about x). Eq.(1) puts the left wheel at +y
//! (r_l = r0 + lambda y_w grows as the wheelset moves towards the left rail), which fixes this
//! frame. Wheel side: `s = +1` for the left wheel, `s = -1` for the right one (the paper's
//! upper/lower signs).

use crate::params::Params;
use crate::scalar::Scalar;

/// Contact geometry of one wheel, Eq.(1).
#[derive(Clone, Copy, Debug)]
pub struct Geometry<T> {
    /// Rolling radius r_(l,r) [m].
    pub r: T,
    /// Contact angle delta_(l,r) [rad].
    pub delta: T,
    /// sin and cos of delta.
    pub sin_delta: T,
    pub cos_delta: T,
}

/// The angles of a wheelset that its two wheels share, with their sines and cosines (one
/// `sin_cos` each per wheelset): yaw psi, roll phi_w, and the contact-angle increment
/// eps0 y_w / b of Eq.(1); and (sin, cos) of delta0. Each wheel's delta and gamma = delta ±
/// phi_w follow by the angle-addition formulas, which are exact.
#[derive(Clone, Copy, Debug)]
pub struct WheelsetAngles<T> {
    pub phi: T,
    pub psi_sc: (T, T),
    pub phi_sc: (T, T),
    /// (sin, cos) of eps0 y_w / b.
    pub incr_sc: (T, T),
    pub delta0_sc: (f64, f64),
}

/// The [`WheelsetAngles`] of wheelset motion `m` with roll `phi`, given (sin, cos) of delta0.
#[inline(always)]
pub fn wheelset_angles<T: Scalar>(
    p: &Params,
    m: &WheelsetMotion<T>,
    phi: T,
    delta0_sc: (f64, f64),
) -> WheelsetAngles<T> {
    WheelsetAngles {
        phi,
        psi_sc: m.psi.sin_cos(),
        phi_sc: phi.sin_cos(),
        incr_sc: (m.y * (p.eps0 / p.b)).sin_cos(),
        delta0_sc,
    }
}

/// Eq.(1): r_(l,r) = r0 ± lambda y_w, delta_(l,r) = delta0 ± eps0 y_w / b; sin and cos of
/// delta by angle addition from those of delta0 and eps0 y_w / b in `a`.
#[inline(always)]
pub fn contact_geometry<T: Scalar>(p: &Params, s: f64, y: T, a: &WheelsetAngles<T>) -> Geometry<T> {
    let delta = y * (s * p.eps0 / p.b) + p.delta0;
    let (s0, c0) = a.delta0_sc;
    let (si, ci) = a.incr_sc;
    let (sin_delta, cos_delta) = T::sin_cos_of_sum(delta, (T::cst(s0), T::cst(c0)), (si * s, ci));
    Geometry {
        r: y * (s * p.lambda) + p.r0,
        delta,
        sin_delta,
        cos_delta,
    }
}

/// Eq.(1): wheelset roll phi_w = sigma y_w / b, and its rate.
#[inline(always)]
pub fn wheelset_roll<T: Scalar>(p: &Params, y: T, ydot: T) -> (T, T) {
    let k = p.sigma / p.b;
    (y * k, ydot * k)
}

/// Creepages of one wheel.
#[derive(Clone, Copy, Debug)]
pub struct Creepages<T> {
    pub xi_x: T,
    pub xi_y: T,
    /// Spin creepage [1/m].
    pub xi_sp: T,
}

/// Kinematic state of a wheelset needed by the creepages.
#[derive(Clone, Copy, Debug)]
pub struct WheelsetMotion<T> {
    pub y: T,
    pub ydot: T,
    pub psi: T,
    pub psidot: T,
    pub phidot: T,
}

/// Eq.(2): longitudinal, lateral and spin creepages of wheel `s`.
/// The term v - r Omega is evaluated as -s lambda y v / r0 (exact, free of cancellation).
#[inline(always)]
pub fn creepages<T: Scalar>(
    p: &Params,
    s: f64,
    m: &WheelsetMotion<T>,
    g: &Geometry<T>,
) -> Creepages<T> {
    let v = p.v;
    let omega = p.omega();
    // Divisions by v as products with 1/v (which depends on the parameters alone, so it is
    // off the evaluation's dependency chain).
    let inv_v = 1.0 / v;
    let xi_x = m.y * (-s * p.lambda / p.r0)
        + (m.psi * m.ydot + g.r * m.psi * m.phidot - m.psidot * (s * p.b)) * inv_v;
    let xi_y = (m.psi * (-v) + m.ydot + g.r * m.phidot) * inv_v / g.cos_delta;
    let xi_sp = ((m.psi * m.phidot - omega) * (s) * g.sin_delta + m.psidot * g.cos_delta) * inv_v;
    Creepages { xi_x, xi_y, xi_sp }
}

/// Creep forces and spin moment of one wheel (contact axes or track axes).
#[derive(Clone, Copy, Debug)]
pub struct CreepForces<T> {
    pub fx: T,
    pub fy: T,
    pub mz: T,
}

/// Eq.(3): Kalker's linear theory, F_x = -f11 xi_x, F_y = -f22 xi_y - f23 xi_sp,
/// M_z = f23 xi_y - f33 xi_sp.
#[inline(always)]
pub fn kalker_linear<T: Scalar>(p: &Params, c: &Creepages<T>) -> CreepForces<T> {
    CreepForces {
        fx: c.xi_x * (-p.f11),
        fy: c.xi_y * (-p.f22) - c.xi_sp * p.f23,
        mz: c.xi_y * p.f23 - c.xi_sp * p.f33,
    }
}

/// Eq.(5): normalised resultant creep force beta = sqrt(F_x^2 + F_y^2) / (mu N). Takes 1/N
/// (see [`normal_force`]).
#[inline(always)]
pub fn normalized_creep<T: Scalar>(p: &Params, f: &CreepForces<T>, inv_normal: T) -> T {
    (f.fx * f.fx + f.fy * f.fy).sqrt() * inv_normal * (1.0 / p.mu)
}

/// Eq.(4): Shen-Hedrick-Elkins revision coefficient,
/// eps = (beta - beta^2/3 + beta^3/27)/beta for beta <= 3 (written as 1 - beta/3 + beta^2/27,
/// finite at beta = 0), 1/beta above.
#[inline(always)]
pub fn she_coefficient<T: Scalar>(beta: T) -> T {
    if beta.re() <= 3.0 {
        beta * beta * (1.0 / 27.0) - beta * (1.0 / 3.0) + 1.0
    } else {
        beta.recip()
    }
}

/// Eq.(6): revised creep forces F' = eps F, M' = eps M.
#[inline(always)]
pub fn saturate<T: Scalar>(f: &CreepForces<T>, eps: T) -> CreepForces<T> {
    CreepForces {
        fx: f.fx * eps,
        fy: f.fy * eps,
        mz: f.mz * eps,
    }
}

/// Eq.(7): from contact axes to track axes, with gamma = delta ± phi_w the tilt of the contact
/// plane: F_x = cos(psi) F'_x - cos(gamma) sin(psi) F'_y, F_y = sin(psi) F'_x +
/// cos(gamma) cos(psi) F'_y, M_z = cos(gamma) M'_z. Takes (sin psi, cos psi) and cos gamma.
#[inline(always)]
pub fn to_track_axes<T: Scalar>(f: &CreepForces<T>, (sp, cp): (T, T), cg: T) -> CreepForces<T> {
    CreepForces {
        fx: cp * f.fx - cg * sp * f.fy,
        fy: sp * f.fx + cg * cp * f.fy,
        mz: cg * f.mz,
    }
}

/// Eq.(8): normal force of wheel `s` with N_z = W/2 on a straight track:
/// returns (N, N_y, 1/N) with N = N_z / cos(gamma), N_y = ∓ N sin(gamma) and 1/N =
/// cos(gamma) / N_z (no division on the way to Eq.(5)). Takes (sin gamma, cos gamma).
#[inline(always)]
pub fn normal_force<T: Scalar>(p: &Params, s: f64, (sg, cg): (T, T)) -> (T, T, T) {
    let nz = 0.5 * p.W;
    let n = cg.recip() * nz;
    (n, n * sg * (-s), cg * (1.0 / nz))
}

/// Which piece of the flange law Eq.(9) is active.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FlangePiece {
    /// y_w < -eta: flange on the left... in the sense of Eq.(14), a left-side impact.
    Left,
    /// |y_w| <= eta: dead band.
    Free,
    /// y_w > eta: a right-side impact in the sense of Eq.(14).
    Right,
}

/// Eq.(9): piecewise-linear flange force with a dead band, on the given piece (each piece
/// extended past its boundary so the integrator can keep its order across the switch).
#[inline(always)]
pub fn flange_force<T: Scalar>(p: &Params, y: T, piece: FlangePiece) -> T {
    match piece {
        FlangePiece::Right => (y - p.eta) * p.K_r,
        FlangePiece::Free => T::cst(0.0),
        FlangePiece::Left => (y + p.eta) * p.K_r,
    }
}

/// The piece of Eq.(9) that contains y.
pub fn piece_of(p: &Params, y: f64) -> FlangePiece {
    if y > p.eta {
        FlangePiece::Right
    } else if y < -p.eta {
        FlangePiece::Left
    } else {
        FlangePiece::Free
    }
}

/// Everything the wheelset equations need from the two contacts of one wheelset, in track
/// axes: Eqs.(1)-(8) composed.
#[derive(Clone, Copy, Debug)]
pub struct WheelForces<T> {
    pub fx: T,
    pub fy: T,
    pub mz: T,
    /// Lateral component of the normal force, N_y.
    pub ny: T,
    /// beta of Eq.(5) (for diagnostics: > 3 is full sliding).
    pub beta: f64,
}

/// Eqs.(1)-(8) for wheel `s` of a wheelset in motion `m` with angles `a` (see
/// [`wheelset_angles`]). gamma = delta ± phi_w, its sine and cosine by angle addition.
#[inline(always)]
pub fn wheel_forces<T: Scalar>(
    p: &Params,
    s: f64,
    m: &WheelsetMotion<T>,
    a: &WheelsetAngles<T>,
) -> WheelForces<T> {
    let g = contact_geometry(p, s, m.y, a);
    let c = creepages(p, s, m, &g);
    let lin = kalker_linear(p, &c);
    let (sp, cp) = a.phi_sc;
    let gamma = g.delta + a.phi * s;
    let (sg, cg) = T::sin_cos_of_sum(gamma, (g.sin_delta, g.cos_delta), (sp * s, cp));
    let (_, ny, inv_n) = normal_force(p, s, (sg, cg));
    let beta = normalized_creep(p, &lin, inv_n);
    let rev = saturate(&lin, she_coefficient(beta));
    let tr = to_track_axes(&rev, a.psi_sc, cg);
    WheelForces {
        fx: tr.fx,
        fy: tr.fy,
        mz: tr.mz,
        ny,
        beta: beta.re(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn she_coefficient_is_continuous_and_c1_at_three() {
        let below = she_coefficient(3.0 - 1e-9) * (3.0 - 1e-9);
        let above = she_coefficient(3.0 + 1e-9) * (3.0 + 1e-9);
        assert!((below - 1.0).abs() < 1e-8 && (above - 1.0).abs() < 1e-8);
        // d(eps beta)/d beta = (1 - beta/3)^2 -> 0 at 3, and 0 above.
        let h = 1e-6;
        let d = (she_coefficient(3.0 - h) * (3.0 - h)
            - she_coefficient(3.0 - 2.0 * h) * (3.0 - 2.0 * h))
            / h;
        assert!(d.abs() < 1e-6);
        assert_eq!(she_coefficient(0.0), 1.0);
    }

    #[test]
    fn flange_force_is_continuous_with_dead_band() {
        let p = Params::criterion();
        assert_eq!(flange_force(&p, 0.005, FlangePiece::Free), 0.0);
        assert!(flange_force(&p, p.eta, FlangePiece::Right).abs() < 1e-9);
        assert!(flange_force(&p, -p.eta, FlangePiece::Left).abs() < 1e-9);
        assert!(
            (flange_force(&p, 0.01, FlangePiece::Right) - 146e6 * (0.01 - 0.0091)).abs() < 1e-6
        );
        assert_eq!(piece_of(&p, 0.0092), FlangePiece::Right);
        assert_eq!(piece_of(&p, -0.0092), FlangePiece::Left);
    }

    #[test]
    fn angle_addition_gives_the_sines_and_cosines_of_delta_and_gamma() {
        let p = Params::criterion();
        let d0 = p.delta0.sin_cos();
        for (y, phi) in [(0.0, 0.0), (0.004, 0.003), (-0.0093, -0.011), (0.02, 0.05)] {
            let m = WheelsetMotion {
                y,
                ydot: 0.0,
                psi: 0.002,
                psidot: 0.0,
                phidot: 0.0,
            };
            let a = wheelset_angles(&p, &m, phi, d0);
            for s in [1.0, -1.0] {
                let g = contact_geometry(&p, s, y, &a);
                assert!((g.sin_delta - g.delta.sin()).abs() < 1e-16, "{y} {s}");
                assert!((g.cos_delta - g.delta.cos()).abs() < 1e-16, "{y} {s}");
                let gamma: f64 = g.delta + s * phi;
                let (sp, cp) = a.phi_sc;
                let cg = g.cos_delta * cp - g.sin_delta * sp * s;
                let sg = g.sin_delta * cp + g.cos_delta * sp * s;
                assert!((sg - gamma.sin()).abs() < 1e-16 && (cg - gamma.cos()).abs() < 1e-16);
            }
        }
    }

    #[test]
    fn pure_lateral_slip_gives_restoring_force() {
        // A wheelset sliding left (ydot > 0) feels creep forces to the right on both wheels.
        let p = Params::criterion();
        let m = WheelsetMotion {
            y: 0.0,
            ydot: 0.01,
            psi: 0.0,
            psidot: 0.0,
            phidot: 0.0,
        };
        let d0 = p.delta0.sin_cos();
        let a = wheelset_angles(&p, &m, 0.0, d0);
        let l = wheel_forces(&p, 1.0, &m, &a);
        let r = wheel_forces(&p, -1.0, &m, &a);
        assert!(l.fy + r.fy < 0.0);
        // Centred and at rest: the spin-creep lateral forces cancel, normal forces point inwards.
        let m0 = WheelsetMotion {
            y: 0.0,
            ydot: 0.0,
            psi: 0.0,
            psidot: 0.0,
            phidot: 0.0,
        };
        let a0 = wheelset_angles(&p, &m0, 0.0, d0);
        let (l, r) = (
            wheel_forces(&p, 1.0, &m0, &a0),
            wheel_forces(&p, -1.0, &m0, &a0),
        );
        assert!((l.fy + r.fy).abs() < 1e-9 && (l.mz + r.mz).abs() < 1e-9);
        assert!(l.ny < 0.0 && r.ny > 0.0 && (l.ny + r.ny).abs() < 1e-9);
    }
}
