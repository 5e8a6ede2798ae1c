//! The Poincaré section as a plane: the coordinate hyperplane x_k = c crossed in a given
//! direction, with the reduction of states and matrices to its n - 1 free coordinates. A leaf
//! below the flow and the return maps.

use crate::ShootingError;
use huntmap_ode::{DimensionMismatch, Direction, Section};

/// The Poincaré section `x[index]` = value, counted when crossed in `direction`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PoincareSection {
    /// State component k whose value defines the plane.
    pub index: usize,
    /// The plane's coordinate c.
    pub value: f64,
    /// Which crossings count ([`Direction::Rising`]: x_k increasing through c).
    pub direction: Direction,
}

impl PoincareSection {
    /// The section `x[index]` = value crossed in `direction`.
    pub fn new(index: usize, value: f64, direction: Direction) -> Self {
        PoincareSection {
            index,
            value,
            direction,
        }
    }

    /// `x[index]` = value, crossed with x_k increasing.
    pub fn rising(index: usize, value: f64) -> Self {
        Self::new(index, value, Direction::Rising)
    }

    /// `x[index]` = value, crossed with x_k decreasing.
    pub fn falling(index: usize, value: f64) -> Self {
        Self::new(index, value, Direction::Falling)
    }

    /// The section function g(x) = x_k − c.
    pub fn g(&self, x: &[f64]) -> f64 {
        x[self.index] - self.value
    }

    /// The terminal event of the integrator for this section.
    pub(crate) fn terminal(&self) -> Section {
        Section::terminal(self.index, self.value, self.direction)
    }

    /// Checks that the section fits a field of dimension n.
    pub fn check(&self, n: usize) -> Result<(), ShootingError> {
        self.terminal()
            .check(n)
            .map_err(ShootingError::from_setting)
    }

    /// A guess of dimension n put on the section (its x_k replaced by c); a guess of another
    /// length is refused.
    pub fn put_on(&self, guess: &[f64], n: usize) -> Result<Vec<f64>, ShootingError> {
        DimensionMismatch::check(n, guess.len())?;
        let mut x = guess.to_vec();
        x[self.index] = self.value;
        Ok(x)
    }

    /// The n − 1 free coordinates of x (x without x_k).
    pub fn reduce(&self, x: &[f64]) -> Vec<f64> {
        x.iter()
            .enumerate()
            .filter(|&(i, _)| i != self.index)
            .map(|(_, &v)| v)
            .collect()
    }

    /// The point of the section whose free coordinates are u (x_k = c inserted).
    pub fn embed(&self, u: &[f64]) -> Vec<f64> {
        let mut x = Vec::with_capacity(u.len() + 1);
        x.extend_from_slice(&u[..self.index]);
        x.push(self.value);
        x.extend_from_slice(&u[self.index..]);
        x
    }

    /// DP = (I − f e_kᵀ / f_k) Φ (n×n row-major), from the fundamental matrix Φ (n×n
    /// row-major) over the return time and the field f at the return point. Not finite when
    /// f_k = 0 (the orbit is tangent to the section there).
    pub fn return_jacobian(&self, fundamental: &[f64], f: &[f64]) -> Vec<f64> {
        let n = f.len();
        let k = self.index;
        let row_k = &fundamental[k * n..(k + 1) * n];
        let mut dp = fundamental.to_vec();
        for i in 0..n {
            let c = f[i] / f[k];
            for (d, &r) in dp[i * n..(i + 1) * n].iter_mut().zip(row_k) {
                *d -= c * r;
            }
        }
        // Row k is zero in exact arithmetic.
        dp[k * n..(k + 1) * n].fill(0.0);
        dp
    }

    /// The (n−1)×(n−1) block of an n×n row-major matrix on the free coordinates.
    pub fn reduce_matrix(&self, m: &[f64], n: usize) -> Vec<f64> {
        let k = self.index;
        let mut out = Vec::with_capacity((n - 1) * (n - 1));
        for i in (0..n).filter(|&i| i != k) {
            for j in (0..n).filter(|&j| j != k) {
                out.push(m[i * n + j]);
            }
        }
        out
    }
}
