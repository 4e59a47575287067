//! The smooth absolute value (smooth 1-norm) activation.

use super::{write_diagonal, Activation};
use ocp_core::{DMatrix, DVector, Location, Result};

/// Smooth 1-norm `a(r) = Σᵢ √(rᵢ² + ε)`, with `∂a/∂rᵢ = rᵢ / √(rᵢ² + ε)` and
/// `∂²a/∂rᵢ² = ε / (rᵢ² + ε)^{3/2}`.
///
/// `ε > 0` sets the smoothing: `a` behaves like `Σ|rᵢ|` for `|rᵢ| ≫ √ε` and like the quadratic
/// `√ε + rᵢ²/(2√ε)` near zero. Note `a(0) = nr·√ε`, not 0 (a constant offset that does not
/// change the minimiser). [`SmoothAbsActivation::new`] uses Crocoddyl's default `ε = 1`.
#[derive(Debug, Clone, PartialEq)]
pub struct SmoothAbsActivation {
    nr: usize,
    eps: f64,
}

impl SmoothAbsActivation {
    /// Crocoddyl's default smoothing `ε = 1`.
    pub const DEFAULT_EPS: f64 = 1.0;

    /// `Σ √(rᵢ² + 1)` on residuals of size `nr`.
    pub fn new(nr: usize) -> Self {
        Self { nr, eps: Self::DEFAULT_EPS }
    }
    /// `Σ √(rᵢ² + ε)` with a finite `ε > 0`.
    pub fn with_eps(nr: usize, eps: f64) -> Result<Self> {
        crate::util::check_positive("ε", &Location::Item("the smooth-abs activation"), eps)?;
        Ok(Self { nr, eps })
    }
    /// The smoothing `ε`.
    pub fn eps(&self) -> f64 {
        self.eps
    }
}

impl Activation for SmoothAbsActivation {
    fn has_diagonal_hessian(&self) -> bool {
        true
    }
    fn nr(&self) -> usize {
        self.nr
    }
    fn calc(&self, r: &[f64]) -> f64 {
        r.iter().map(|a| (a * a + self.eps).sqrt()).sum()
    }
    fn calc_diff(&self, r: &[f64], ar: &mut DVector<f64>, arr: &mut DMatrix<f64>) {
        for (a, ri) in ar.as_mut_slice().iter_mut().zip(r) {
            *a = ri / (ri * ri + self.eps).sqrt();
        }
        write_diagonal(arr, |i| {
            let s = r[i] * r[i] + self.eps;
            self.eps / (s * s.sqrt())
        });
    }
}
