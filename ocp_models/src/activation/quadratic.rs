//! The plain quadratic activation.

use super::{write_diagonal, Activation};
use crate::diagonal_quadratic::DiagonalWeights;
use ocp_core::{DMatrix, DVector};

/// `a(r) = ½‖r‖²`, with `∂a/∂r = r` and `∂²a/∂r² = I`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct QuadraticActivation {
    nr: usize,
}

impl QuadraticActivation {
    /// `½‖r‖²` on residuals of size `nr`.
    pub fn new(nr: usize) -> Self {
        Self { nr }
    }
}

impl Activation for QuadraticActivation {
    fn has_diagonal_hessian(&self) -> bool {
        true
    }
    fn nr(&self) -> usize {
        self.nr
    }
    fn diagonal_quadratic_weights(&self) -> Option<DiagonalWeights<'_>> {
        Some(DiagonalWeights::Unit)
    }
    fn calc(&self, r: &[f64]) -> f64 {
        0.5 * r.iter().map(|a| a * a).sum::<f64>()
    }
    fn calc_diff(&self, r: &[f64], ar: &mut DVector<f64>, arr: &mut DMatrix<f64>) {
        ar.as_mut_slice().copy_from_slice(r);
        write_diagonal(arr, |_| 1.0);
    }
}
