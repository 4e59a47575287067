//! The centre-of-mass position residual (Crocoddyl's `ResidualModelCoMPosition`).

use super::point::{MultibodyPoint, Requirements};
use super::residual::MultibodyResidual;
use crate::multibody::MultibodyState;
use crate::residual::{JacobianBlock, ResidualData};
use nalgebra::Vector3;
use ocp_core::{Result, StateManifold};
use std::sync::Arc;

/// `r = c(q) − c_ref` (3, world), with `Rx = [J_c, 0]` (the CoM Jacobian) and `Ru = 0`.
#[derive(Clone, Debug)]
pub struct ComPositionResidual {
    state: Arc<dyn StateManifold>,
    nv: usize,
    reference: Vector3<f64>,
    nu: usize,
}

impl ComPositionResidual {
    /// Tracks `reference` with the CoM of `state`'s model.
    pub fn new(state: &Arc<MultibodyState>, reference: Vector3<f64>, nu: usize) -> Result<Self> {
        let nv = state.model().nv;
        let state: Arc<dyn StateManifold> = state.clone();
        Ok(Self { state, nv, reference, nu })
    }
    /// Changes the reference.
    pub fn set_reference(&mut self, reference: Vector3<f64>) {
        self.reference = reference;
    }
}

impl MultibodyResidual for ComPositionResidual {
    fn state(&self) -> &Arc<dyn StateManifold> {
        &self.state
    }
    fn nr(&self) -> usize {
        3
    }
    fn nu(&self) -> usize {
        self.nu
    }
    fn requirements(&self) -> Requirements {
        Requirements { velocities: false, com: true }
    }
    fn jacobian_blocks(&self) -> [JacobianBlock; 2] {
        [JacobianBlock::General, JacobianBlock::Zero]
    }
    fn calc(&self, data: &mut ResidualData, point: &MultibodyPoint, _x: &[f64], _u: &[f64]) {
        let e = point.com - self.reference;
        data.r.as_mut_slice().copy_from_slice(e.as_slice());
    }
    fn calc_diff(&self, data: &mut ResidualData, point: &MultibodyPoint, _x: &[f64], _u: &[f64]) {
        data.rx.view_mut((0, 0), (3, self.nv)).copy_from(&point.com_jacobian);
        data.rx.view_mut((0, self.nv), (3, self.nv)).fill(0.0);
    }
}
