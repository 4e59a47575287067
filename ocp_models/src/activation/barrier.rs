//! The quadratic barrier (box-penalty) activation.

use super::{write_diagonal, Activation};
use ocp_core::{DMatrix, DVector, Location, OcpError, Result};

/// Penalty of leaving the box `lb ≤ r ≤ ub`:
///
/// `a(r) = ½‖max(r − ub, 0)‖² + ½‖min(r − lb, 0)‖²`,
///
/// zero inside the box, quadratic outside. Per component, `∂a/∂rᵢ = rᵢ − ubᵢ` above the box,
/// `rᵢ − lbᵢ` below and `0` inside; `∂²a/∂rᵢ² = 1` outside, `0` inside (the Hessian jumps at the
/// bounds, where `a` is only `C¹`). Infinite bounds are allowed (no penalty on that side).
#[derive(Debug, Clone, PartialEq)]
pub struct QuadraticBarrierActivation {
    lb: DVector<f64>,
    ub: DVector<f64>,
}

impl QuadraticBarrierActivation {
    /// Validated bounds: same size, no NaN, `lb ≤ ub` componentwise
    /// ([`OcpError::InfeasibleBounds`] otherwise).
    pub fn new(lb: DVector<f64>, ub: DVector<f64>) -> Result<Self> {
        let location = Location::Item("the quadratic barrier activation");
        if ub.len() != lb.len() {
            return Err(OcpError::Dimension { what: "ub", location, expected: lb.len(), found: ub.len() });
        }
        for i in 0..lb.len() {
            if lb[i].is_nan() || ub[i].is_nan() {
                let value = if lb[i].is_nan() { lb[i] } else { ub[i] };
                return Err(OcpError::NonFinite { what: "barrier bound", location, index: i, value });
            }
            if lb[i] > ub[i] {
                return Err(OcpError::InfeasibleBounds { location, index: i, lb: lb[i], ub: ub[i] });
            }
        }
        Ok(Self { lb, ub })
    }
    /// Lower bounds.
    pub fn lb(&self) -> &DVector<f64> {
        &self.lb
    }
    /// Upper bounds.
    pub fn ub(&self) -> &DVector<f64> {
        &self.ub
    }
    /// The signed violation of component `i`: `rᵢ − ubᵢ > 0` above, `rᵢ − lbᵢ < 0` below, `0`
    /// inside.
    fn violation(&self, i: usize, ri: f64) -> f64 {
        if ri > self.ub[i] {
            ri - self.ub[i]
        } else if ri < self.lb[i] {
            ri - self.lb[i]
        } else {
            0.0
        }
    }
}

impl Activation for QuadraticBarrierActivation {
    fn has_diagonal_hessian(&self) -> bool {
        true
    }
    fn nr(&self) -> usize {
        self.lb.len()
    }
    fn calc(&self, r: &[f64]) -> f64 {
        0.5 * r.iter().enumerate().map(|(i, &ri)| self.violation(i, ri).powi(2)).sum::<f64>()
    }
    fn calc_diff(&self, r: &[f64], ar: &mut DVector<f64>, arr: &mut DMatrix<f64>) {
        for (i, &ri) in r.iter().enumerate() {
            ar[i] = self.violation(i, ri);
        }
        write_diagonal(arr, |i| if r[i] > self.ub[i] || r[i] < self.lb[i] { 1.0 } else { 0.0 });
    }
}
