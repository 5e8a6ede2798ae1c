//! Equations of motion of the three-axle bogie: suspension forces Eqs.(11)-(12) and the
//! equations of motion Eq.(10), with the contact forces of Eqs.(1)-(9) (`contact`).
//!
//! Derived in one frame (x forward, y left, z up, right-hand rule; see `contact`). Against the
//! printed equations this changes, each said once where it is coded:
//! - Eq.(10) wheelset yaw: the moments of the contact forces are -b(F_lx - F_rx) and
//!   -b psi (F_ly - F_ry) (printed with +; the printed sign gives negative yaw creep damping),
//!   PARAMETERS.md sign slip 1;
//! - Eq.(10) frame roll: +b1 ΣF_zf (printed -b1 ΣF_zf, a negative primary roll stiffness),
//!   PARAMETERS.md sign slip 2;
//! - frame roll phi_t is positive left-side-up; the printed Eq.(11)-(12) and the roll equation
//!   use the opposite sense for phi_t (their +h1 phi_t, +h2 phi_t, -h1 ΣF_yf, -h2 F_yt), so those
//!   four signs flip here with no change to the motion;
//! - Eq.(12): F_yt acts at the middle wheelset, so it carries -d_e psi_t (zero by default);
//!   without it the printed +d_e F_yt yaw term would make the stiffness matrix unsymmetric.

use crate::contact::{
    flange_force, wheel_forces, wheelset_angles, wheelset_roll, FlangePiece, WheelForces,
    WheelsetMotion,
};
use crate::params::{Param, Params};
use crate::scalar::sin_cos_f64;
use crate::scalar::{Dual, Scalar};
use crate::state::*;
use huntmap_system::{Lens, Linearize, Mode, Symmetric, VectorField};

/// Which signs to use for the two terms PARAMETERS.md calls sign slips.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Equations {
    /// Consistently derived (the default, and the only physical choice).
    #[default]
    Derived,
    /// The printed sign of the wheelset-yaw contact moments (slip 1), kept only so that tests
    /// can show what it does.
    PrintedYaw,
    /// The printed sign of the frame's primary roll moment (slip 2), for the same purpose.
    PrintedRoll,
}

/// The bogie of the paper as a piecewise-smooth vector field on R^18 (state order Eq.(13)).
///
/// Switching functions (Eq.(9)'s surfaces |y_wi| = eta): g_{2i} = y_wi - eta and
/// g_{2i+1} = y_wi + eta, i = 0, 1, 2 (leading, middle, trailing).
#[derive(Clone, Debug)]
pub struct Bogie {
    pub params: Params,
    pub equations: Equations,
}

/// Primary suspension forces of wheelset i, Eq.(11).
#[derive(Clone, Copy, Debug)]
pub struct PrimaryForces<T> {
    pub fx: T,
    pub fy: T,
    pub fz: T,
}

/// Secondary suspension forces, Eq.(12).
#[derive(Clone, Copy, Debug)]
pub struct SecondaryForces<T> {
    pub fx: T,
    pub fy: T,
    pub fz: T,
}

/// The contact forces on one wheelset, in track axes, as the wheelset rows of Eq.(10) sum
/// them: creep and normal forces of the left and right wheels, the flange force of Eq.(9) and
/// the yaw moment of the contact forces.
#[derive(Clone, Copy, Debug)]
struct WheelsetContact<T> {
    fy_l: T,
    fy_r: T,
    ny_l: T,
    ny_r: T,
    flange: T,
    moment: T,
    mz_l: T,
    mz_r: T,
}

/// Frame displacements and velocities.
#[derive(Clone, Copy, Debug)]
struct Frame<T> {
    y: T,
    psi: T,
    phi: T,
    ydot: T,
    psidot: T,
    phidot: T,
}

/// Eq.(11): primary forces of wheelset i (0-based) on the frame:
/// F_xfi = 2 K_px b1 (psi_wi - psi_t) + 2 C_px b1 (..)',
/// F_yfi = 2 K_pyi (y_wi - y_t - x_i psi_t - h1 phi_t) + 2 C_py (..)' with x_i = l_b of Eq.(11)
/// with its sign (l1 - d_e, -d_e, -(l1 + d_e)); -h1 phi_t where the printed equation has +h1 phi_t
/// (roll sense, see the module doc),
/// F_zfi = 2 K_pz b1 (phi_wi - phi_t) + 2 C_pz b1 (..)'.
#[inline(always)]
fn primary_forces<T: Scalar>(
    p: &Params,
    i: usize,
    w: &WheelsetMotion<T>,
    phi_w: T,
    f: &Frame<T>,
) -> PrimaryForces<T> {
    let xi = p.x_wheelset(i);
    let fx =
        (w.psi - f.psi) * (2.0 * p.K_px * p.b1) + (w.psidot - f.psidot) * (2.0 * p.C_px * p.b1);
    let dy = w.y - f.y - f.psi * xi - f.phi * p.h1;
    let dydot = w.ydot - f.ydot - f.psidot * xi - f.phidot * p.h1;
    let fy = dy * (2.0 * p.k_py(i)) + dydot * (2.0 * p.C_py);
    let fz =
        (phi_w - f.phi) * (2.0 * p.K_pz * p.b1) + (w.phidot - f.phidot) * (2.0 * p.C_pz * p.b1);
    PrimaryForces { fx, fy, fz }
}

/// Eq.(12): secondary forces on the frame (the car body moves along the track centre line):
/// F_xt = 2 K_sx b2 psi_t + 2 C_sx b2 psidot_t, F_yt = 2 K_sy (y_t - h2 phi_t - d_e psi_t) +
/// 2 C_sy (..)' (printed +h2 phi_t: roll sense; -d_e psi_t added, see the module doc),
/// F_zt = 2 K_sz b2 phi_t + 2 C_sz b2 phidot_t.
#[inline(always)]
fn secondary_forces<T: Scalar>(p: &Params, f: &Frame<T>) -> SecondaryForces<T> {
    SecondaryForces {
        fx: f.psi * (2.0 * p.K_sx * p.b2) + f.psidot * (2.0 * p.C_sx * p.b2),
        fy: (f.y - f.phi * p.h2 - f.psi * p.d_e) * (2.0 * p.K_sy)
            + (f.ydot - f.phidot * p.h2 - f.psidot * p.d_e) * (2.0 * p.C_sy),
        fz: f.phi * (2.0 * p.K_sz * p.b2) + f.phidot * (2.0 * p.C_sz * p.b2),
    }
}

/// The flange piece of wheelset i in `mode`.
#[inline(always)]
pub fn flange_piece(mode: Mode, i: usize) -> FlangePiece {
    if mode & (1 << (2 * i)) != 0 {
        FlangePiece::Right
    } else if mode & (1 << (2 * i + 1)) == 0 {
        FlangePiece::Left
    } else {
        FlangePiece::Free
    }
}

/// A flange-contact surface of the bogie, y_w(wheelset) = level (level = ±eta, Eq.(8)),
/// crossed at the rate vy_w(wheelset): what the grazing detectors watch.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FlangeSurface {
    /// State index of the lateral displacement y_wi.
    pub coord: usize,
    /// State index of its rate ydot_wi.
    pub rate: usize,
    /// The contact level: +eta (right flange) or -eta (left).
    pub level: f64,
    /// Wheelset index (0-based).
    pub wheelset: usize,
}

/// The flange-contact surfaces y_wi = ±eta of the three wheelsets, in wheelset order, +eta
/// first.
pub fn flange_surfaces(eta: f64) -> [FlangeSurface; 6] {
    std::array::from_fn(|k| FlangeSurface {
        coord: y_w(k / 2),
        rate: vy_w(k / 2),
        level: [eta, -eta][k % 2],
        wheelset: k / 2,
    })
}

/// A parameter is a lens on the bogie: continuation sets it through [`Lens::set`], and a
/// value outside its physical range is refused with the parameter's one-line error.
impl Lens<Bogie> for Param {
    fn set(&mut self, bogie: &mut Bogie, value: f64) -> Result<(), String> {
        bogie.params.set(*self, value).map_err(|e| e.to_string())
    }
}

impl Bogie {
    pub fn new(params: Params) -> Self {
        Bogie {
            params,
            equations: Equations::Derived,
        }
    }

    /// Eq.(10): the right-hand side on piece `mode`, over any scalar.
    #[inline(always)]
    pub fn eval<T: Scalar>(&self, x: &[T; DIM], mode: Mode) -> [T; DIM] {
        let mut out = [T::cst(0.0); DIM];
        self.eval_into(x, mode, &mut out);
        out
    }

    /// [`Bogie::eval`] into `out` (every component is written).
    #[inline(always)]
    pub fn eval_into<T: Scalar>(&self, x: &[T; DIM], mode: Mode, out: &mut [T; DIM]) {
        let p = &self.params;
        let delta0_sc = sin_cos_f64(p.delta0);
        self.assemble(x, out, |i, w, phi_w| {
            self.wheelset_contact(i, w, phi_w, mode, delta0_sc)
        });
    }

    /// The contact forces on wheelset i (Eqs.(1)-(9)) as Eq.(10) sums them.
    #[inline(always)]
    fn wheelset_contact<T: Scalar>(
        &self,
        i: usize,
        w: &WheelsetMotion<T>,
        phi_w: T,
        mode: Mode,
        delta0_sc: (f64, f64),
    ) -> WheelsetContact<T> {
        let p = &self.params;
        let a = wheelset_angles(p, w, phi_w, delta0_sc);
        let l = wheel_forces(p, 1.0, w, &a);
        let r = wheel_forces(p, -1.0, w, &a);
        WheelsetContact {
            fy_l: l.fy,
            fy_r: r.fy,
            ny_l: l.ny,
            ny_r: r.ny,
            flange: flange_force(p, w.y, flange_piece(mode, i)),
            moment: self.contact_yaw_moment(w.psi, &l, &r),
            mz_l: l.mz,
            mz_r: r.mz,
        }
    }

    /// Eq.(10), wheelset yaw: the moment of the contact forces about the wheelset centre;
    /// N_x = 0 on a straight track (PARAMETERS.md). Derived:
    /// -b(F_lx - F_rx) - b psi (F_ly + N_ly - F_ry - N_ry); printed with + (slip 1).
    #[inline(always)]
    fn contact_yaw_moment<T: Scalar>(&self, psi: T, l: &WheelForces<T>, r: &WheelForces<T>) -> T {
        let b = self.params.b;
        let contact = (l.fx - r.fx) * b + psi * (l.fy + l.ny - r.fy - r.ny) * b;
        if self.equations == Equations::PrintedYaw {
            contact
        } else {
            -contact
        }
    }

    /// Eq.(10) with the suspension forces of Eqs.(11)-(12), given the contact forces of each
    /// wheelset from `contact(i, motion, phi_w)`: everything of the right-hand side but the
    /// contact is linear in the state.
    #[inline(always)]
    fn assemble<T: Scalar>(
        &self,
        x: &[T; DIM],
        out: &mut [T; DIM],
        mut contact: impl FnMut(usize, &WheelsetMotion<T>, T) -> WheelsetContact<T>,
    ) {
        let p = &self.params;
        let frame = Frame {
            y: x[Y_T],
            psi: x[PSI_T],
            phi: x[PHI_T],
            ydot: x[VY_T],
            psidot: x[VPSI_T],
            phidot: x[VPHI_T],
        };
        let zero = T::cst(0.0);
        let (mut sum_fx, mut sum_fy, mut sum_fz, mut yaw_fy) = (zero, zero, zero, zero);
        for i in 0..3 {
            let (y, ydot) = (x[y_w(i)], x[vy_w(i)]);
            let (phi_w, phidot_w) = wheelset_roll(p, y, ydot);
            let w = WheelsetMotion {
                y,
                ydot,
                psi: x[psi_w(i)],
                psidot: x[vpsi_w(i)],
                phidot: phidot_w,
            };
            let c = contact(i, &w, phi_w);
            let pf = primary_forces(p, i, &w, phi_w, &frame);
            // Eq.(10), wheelset lateral.
            let lat = -pf.fy + c.fy_l + c.fy_r + c.ny_l + c.ny_r - c.flange;
            // Eq.(10), wheelset yaw.
            let yaw = -pf.fx * p.b1 + c.moment + c.mz_l + c.mz_r - phidot_w * (p.I_wy * p.omega());
            out[vy_w(i)] = lat * (1.0 / p.m_w);
            out[vpsi_w(i)] = yaw * (1.0 / p.I_wz);
            out[y_w(i)] = ydot;
            out[psi_w(i)] = w.psidot;
            sum_fx = sum_fx + pf.fx;
            sum_fy = sum_fy + pf.fy;
            sum_fz = sum_fz + pf.fz;
            yaw_fy = yaw_fy + pf.fy * p.x_wheelset(i);
        }
        let s = secondary_forces(p, &frame);
        // Eq.(10), frame lateral.
        out[VY_T] = (-s.fy + sum_fy) * (1.0 / p.m_t);
        // Eq.(10), frame yaw: -b2 F_xt + d_e F_yt + b1 ΣF_xf + Σ x_i F_yfi.
        out[VPSI_T] = (-s.fx * p.b2 + s.fy * p.d_e + sum_fx * p.b1 + yaw_fy) * (1.0 / p.I_tz);
        // Eq.(10), frame roll: +b1 ΣF_zf (printed -b1, slip 2) + h1 ΣF_yf - b2 F_zt + h2 F_yt
        // (printed -h1, -h2: roll sense, see the module doc).
        let primary_roll = if self.equations == Equations::PrintedRoll {
            -sum_fz * p.b1
        } else {
            sum_fz * p.b1
        };
        out[VPHI_T] = (primary_roll + sum_fy * p.h1 - s.fz * p.b2 + s.fy * p.h2) * (1.0 / p.I_tx);
        out[Y_T] = frame.ydot;
        out[PSI_T] = frame.psidot;
        out[PHI_T] = frame.phidot;
    }

    /// Largest beta of Eq.(5) over the six contacts (> 3: sliding), for diagnostics.
    pub fn max_beta(&self, x: &[f64]) -> f64 {
        let p = &self.params;
        let mut m: f64 = 0.0;
        for i in 0..3 {
            let (phi, phidot) = wheelset_roll(p, x[y_w(i)], x[vy_w(i)]);
            let w = WheelsetMotion {
                y: x[y_w(i)],
                ydot: x[vy_w(i)],
                psi: x[psi_w(i)],
                psidot: x[vpsi_w(i)],
                phidot,
            };
            let a = wheelset_angles(p, &w, phi, sin_cos_f64(p.delta0));
            m = m
                .max(wheel_forces(p, 1.0, &w, &a).beta)
                .max(wheel_forces(p, -1.0, &w, &a).beta);
        }
        m
    }

    fn jv_dual<const N: usize>(
        &self,
        x: &[f64],
        mode: Mode,
        v: &[f64],
        col0: usize,
        m: usize,
        f_out: &mut [f64],
        jv_out: &mut [f64],
    ) {
        let mut xd = [Dual::<N>::cst(0.0); DIM];
        for i in 0..DIM {
            xd[i].re = x[i];
            for k in 0..N.min(m - col0) {
                xd[i].du[k] = v[i * m + col0 + k];
            }
        }
        let fd = self.eval(&xd, mode);
        for i in 0..DIM {
            f_out[i] = fd[i].re;
            for k in 0..N.min(m - col0) {
                jv_out[i * m + col0 + k] = fd[i].du[k];
            }
        }
    }
}

/// Eq.(10) without the contact forces (suspension, inertia, the gyroscopic term) is linear in
/// the state, with a Jacobian that depends on the parameters alone; with the map from each
/// wheelset's contact forces (lateral sum, yaw moment) to the accelerations, as the nonzero
/// entries of one DIM × (DIM + 6) matrix: columns 0..DIM the state, DIM + 2i and DIM + 2i + 1
/// the contact of wheelset i.
#[derive(Clone, Copy)]
struct LinearPart {
    len: usize,
    at: [(u8, u8); LINEAR_MAX],
    value: [f64; LINEAR_MAX],
}

/// Columns of [`LinearPart`]: the state and the six contact inputs.
const EXT: usize = DIM + 6;
const LINEAR_MAX: usize = DIM * EXT;

thread_local! {
    /// The [`LinearPart`] of the parameters (and sign variant) used last on this thread: a
    /// variational integration evaluates thousands of J·V at one parameter set.
    static LINEAR: std::cell::RefCell<Option<(Params, Equations, LinearPart)>> =
        const { std::cell::RefCell::new(None) };
}

impl Bogie {
    /// The [`LinearPart`], by the assembly of Eq.(10) over EXT infinitesimals with the
    /// contact forces as inputs (exact: the assembly is linear in both).
    fn linear_part(&self) -> LinearPart {
        let mut xd = [Dual::<EXT>::cst(0.0); DIM];
        for (i, xi) in xd.iter_mut().enumerate() {
            xi.du[i] = 1.0;
        }
        let input = |k: usize| {
            let mut d = Dual::<EXT>::cst(0.0);
            d.du[k] = 1.0;
            d
        };
        let zero = Dual::<EXT>::cst(0.0);
        let mut fd = [zero; DIM];
        self.assemble(&xd, &mut fd, |i, _, _| WheelsetContact {
            fy_l: input(DIM + 2 * i),
            fy_r: zero,
            ny_l: zero,
            ny_r: zero,
            flange: zero,
            moment: input(DIM + 2 * i + 1),
            mz_l: zero,
            mz_r: zero,
        });
        let mut lp = LinearPart {
            len: 0,
            at: [(0, 0); LINEAR_MAX],
            value: [0.0; LINEAR_MAX],
        };
        for (r, f) in fd.iter().enumerate() {
            for (c, &d) in f.du.iter().enumerate() {
                if d != 0.0 {
                    lp.at[lp.len] = (r as u8, c as u8);
                    lp.value[lp.len] = d;
                    lp.len += 1;
                }
            }
        }
        lp
    }

    /// Runs `f` on this bogie's [`LinearPart`] (cached per thread for the last parameters).
    fn with_linear_part<R>(&self, f: impl FnOnce(&LinearPart) -> R) -> R {
        LINEAR.with(|cell| {
            let mut c = cell.borrow_mut();
            let hit = matches!(&*c, Some((p, e, _)) if *p == self.params && *e == self.equations);
            if !hit {
                *c = Some((self.params.clone(), self.equations, self.linear_part()));
            }
            f(&c.as_ref().expect("just set").2)
        })
    }

    /// J·V for the DIM×DIM block `v` (the variational equations' J·Φ), using the structure of Eq.(10):
    /// the contact forces on wheelset i depend on its own (y, ydot, psi, psidot) alone, so
    /// they are differentiated with four infinitesimals; the rest is linear, with the
    /// constant [`LinearPart`]. J·V = A·V + B·(C_i applied to wheelset i's four rows of V).
    /// The same numbers as [`Bogie::jv_dual`] to rounding, at a fraction of the cost
    /// (`model/benches/rhs.rs`).
    fn jv_split(&self, x: &[f64], mode: Mode, v: &[f64], f_out: &mut [f64], jv_out: &mut [f64]) {
        let p = &self.params;
        let delta0_sc = sin_cos_f64(p.delta0);
        const M: usize = DIM;
        let xs: &[f64; DIM] = x[..DIM].try_into().expect("state of dimension DIM");
        // The contact of each wheelset with its derivatives in (y, ydot, psi, psidot); the
        // field from them.
        let mut local = [[Dual::<4>::cst(0.0); 2]; 3];
        let mut f = [0.0; DIM];
        self.assemble(xs, &mut f, |i, w, _| {
            let at = |re: f64, k: usize| {
                let mut du = [0.0; 4];
                du[k] = 1.0;
                Dual::<4>::new(re, du)
            };
            let (y, ydot) = (at(w.y, 0), at(w.ydot, 1));
            let (phi4, phidot4) = wheelset_roll(p, y, ydot);
            let w4 = WheelsetMotion {
                y,
                ydot,
                psi: at(w.psi, 2),
                psidot: at(w.psidot, 3),
                phidot: phidot4,
            };
            let c = self.wheelset_contact(i, &w4, phi4, mode, delta0_sc);
            local[i] = [
                c.fy_l + c.fy_r + c.ny_l + c.ny_r - c.flange,
                c.moment + c.mz_l + c.mz_r,
            ];
            WheelsetContact {
                fy_l: c.fy_l.re,
                fy_r: c.fy_r.re,
                ny_l: c.ny_l.re,
                ny_r: c.ny_r.re,
                flange: c.flange.re,
                moment: c.moment.re,
                mz_l: c.mz_l.re,
                mz_r: c.mz_r.re,
            }
        });
        f_out[..DIM].copy_from_slice(&f);
        // The contact inputs' tangents: C_i times wheelset i's rows of V.
        let mut ext = [[0.0; M]; 6];
        for (i, l) in local.iter().enumerate() {
            let rows = [y_w(i), vy_w(i), psi_w(i), vpsi_w(i)];
            for (q, &r) in rows.iter().enumerate() {
                let vr = &v[r * M..(r + 1) * M];
                for (e, d) in ext[2 * i..2 * i + 2].iter_mut().zip(l) {
                    let dq = d.du[q];
                    for (o, vv) in e.iter_mut().zip(vr) {
                        *o += dq * vv;
                    }
                }
            }
        }
        jv_out[..DIM * M].fill(0.0);
        self.with_linear_part(|lp| {
            for k in 0..lp.len {
                let (r, c) = (lp.at[k].0 as usize, lp.at[k].1 as usize);
                let a = lp.value[k];
                let src: &[f64] = if c < DIM {
                    &v[c * M..(c + 1) * M]
                } else {
                    &ext[c - DIM]
                };
                let dst = &mut jv_out[r * M..(r + 1) * M];
                for (o, s) in dst.iter_mut().zip(src) {
                    *o += a * s;
                }
            }
        });
    }
}

impl VectorField for Bogie {
    fn dim(&self) -> usize {
        DIM
    }

    fn rhs(&self, _t: f64, x: &[f64], mode: Mode, out: &mut [f64]) {
        let xs: &[f64; DIM] = x[..DIM].try_into().expect("state of dimension DIM");
        let out: &mut [f64; DIM] = (&mut out[..DIM])
            .try_into()
            .expect("output of dimension DIM");
        self.eval_into(xs, mode, out);
    }

    fn n_switch(&self) -> usize {
        6
    }

    fn switch_fn(&self, k: usize, x: &[f64]) -> f64 {
        let y = x[y_w(k / 2)];
        if k % 2 == 0 {
            y - self.params.eta
        } else {
            y + self.params.eta
        }
    }

    /// d(y_wi ∓ eta)/dt = ydot_wi, which is f's y_wi component.
    fn switch_rate(&self, k: usize, _x: &[f64], f: &[f64]) -> Option<f64> {
        Some(f[y_w(k / 2)])
    }
}

impl Linearize for Bogie {
    fn rhs_and_jv(
        &self,
        _t: f64,
        x: &[f64],
        mode: Mode,
        v: &[f64],
        m: usize,
        f_out: &mut [f64],
        jv_out: &mut [f64],
    ) {
        match m {
            1 => self.jv_dual::<1>(x, mode, v, 0, 1, f_out, jv_out),
            DIM => self.jv_split(x, mode, v, f_out, jv_out),
            _ => {
                let mut col = 0;
                while col < m {
                    self.jv_dual::<6>(x, mode, v, col, m, f_out, jv_out);
                    col += 6;
                }
            }
        }
    }

    fn jacobian(&self, _t: f64, x: &[f64], mode: Mode, jac: &mut [f64]) {
        self.full_jacobian(x, mode, jac);
    }
}

impl Bogie {
    /// The full Jacobian (DIM×DIM row-major) on piece `mode` by the direct dual evaluation of
    /// the whole field (J·I with DIM infinitesimals): what the linear analysis and the
    /// equilibria use, once per evaluation, and the reference [`Bogie::jv_split`] (the
    /// variational equations' J·V) is tested against.
    pub fn full_jacobian(&self, x: &[f64], mode: Mode, jac: &mut [f64]) {
        let mut eye = [0.0; DIM * DIM];
        for i in 0..DIM {
            eye[i * DIM + i] = 1.0;
        }
        let mut f = [0.0; DIM];
        self.jv_dual::<DIM>(x, mode, &eye, 0, DIM, &mut f, jac);
    }
}

impl Symmetric for Bogie {
    /// The left-right reflection S = -I (Eq.(13) coordinates are all odd under it).
    fn apply_symmetry(&self, x: &[f64], out: &mut [f64]) {
        for (o, xi) in out.iter_mut().zip(x) {
            *o = -xi;
        }
    }
}
