//! The Euclidean state space ℝⁿ.

use super::StateManifold;
use crate::linalg::{assign_scaled_identity, Argument, AssignOp, DMatrixViewMut, DVector};
use rand::{Rng, RngCore};

/// ℝⁿ with `x ⊕ dx = x + dx` and `x1 ⊖ x0 = x1 − x0`; `nx = ndx = n`.
///
/// Jacobians: `∂diff/∂x0 = −I`, `∂diff/∂x1 = I`, `∂integrate/∂x = ∂integrate/∂dx = I`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct VectorState {
    n: usize,
}

impl VectorState {
    /// ℝⁿ.
    pub fn new(n: usize) -> Self {
        Self { n }
    }
}

impl StateManifold for VectorState {
    fn nx(&self) -> usize {
        self.n
    }
    fn ndx(&self) -> usize {
        self.n
    }
    fn is_vector_space(&self) -> bool {
        true
    }
    fn zero(&self) -> DVector<f64> {
        DVector::zeros(self.n)
    }
    /// Entries uniform in [−1, 1].
    fn random(&self, rng: &mut dyn RngCore) -> DVector<f64> {
        DVector::from_fn(self.n, |_, _| rng.random_range(-1.0..1.0))
    }
    fn integrate(&self, x: &[f64], dx: &[f64], out: &mut [f64]) {
        for ((o, a), b) in out.iter_mut().zip(x).zip(dx) {
            *o = a + b;
        }
    }
    fn diff(&self, x0: &[f64], x1: &[f64], out: &mut [f64]) {
        for ((o, a), b) in out.iter_mut().zip(x0).zip(x1) {
            *o = b - a;
        }
    }
    fn jdiff(
        &self,
        _x0: &[f64],
        _x1: &[f64],
        first: Option<DMatrixViewMut<'_, f64>>,
        second: Option<DMatrixViewMut<'_, f64>>,
        op: AssignOp,
    ) {
        if let Some(mut j) = first {
            assign_scaled_identity(&mut j, -1.0, op);
        }
        if let Some(mut j) = second {
            assign_scaled_identity(&mut j, 1.0, op);
        }
    }
    fn jintegrate(
        &self,
        _x: &[f64],
        _dx: &[f64],
        first: Option<DMatrixViewMut<'_, f64>>,
        second: Option<DMatrixViewMut<'_, f64>>,
        op: AssignOp,
    ) {
        if let Some(mut j) = first {
            assign_scaled_identity(&mut j, 1.0, op);
        }
        if let Some(mut j) = second {
            assign_scaled_identity(&mut j, 1.0, op);
        }
    }
    fn jintegrate_transport(&self, _x: &[f64], _dx: &[f64], _j: DMatrixViewMut<'_, f64>, _arg: Argument) {}
}
