//! Continuation of an equilibrium branch with Hopf detection: the largest real part of a
//! complex eigenvalue pair of the field's Jacobian changes sign; located to `tol` in p.

use crate::locate::locate;
use crate::special::{Kind, SpecialPoint};
use crate::spectrum::{eigenvalues, hopf_test};
use huntmap_continuation::{ContError, ContSettings, Equilibrium, Palc, Point, Step};
use huntmap_system::{Lens, Linearize};

/// A computed equilibrium branch.
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct EquilibriumBranch {
    pub points: Vec<Point>,
    /// Largest real part of the eigenvalues at each point.
    pub abscissa: Vec<f64>,
    pub special: Vec<SpecialPoint>,
}

fn spectrum_at<F: Linearize, S: Lens<F>>(
    pr: &mut Equilibrium<F, S>,
    pt: &Point,
) -> Result<Vec<(f64, f64)>, ContError> {
    let n = pr.field.dim();
    let j = pr.field_jacobian(&pt.u, pt.p)?;
    eigenvalues(&j, n).ok_or(ContError::Evaluation {
        p: pt.p,
        reason: "eigenvalue solver failed".into(),
    })
}

/// Continues the equilibrium from (x0, p0) and locates its Hopf points to `tol` in p.
pub fn continue_equilibrium<F: Linearize, S: Lens<F>>(
    field: F,
    set: S,
    x0: &[f64],
    p0: f64,
    settings: ContSettings,
    tol: f64,
) -> Result<EquilibriumBranch, ContError> {
    let mut palc = Palc::new(Equilibrium::new(field, set), x0, p0, &[], settings)?;
    let first = palc.current().clone();
    let mut test = |pr: &mut Equilibrium<F, S>, pt: &Point| -> Result<f64, ContError> {
        Ok(hopf_test(&spectrum_at(pr, pt)?))
    };
    let mut t_prev = test(&mut palc.problem, &first)?;
    let eig0 = spectrum_at(&mut palc.problem, &first)?;
    let mut branch = EquilibriumBranch {
        abscissa: vec![eig0.iter().map(|z| z.0).fold(f64::NEG_INFINITY, f64::max)],
        points: vec![first],
        special: vec![],
    };
    while let Step::Point(pt) = palc.step()? {
        let eig = spectrum_at(&mut palc.problem, &pt)?;
        let t = hopf_test(&eig);
        if t.is_finite() && t_prev.is_finite() && t.signum() != t_prev.signum() {
            let from = branch.points.last().expect("branch has a point").clone();
            let (at, precision) = locate(&mut palc, &from, &pt, t_prev, t, &mut test, tol, false)?;
            let spectrum = spectrum_at(&mut palc.problem, &at)?;
            branch.special.push(SpecialPoint {
                kind: Kind::Hopf,
                param: at.p,
                precision,
                u: at.u.clone(),
                index: branch.points.len() - 1,
                wheelset: None,
                spectrum,
                jump: false,
            });
        }
        t_prev = t;
        branch
            .abscissa
            .push(eig.iter().map(|z| z.0).fold(f64::NEG_INFINITY, f64::max));
        branch.points.push(pt);
    }
    Ok(branch)
}
