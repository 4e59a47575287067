//! The state-tracking residual.

use super::{JacobianBlock, Residual, ResidualData};
use crate::diagonal_quadratic::{ShiftedIdentity, Variable};
use ocp_core::linalg::mview_mut;
use ocp_core::{AssignOp, DVector, Location, Result, StateManifold};
use std::sync::Arc;

/// `r(x, u) = x ⊖ x_ref` (the manifold difference, size `ndx`), with
/// `Rx = ∂(x ⊖ x_ref)/∂x = J_diff,x1(x_ref, x)` (the Jacobian of `diff` with respect to its
/// second argument) and `Ru = 0`. On ℝⁿ: `r = x − x_ref`, `Rx = I`.
#[derive(Debug, Clone)]
pub struct StateResidual {
    state: Arc<dyn StateManifold>,
    xref: DVector<f64>,
    nu: usize,
}

impl StateResidual {
    /// Tracks `xref` (size `nx`, finite) on `state`, for models with `nu` controls.
    pub fn new(state: Arc<dyn StateManifold>, xref: DVector<f64>, nu: usize) -> Result<Self> {
        crate::util::check_dvector("x_ref", &Location::Item("the state residual"), &xref, state.nx())?;
        Ok(Self { state, xref, nu })
    }
    /// Tracks the manifold's neutral point `state.zero()`.
    pub fn zero(state: Arc<dyn StateManifold>, nu: usize) -> Self {
        let xref = state.zero();
        Self { state, xref, nu }
    }
    /// The reference.
    pub fn reference(&self) -> &DVector<f64> {
        &self.xref
    }
}

impl Residual for StateResidual {
    fn state(&self) -> &Arc<dyn StateManifold> {
        &self.state
    }
    fn nr(&self) -> usize {
        self.state.ndx()
    }
    fn nu(&self) -> usize {
        self.nu
    }
    /// `Rx = I` on a vector space, the identity but a leading block when the manifold says so
    /// ([`StateManifold::diff_identity_but`]), `Ru = 0`.
    fn jacobian_blocks(&self) -> [JacobianBlock; 2] {
        let rx = match self.state.diff_identity_but() {
            _ if self.state.is_vector_space() => JacobianBlock::Identity,
            Some(k) if k > 0 => JacobianBlock::IdentityBut(k),
            _ => JacobianBlock::General,
        };
        [rx, JacobianBlock::Zero]
    }
    /// `r = x − x_ref` on a vector space.
    fn as_shifted_identity(&self) -> Option<ShiftedIdentity<'_>> {
        self.state.is_vector_space().then_some(ShiftedIdentity { of: Variable::State, offset: self.xref.as_slice() })
    }
    /// Buffers with `Rx = I` prefilled on a vector space (constant there), and outside the
    /// leading block when the Jacobian is the identity but that block.
    fn create_data(&self) -> ResidualData {
        let mut d = ResidualData::new(self.nr(), self.state.ndx(), self.nu);
        if matches!(self.jacobian_blocks()[0], JacobianBlock::Identity | JacobianBlock::IdentityBut(_)) {
            d.rx.fill_with_identity();
        }
        d
    }
    fn calc(&self, data: &mut ResidualData, x: &[f64], _u: &[f64]) {
        self.state.diff(self.xref.as_slice(), x, data.r.as_mut_slice());
    }
    fn calc_diff(&self, data: &mut ResidualData, x: &[f64], _u: &[f64]) {
        match self.jacobian_blocks()[0] {
            JacobianBlock::Identity => {}
            JacobianBlock::IdentityBut(k) => {
                self.state.jdiff_leading_block(self.xref.as_slice(), x, data.rx.view_mut((0, 0), (k, k)));
            }
            _ => self.state.jdiff(self.xref.as_slice(), x, None, Some(mview_mut(&mut data.rx)), AssignOp::Set),
        }
    }
}
