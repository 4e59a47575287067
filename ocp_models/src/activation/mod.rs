//! Activations `a(r)`: scalar functions of a residual `r ∈ ℝ^nr`, composed with a residual to
//! make a cost (see [`crate::ResidualCost`]).
//!
//! | activation | `a(r)` |
//! |---|---|
//! | [`QuadraticActivation`] | `½‖r‖²` |
//! | [`WeightedQuadraticActivation`] | `½ rᵀ diag(w) r` |
//! | [`QuadraticBarrierActivation`] | `½‖max(r − ub, 0)‖² + ½‖min(r − lb, 0)‖²` |
//! | [`SmoothAbsActivation`] | `Σᵢ √(rᵢ² + ε)` |

mod barrier;
mod quadratic;
mod smooth_abs;
mod weighted;

pub use barrier::QuadraticBarrierActivation;
pub use quadratic::QuadraticActivation;
pub use smooth_abs::SmoothAbsActivation;
pub use weighted::WeightedQuadraticActivation;

use crate::diagonal_quadratic::DiagonalWeights;
use ocp_core::{DMatrix, DVector};
use std::fmt::Debug;

/// A twice-differentiable scalar function `a(r)` of a residual of size `nr`.
///
/// Activations are stateless (no data): `calc` and `calc_diff` only read `r` and write into
/// caller-owned buffers, and never allocate.
pub trait Activation: Send + Sync + Debug {
    /// Size of the residual.
    fn nr(&self) -> usize;
    /// `a(r)`.
    fn calc(&self, r: &[f64]) -> f64;
    /// True when `∂²a/∂r²` is diagonal at every `r` (a separable activation); costs then scale
    /// rows instead of multiplying by the Hessian. Default `false`.
    fn has_diagonal_hessian(&self) -> bool {
        false
    }
    /// `Some` when `a(r) = ½ Σᵢ wᵢ rᵢ²` (costs may then skip the activation layer, see
    /// [`crate::diagonal_quadratic`]). Default `None`.
    fn diagonal_quadratic_weights(&self) -> Option<DiagonalWeights<'_>> {
        None
    }
    /// Gradient `ar = ∂a/∂r` (size `nr`) and Hessian `arr = ∂²a/∂r²` (`nr × nr`, fully
    /// overwritten).
    fn calc_diff(&self, r: &[f64], ar: &mut DVector<f64>, arr: &mut DMatrix<f64>);
}

/// Writes the diagonal Hessian `diag(d(i))` into `arr` (shared by the separable activations).
pub(crate) fn write_diagonal(arr: &mut DMatrix<f64>, d: impl Fn(usize) -> f64) {
    let n = arr.nrows();
    let a = arr.as_mut_slice();
    a.fill(0.0);
    for i in 0..n {
        a[i * (n + 1)] = d(i);
    }
}
