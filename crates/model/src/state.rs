//! State vector of Eq.(13): the 9 velocities, then the 9 displacements,
//! {ydot_w1..3, psidot_w1..3, ydot_t, psidot_t, phidot_t, y_w1..3, psi_w1..3, y_t, psi_t, phi_t}.
//! (The printed Eq.(13) writes psi_wi where the velocities psidot_wi are meant.)

/// State dimension (9 degrees of freedom).
pub const DIM: usize = 18;
/// Degrees of freedom.
pub const DOF: usize = 9;

/// Index of ydot_wi.
pub const fn vy_w(i: usize) -> usize {
    i
}
/// Index of psidot_wi.
pub const fn vpsi_w(i: usize) -> usize {
    3 + i
}
/// Index of ydot_t.
pub const VY_T: usize = 6;
/// Index of psidot_t.
pub const VPSI_T: usize = 7;
/// Index of phidot_t.
pub const VPHI_T: usize = 8;
/// Index of y_wi.
pub const fn y_w(i: usize) -> usize {
    9 + i
}
/// Index of psi_wi.
pub const fn psi_w(i: usize) -> usize {
    12 + i
}
/// Index of y_t.
pub const Y_T: usize = 15;
/// Index of psi_t.
pub const PSI_T: usize = 16;
/// Index of phi_t.
pub const PHI_T: usize = 17;

/// Names of the state components, in order (for CSV headers and `--init`).
pub const NAMES: [&str; DIM] = [
    "ydot_w1",
    "ydot_w2",
    "ydot_w3",
    "psidot_w1",
    "psidot_w2",
    "psidot_w3",
    "ydot_t",
    "psidot_t",
    "phidot_t",
    "y_w1",
    "y_w2",
    "y_w3",
    "psi_w1",
    "psi_w2",
    "psi_w3",
    "y_t",
    "psi_t",
    "phi_t",
];

/// The lateral displacement of the leading wheelset [m] that hunting is started from when no
/// other start is asked for: 5 mm, inside the flange clearance (eta = 9.1 mm), as in the
/// paper's simulations.
pub const HUNTING_START_Y_W1: f64 = 0.005;

/// The default start of a hunting simulation: y_w1 = [`HUNTING_START_Y_W1`], all else zero.
pub fn hunting_start() -> [f64; DIM] {
    let mut x = [0.0; DIM];
    x[y_w(0)] = HUNTING_START_Y_W1;
    x
}

/// Looks a state component up by name: `y_w1`, or without underscores (`yw1`, `ydotw1`), or
/// with a `v` prefix for a velocity (`vyw1` = `ydot_w1`, `vpsit` = `psidot_t`).
pub fn index_of(name: &str) -> Option<usize> {
    let plain = name.replace('_', "");
    NAMES.iter().position(|n| {
        let n_plain = n.replace('_', "");
        let v_alias = format!("v{}", n_plain.replace("dot", ""));
        *n == name || n_plain == plain || (n.contains("dot") && v_alias == plain)
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn aliases() {
        assert_eq!(index_of("yw1"), Some(y_w(0)));
        assert_eq!(index_of("y_w3"), Some(y_w(2)));
        assert_eq!(index_of("psit"), Some(PSI_T));
        assert_eq!(index_of("ydotw2"), Some(vy_w(1)));
        assert_eq!(index_of("vyw2"), Some(vy_w(1)));
        assert_eq!(index_of("vpsit"), Some(VPSI_T));
        assert_eq!(index_of("zz"), None);
    }
}
