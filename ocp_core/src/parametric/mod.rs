//! Parametric augmentation: static parameters `p` carried in the state `y = (x, p)`.
//!
//! A [`ParametricActionModel`] describes dynamics and cost that depend on `(x, p, u)`. Two
//! ordinary [`crate::ActionModel`]s are built from such pieces:
//! - [`HoldNode`]: `x⁺ = f(x, p, u)`, `p⁺ = p` (parameters held constant);
//! - [`ParameterUpdateNode`]: `x⁺ = x`, `p⁺ = p + S·u` or `p_S⁺ = u` (parameters changed).
//!
//! Both live on the augmented manifold `X × ℝ^np` ([`crate::ProductState::augmented`]), so
//! they mix freely with each other and with plain models on that manifold, and every solver
//! optimises footholds, phase durations or any other static parameter with no special code.

mod data;
mod hold;
mod update;

pub use data::{ParametricData, ParametricShape};
pub use hold::HoldNode;
pub use update::{ParameterUpdate, ParameterUpdateNode};

use crate::action::ControlBounds;
use crate::downcast::AsAnyMut;
use crate::state::StateManifold;
use std::sync::Arc;

/// Dynamics `x⁺ = f(x, p, u)` and cost `ℓ(x, p, u)` with static parameters `p ∈ ℝ^np`.
/// Same contract as [`crate::ActionModel`] (model/data split, `calc_diff` after `calc`), with
/// the extra derivative blocks `Fp, Lp, Lxp, Lpp, Lpu` in [`ParametricData`].
pub trait ParametricActionModel: AsAnyMut + Send + Sync {
    /// The manifold of `x` (without the parameters).
    fn state(&self) -> &Arc<dyn StateManifold>;
    /// Number of parameters.
    fn np(&self) -> usize;
    /// Number of controls.
    fn nu(&self) -> usize;
    /// Control bounds (box solvers); `None` when unbounded.
    fn control_bounds(&self) -> Option<&ControlBounds> {
        None
    }
    /// Short name for reports.
    fn name(&self) -> &str {
        "parametric model"
    }
    /// Allocates the buffers.
    fn create_data(&self) -> ParametricData;
    /// `cost = ℓ(x, p, u)`, `xnext = f(x, p, u)`.
    fn calc(&self, data: &mut ParametricData, x: &[f64], p: &[f64], u: &[f64]);
    /// All first derivatives of `f` and first and second derivatives of `ℓ` at `(x, p, u)`.
    fn calc_diff(&self, data: &mut ParametricData, x: &[f64], p: &[f64], u: &[f64]);
    /// [`Self::calc`] then [`Self::calc_diff`] at the same `(x, p, u)`, in one call (models that
    /// share work between the two override it).
    fn calc_and_diff(&self, data: &mut ParametricData, x: &[f64], p: &[f64], u: &[f64]) {
        self.calc(data, x, p, u);
        self.calc_diff(data, x, p, u);
    }
    /// Terminal cost `ℓ_T(x, p)`; default: the running cost at `u = 0`.
    fn calc_terminal(&self, data: &mut ParametricData, x: &[f64], p: &[f64]) {
        crate::action::with_zero_controls(self.nu(), |u| self.calc(data, x, p, u));
    }
    /// Terminal derivatives; default: the running ones at `u = 0`.
    fn calc_diff_terminal(&self, data: &mut ParametricData, x: &[f64], p: &[f64]) {
        crate::action::with_zero_controls(self.nu(), |u| self.calc_diff(data, x, p, u));
    }
}

/// A cost `ℓ(x, p, u)` for parameter-update nodes (only the cost fields of the data are used).
pub trait ParametricCost: AsAnyMut + Send + Sync {
    /// Evaluates `data.cost`.
    fn calc(&self, data: &mut ParametricData, x: &[f64], p: &[f64], u: &[f64]);
    /// Evaluates `Lx, Lp, Lu, Lxx, Lxp, Lxu, Lpp, Lpu, Luu`.
    fn calc_diff(&self, data: &mut ParametricData, x: &[f64], p: &[f64], u: &[f64]);
}
