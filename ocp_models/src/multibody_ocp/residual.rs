//! Residuals that read a [`MultibodyPoint`], and every plain [`Residual`] as one of them.

use super::point::{MultibodyPoint, Requirements};
use crate::multibody::{Model, MultibodyState};
use crate::residual::{JacobianBlock, Residual, ResidualData};
use ocp_core::{OcpError, Result, StateManifold};
use std::sync::Arc;

/// A residual `r(x, u)` of size `nr` evaluated from what a multibody action model computed at
/// `(x, u)` (placements, twists, CoM, contact forces: [`MultibodyPoint`]). Same contract as
/// [`Residual`]: `calc_diff` right after `calc` at the same point (and after the model's own
/// `calc_diff`, so the point holds derivatives), no allocation.
///
/// Every [`Residual`] (state, control, linear) is a `MultibodyResidual` that ignores the point.
pub trait MultibodyResidual: Send + Sync {
    /// The state manifold of `x`.
    fn state(&self) -> &Arc<dyn StateManifold>;
    /// Size of the residual.
    fn nr(&self) -> usize;
    /// Number of controls.
    fn nu(&self) -> usize;
    /// What the model must compute for this residual (placements are always there).
    fn requirements(&self) -> Requirements {
        Requirements::default()
    }
    /// The structure of `[Rx, Ru]` at every point (see [`Residual::jacobian_blocks`]).
    fn jacobian_blocks(&self) -> [JacobianBlock; 2] {
        [JacobianBlock::General, JacobianBlock::General]
    }
    /// Buffers for this residual.
    fn create_data(&self) -> ResidualData {
        ResidualData::new(self.nr(), self.state().ndx(), self.nu())
    }
    /// `data.r = r(x, u)`.
    fn calc(&self, data: &mut ResidualData, point: &MultibodyPoint, x: &[f64], u: &[f64]);
    /// `data.rx = ∂r/∂x`, `data.ru = ∂r/∂u`.
    fn calc_diff(&self, data: &mut ResidualData, point: &MultibodyPoint, x: &[f64], u: &[f64]);
}

impl<R: Residual> MultibodyResidual for R {
    fn state(&self) -> &Arc<dyn StateManifold> {
        Residual::state(self)
    }
    fn nr(&self) -> usize {
        Residual::nr(self)
    }
    fn nu(&self) -> usize {
        Residual::nu(self)
    }
    fn jacobian_blocks(&self) -> [JacobianBlock; 2] {
        Residual::jacobian_blocks(self)
    }
    fn create_data(&self) -> ResidualData {
        Residual::create_data(self)
    }
    fn calc(&self, data: &mut ResidualData, _point: &MultibodyPoint, x: &[f64], u: &[f64]) {
        Residual::calc(self, data, x, u)
    }
    fn calc_diff(&self, data: &mut ResidualData, _point: &MultibodyPoint, x: &[f64], u: &[f64]) {
        Residual::calc_diff(self, data, x, u)
    }
}

/// The shared fields of the frame residuals: the state, its model, a frame index and `nu`.
#[derive(Clone, Debug)]
pub(crate) struct FrameTarget {
    pub state: Arc<dyn StateManifold>,
    pub model: Arc<Model>,
    pub frame: usize,
    pub nu: usize,
}

impl FrameTarget {
    /// Validates `frame` against the state's model.
    pub fn new(state: &Arc<MultibodyState>, frame: usize, nu: usize) -> Result<Self> {
        let model = state.model().clone();
        if frame >= model.frames.len() {
            return Err(OcpError::InvalidArgument(format!(
                "frame index {frame} is out of range: model `{}` has {} frames",
                model.name,
                model.frames.len()
            )));
        }
        let s: Arc<dyn StateManifold> = state.clone();
        Ok(Self { state: s, model, frame, nu })
    }
}
