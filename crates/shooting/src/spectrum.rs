//! The multiplier algebra below the orbits: complex numbers, the eigenvalues of a monodromy or
//! return-map Jacobian sorted by modulus, the trivial multiplier and the distance between two
//! multiplier sets. A leaf: `orbit` and `floquet` both build on it.
//!
//! **Multipliers are always sorted by modulus, largest first** (ties: larger imaginary part
//! first); see `floquet`.

use crate::ShootingError;
use faer::Mat;
use huntmap_ode::DimensionMismatch;
use serde::{Deserialize, Serialize};

/// A complex number, stored (and serialized) as the pair (re, im).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(from = "(f64, f64)", into = "(f64, f64)")]
pub struct Complex {
    /// Real part.
    pub re: f64,
    /// Imaginary part.
    pub im: f64,
}

impl Complex {
    /// re + i im.
    pub fn new(re: f64, im: f64) -> Self {
        Complex { re, im }
    }

    /// Modulus |z|.
    pub fn norm(self) -> f64 {
        self.re.hypot(self.im)
    }

    /// Argument in (−π, π].
    pub fn arg(self) -> f64 {
        self.im.atan2(self.re)
    }

    /// z².
    pub fn square(self) -> Self {
        Complex::new(
            self.re * self.re - self.im * self.im,
            2.0 * self.re * self.im,
        )
    }

    /// |z − w|.
    pub fn distance(self, w: Complex) -> f64 {
        (self.re - w.re).hypot(self.im - w.im)
    }
}

impl From<(f64, f64)> for Complex {
    fn from((re, im): (f64, f64)) -> Self {
        Complex { re, im }
    }
}

impl From<Complex> for (f64, f64) {
    fn from(z: Complex) -> Self {
        (z.re, z.im)
    }
}

impl From<faer::c64> for Complex {
    fn from(z: faer::c64) -> Self {
        Complex { re: z.re, im: z.im }
    }
}

/// Sorts by modulus, largest first; equal moduli: larger imaginary part first.
pub fn sort_by_modulus(z: &mut [Complex]) {
    z.sort_by(|a, b| {
        b.norm()
            .total_cmp(&a.norm())
            .then(b.im.total_cmp(&a.im))
            .then(b.re.total_cmp(&a.re))
    });
}

/// Eigenvalues of the n×n row-major matrix m, sorted by modulus, largest first.
pub fn multipliers(m: &[f64], n: usize) -> Result<Vec<Complex>, ShootingError> {
    DimensionMismatch::check(n * n, m.len())?;
    if m.iter().any(|v| !v.is_finite()) {
        return Err(ShootingError::Eigenvalues { n });
    }
    if n == 0 {
        return Ok(Vec::new());
    }
    let a = Mat::<f64>::from_fn(n, n, |i, j| m[i * n + j]);
    let ev = a
        .eigenvalues()
        .map_err(|_| ShootingError::Eigenvalues { n })?;
    let mut z: Vec<Complex> = ev.into_iter().map(Complex::from).collect();
    sort_by_modulus(&mut z);
    Ok(z)
}

/// Index of the multiplier closest to 1 (the trivial one), if any.
pub fn trivial_index(multipliers: &[Complex]) -> Option<usize> {
    let one = Complex::new(1.0, 0.0);
    multipliers
        .iter()
        .enumerate()
        .min_by(|a, b| a.1.distance(one).total_cmp(&b.1.distance(one)))
        .map(|(i, _)| i)
}

/// |μ − 1| for the multiplier closest to 1 (infinite when there is none).
pub fn trivial_error(multipliers: &[Complex]) -> f64 {
    trivial_index(multipliers).map_or(f64::INFINITY, |i| {
        multipliers[i].distance(Complex::new(1.0, 0.0))
    })
}

/// How far two lists of multipliers are from being the same multiset (as far as a nearest
/// match tells): the largest distance from an element of either list to the nearest element
/// of the other. Infinite when the lengths differ.
pub fn match_error(a: &[Complex], b: &[Complex]) -> f64 {
    if a.len() != b.len() {
        return f64::INFINITY;
    }
    let one_way = |a: &[Complex], b: &[Complex]| {
        a.iter()
            .map(|z| {
                b.iter()
                    .map(|w| z.distance(*w))
                    .fold(f64::INFINITY, f64::min)
            })
            .fold(0.0, f64::max)
    };
    one_way(a, b).max(one_way(b, a))
}
