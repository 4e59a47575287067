//! The control-regularisation residual.

use super::{JacobianBlock, Residual, ResidualData};
use crate::diagonal_quadratic::{ShiftedIdentity, Variable};
use ocp_core::{DVector, Location, Result, StateManifold};
use std::sync::Arc;

/// `r(x, u) = u − u_ref` (size `nu`), with `Rx = 0` and `Ru = I` (both constant, written once
/// in `create_data`).
#[derive(Debug, Clone)]
pub struct ControlResidual {
    state: Arc<dyn StateManifold>,
    uref: DVector<f64>,
}

impl ControlResidual {
    /// Regularises towards `uref` (finite; `nu = uref.len()`).
    pub fn new(state: Arc<dyn StateManifold>, uref: DVector<f64>) -> Result<Self> {
        ocp_core::error::check_finite("u_ref", Location::Item("the control residual"), uref.as_slice())?;
        Ok(Self { state, uref })
    }
    /// Regularises towards `u = 0`.
    pub fn zero(state: Arc<dyn StateManifold>, nu: usize) -> Self {
        Self { state, uref: DVector::zeros(nu) }
    }
    /// The reference.
    pub fn reference(&self) -> &DVector<f64> {
        &self.uref
    }
}

impl Residual for ControlResidual {
    fn state(&self) -> &Arc<dyn StateManifold> {
        &self.state
    }
    fn nr(&self) -> usize {
        self.uref.len()
    }
    fn nu(&self) -> usize {
        self.uref.len()
    }
    fn is_affine(&self) -> bool {
        true
    }
    /// `Rx = 0`, `Ru = I`.
    fn jacobian_blocks(&self) -> [JacobianBlock; 2] {
        [JacobianBlock::Zero, JacobianBlock::Identity]
    }
    /// `r = u − u_ref`.
    fn as_shifted_identity(&self) -> Option<ShiftedIdentity<'_>> {
        Some(ShiftedIdentity { of: Variable::Control, offset: self.uref.as_slice() })
    }
    fn create_data(&self) -> ResidualData {
        let mut d = ResidualData::new(self.nr(), self.state.ndx(), self.nu());
        d.ru.fill_with_identity();
        d
    }
    fn calc(&self, data: &mut ResidualData, _x: &[f64], u: &[f64]) {
        for ((r, a), b) in data.r.as_mut_slice().iter_mut().zip(u).zip(self.uref.as_slice()) {
            *r = a - b;
        }
    }
    fn calc_diff(&self, _data: &mut ResidualData, _x: &[f64], _u: &[f64]) {}
}
