//! Directions for branch switching: the periodic orbit born at a Hopf point of an
//! equilibrium, and the branches born at a bifurcation of a fixed point of a section map (the
//! doubled orbit at a period doubling, the asymmetric pair at a pitchfork).

use crate::spectrum::{eigenpair_near, real_eigenvector_near};
use huntmap_continuation::{ContError, Linearization, Problem};
use huntmap_ode::Direction;
use huntmap_shooting::PoincareSection;
use huntmap_system::{mode_of, Linearize};

/// The small orbit born at a Hopf point, to first order: x(t) = x_eq + a·Re(q e^{i omega t}).
#[derive(Clone, Debug, PartialEq)]
pub struct HopfSeed {
    /// The point of the linear orbit on the section (a = 1; max-norm 1), minus x_eq.
    pub direction: Vec<f64>,
    /// Angular frequency of the critical pair [rad/s].
    pub omega: f64,
    /// Real part of the critical eigenvalue (0 at the Hopf point itself).
    pub real_part: f64,
}

/// Why the linear orbit of a Hopf point could not be set up.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum HopfSeedError {
    /// The equilibrium or the section does not fit the field.
    #[error(
        "hopf_direction: the equilibrium has {components} components and the section index \
         is {index}, the field has dimension {dim}"
    )]
    Dimensions {
        components: usize,
        index: usize,
        dim: usize,
    },
    /// The eigenvalue solver failed on the Jacobian.
    #[error("eigenvalues of the Jacobian failed")]
    Eigenvalues,
    /// All eigenvalues are real.
    #[error("the equilibrium has no complex eigenvalue pair (no Hopf point)")]
    NoComplexPair,
    /// The eigenvector of the critical pair could not be computed.
    #[error("eigenvectors failed")]
    Eigenvectors,
    /// The critical mode leaves the section coordinate at rest.
    #[error(
        "the critical mode does not move the section coordinate x[{index}]: choose another \
         section"
    )]
    SectionAtRest { index: usize },
}

/// The linear orbit of the critical eigenvalue pair of the equilibrium `x_eq` (the complex
/// pair nearest the imaginary axis), phased so that it crosses `section` in its direction:
/// with q_k = r e^{i phi} the section component of the eigenvector, the point on the section is
/// Re(q e^{i theta}) with phi + theta = -pi/2 for a rising section (x_k = 0, x_k' = omega r > 0)
/// and +pi/2 for a falling one.
pub fn hopf_direction<F: Linearize>(
    field: &F,
    x_eq: &[f64],
    section: &PoincareSection,
) -> Result<HopfSeed, HopfSeedError> {
    let n = field.dim();
    if x_eq.len() != n || section.index >= n {
        return Err(HopfSeedError::Dimensions {
            components: x_eq.len(),
            index: section.index,
            dim: n,
        });
    }
    let mut j = vec![0.0; n * n];
    field.jacobian(0.0, x_eq, mode_of(field, x_eq), &mut j);
    let ev = crate::spectrum::eigenvalues(&j, n).ok_or(HopfSeedError::Eigenvalues)?;
    let critical = ev
        .iter()
        .copied()
        .filter(|z| z.1 > 1e-9 * (1.0 + z.0.abs()))
        .min_by(|a, b| a.0.abs().total_cmp(&b.0.abs()))
        .ok_or(HopfSeedError::NoComplexPair)?;
    let ((re, im), q) = eigenpair_near(&j, n, critical).ok_or(HopfSeedError::Eigenvectors)?;
    let k = section.index;
    let (qr, qi) = q[k];
    if qr.hypot(qi) < 1e-12 {
        return Err(HopfSeedError::SectionAtRest { index: k });
    }
    let phi = qi.atan2(qr);
    let target = match section.direction {
        Direction::Falling => std::f64::consts::FRAC_PI_2,
        _ => -std::f64::consts::FRAC_PI_2,
    };
    let theta = target - phi;
    let (c, s) = (theta.cos(), theta.sin());
    // Re(q e^{i theta}) = Re q cos theta - Im q sin theta.
    let mut d: Vec<f64> = q.iter().map(|z| z.0 * c - z.1 * s).collect();
    d[k] = 0.0;
    let big = d.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    d.iter_mut().for_each(|v| *v /= big);
    Ok(HopfSeed {
        direction: d,
        omega: im.abs(),
        real_part: re,
    })
}

/// The branch direction at a bifurcation of the fixed point u of the map M whose fixed points
/// are `problem`'s zeros (F = M(u) - u): the real eigenvector of DM = F_u + I for the multiplier
/// nearest `multiplier` (-1 at a period doubling of P, -1 at a pitchfork of H). Returns the
/// multiplier found and the unit eigenvector.
pub fn branch_direction<P: Problem>(
    problem: &mut P,
    u: &[f64],
    p: f64,
    multiplier: f64,
) -> Result<(f64, Vec<f64>), ContError> {
    let n = problem.dim();
    let mut lin = Linearization::new(n);
    problem.jacobian(u, p, &mut lin)?;
    for i in 0..n {
        lin.ju[i * n + i] += 1.0;
    }
    real_eigenvector_near(&lin.ju, n, multiplier).ok_or(ContError::Evaluation {
        p,
        reason: "eigenvectors of the map's Jacobian failed".into(),
    })
}
