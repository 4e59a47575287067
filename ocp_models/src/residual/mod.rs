//! Residuals `r(x, u) ∈ ℝ^nr` and their Jacobians, composed with an activation to make a cost
//! (see [`crate::ResidualCost`]).
//!
//! | residual | `r(x, u)` | `Rx` | `Ru` |
//! |---|---|---|---|
//! | [`StateResidual`] | `x ⊖ x_ref` | `J_diff,x1(x_ref, x)` | `0` |
//! | [`ControlResidual`] | `u − u_ref` | `0` | `I` |
//! | [`LinearResidual`] | `C x + D u + e` | `C` | `D` |

mod control;
mod linear;
mod state;

pub use control::ControlResidual;
pub use linear::LinearResidual;
pub use state::StateResidual;

use crate::diagonal_quadratic::ShiftedIdentity;
use ocp_core::{DMatrix, DVector, StateManifold};
use std::any::Any;
use std::sync::Arc;

/// What a residual's Jacobian block (`Rx` or `Ru`) is at every point, declared by
/// [`Residual::jacobian_blocks`] so that costs skip the products with it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum JacobianBlock {
    /// Zero everywhere: the residual does not depend on these variables.
    Zero,
    /// The identity everywhere (the block is square).
    Identity,
    /// The identity outside its leading `k × k` block, zero off that block (square; e.g. a state
    /// residual on a floating base, `k = 6`). The data holds the whole block.
    IdentityBut(usize),
    /// Anything else.
    General,
}

/// Buffers of one residual evaluation, created by [`Residual::create_data`].
///
/// Residuals with constant Jacobians write them once in `create_data` and leave them untouched
/// in `calc_diff`.
#[derive(Debug)]
pub struct ResidualData {
    /// `r(x, u)`, size `nr`.
    pub r: DVector<f64>,
    /// `Rx = ∂r/∂x` (tangent space), `nr × ndx`.
    pub rx: DMatrix<f64>,
    /// `Ru = ∂r/∂u`, `nr × nu`.
    pub ru: DMatrix<f64>,
    /// Residual-specific workspace (none of the residuals of this crate need one).
    pub workspace: Option<Box<dyn Any + Send + Sync>>,
}

impl ResidualData {
    /// Zeroed buffers.
    pub fn new(nr: usize, ndx: usize, nu: usize) -> Self {
        Self { r: DVector::zeros(nr), rx: DMatrix::zeros(nr, ndx), ru: DMatrix::zeros(nr, nu), workspace: None }
    }
}

/// A differentiable residual `r(x, u)` of size `nr` on the state manifold `state()` and `nu`
/// controls. Same contract as [`ocp_core::ActionModel`]: model/data split, `calc_diff` right
/// after `calc` at the same point, sizes assumed valid, no allocation.
pub trait Residual: Send + Sync {
    /// The state manifold of `x`.
    fn state(&self) -> &Arc<dyn StateManifold>;
    /// Size of the residual.
    fn nr(&self) -> usize;
    /// Number of controls.
    fn nu(&self) -> usize;
    /// True when `r` is affine in `(x ⊖ ·, u)` (then the Gauss–Newton Hessian of any cost built
    /// on it is exact). Default `false`.
    fn is_affine(&self) -> bool {
        false
    }
    /// The structure of `[Rx, Ru]` at every point (default: both [`JacobianBlock::General`]).
    /// A declaration the Jacobians do not satisfy gives wrong cost derivatives; the tests of
    /// `ocp_models` check each residual's declaration against its computed Jacobians.
    fn jacobian_blocks(&self) -> [JacobianBlock; 2] {
        [JacobianBlock::General, JacobianBlock::General]
    }
    /// `Some` when `r(x, u) = z − c` at every point, `z` the state (on a vector space) or the
    /// control: costs on it may then skip the residual layer (see [`crate::diagonal_quadratic`]).
    /// Default `None`. The tests of `ocp_models` check each residual's declaration.
    fn as_shifted_identity(&self) -> Option<ShiftedIdentity<'_>> {
        None
    }
    /// Buffers for this residual (constant Jacobians prefilled).
    fn create_data(&self) -> ResidualData {
        ResidualData::new(self.nr(), self.state().ndx(), self.nu())
    }
    /// `data.r = r(x, u)`.
    fn calc(&self, data: &mut ResidualData, x: &[f64], u: &[f64]);
    /// `data.rx = ∂r/∂x`, `data.ru = ∂r/∂u`.
    fn calc_diff(&self, data: &mut ResidualData, x: &[f64], u: &[f64]);
}
