//! The diagonally weighted quadratic activation.

use super::{write_diagonal, Activation};
use crate::diagonal_quadratic::DiagonalWeights;
use ocp_core::{DMatrix, DVector, Location, OcpError, Result};

/// `a(r) = ½ rᵀ diag(w) r = ½ Σᵢ wᵢ rᵢ²`, with `∂a/∂r = w ⊙ r` and `∂²a/∂r² = diag(w)`.
#[derive(Debug, Clone, PartialEq)]
pub struct WeightedQuadraticActivation {
    w: DVector<f64>,
}

impl WeightedQuadraticActivation {
    /// Weights `w` (finite and `≥ 0`; `nr = w.len()`).
    pub fn new(w: DVector<f64>) -> Result<Self> {
        let loc = Location::Item("the weighted quadratic activation");
        ocp_core::error::check_finite("weights", loc.clone(), w.as_slice())?;
        if let Some(i) = w.iter().position(|&a| a < 0.0) {
            return Err(OcpError::InvalidArgument(format!("weight {i} of {loc} is negative ({})", w[i])));
        }
        Ok(Self { w })
    }
    /// The weights.
    pub fn weights(&self) -> &DVector<f64> {
        &self.w
    }
}

impl Activation for WeightedQuadraticActivation {
    fn has_diagonal_hessian(&self) -> bool {
        true
    }
    fn nr(&self) -> usize {
        self.w.len()
    }
    fn diagonal_quadratic_weights(&self) -> Option<DiagonalWeights<'_>> {
        Some(DiagonalWeights::Given(self.w.as_slice()))
    }
    fn calc(&self, r: &[f64]) -> f64 {
        0.5 * r.iter().zip(self.w.as_slice()).map(|(a, w)| w * a * a).sum::<f64>()
    }
    fn calc_diff(&self, r: &[f64], ar: &mut DVector<f64>, arr: &mut DMatrix<f64>) {
        let w = self.w.as_slice();
        for ((a, ri), wi) in ar.as_mut_slice().iter_mut().zip(r).zip(w) {
            *a = wi * ri;
        }
        write_diagonal(arr, |i| w[i]);
    }
}
