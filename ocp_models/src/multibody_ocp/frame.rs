//! Frame residuals: placement, translation and velocity of a frame against a reference
//! (Crocoddyl's `ResidualModelFramePlacement`, `…FrameTranslation`, `…FrameVelocity`).

use super::point::{MultibodyPoint, Requirements};
use super::residual::{FrameTarget, MultibodyResidual};
use crate::multibody::{
    frame_jacobian_into, frame_velocity, frame_velocity_derivatives, jlog6, log6, Motion, MultibodyState,
    ReferenceFrame, Se3,
};
use crate::residual::{JacobianBlock, ResidualData};
use nalgebra::{DMatrix, Vector3};
use ocp_core::{workspace, Result, StateManifold};
use std::sync::Arc;

/// Per-residual scratch: a 6 × nv frame Jacobian and one more 6 × nv block.
struct FrameScratch {
    jac: DMatrix<f64>,
    other: DMatrix<f64>,
}

fn data_with_scratch(nr: usize, state: &Arc<dyn StateManifold>, nu: usize) -> ResidualData {
    let nv = state.ndx() / 2;
    let mut d = ResidualData::new(nr, state.ndx(), nu);
    d.workspace = Some(Box::new(FrameScratch { jac: DMatrix::zeros(6, nv), other: DMatrix::zeros(6, nv) }));
    d
}

/// The accessors every frame residual shares: the state, `nr` rows, the target's control count,
/// a general state Jacobian and a zero control Jacobian, data with a frame scratch.
macro_rules! frame_target_accessors {
    ($nr:expr) => {
        fn state(&self) -> &Arc<dyn StateManifold> {
            &self.target.state
        }
        fn nr(&self) -> usize {
            $nr
        }
        fn nu(&self) -> usize {
            self.target.nu
        }
        fn jacobian_blocks(&self) -> [JacobianBlock; 2] {
            [JacobianBlock::General, JacobianBlock::Zero]
        }
        fn create_data(&self) -> ResidualData {
            data_with_scratch($nr, &self.target.state, self.target.nu)
        }
    };
}

/// `r = log6(M_ref⁻¹ · oM_f)` (6), the placement error of frame `f` in its own axes, with
/// `Rx = [Jlog6(M_ref⁻¹ oM_f) · J_f,local, 0]` and `Ru = 0`.
#[derive(Clone, Debug)]
pub struct FramePlacementResidual {
    target: FrameTarget,
    reference: Se3,
}

impl FramePlacementResidual {
    /// Tracks `reference` with frame `frame` of `state`'s model.
    pub fn new(state: &Arc<MultibodyState>, frame: usize, reference: Se3, nu: usize) -> Result<Self> {
        Ok(Self { target: FrameTarget::new(state, frame, nu)?, reference })
    }
    /// Changes the reference placement.
    pub fn set_reference(&mut self, reference: Se3) {
        self.reference = reference;
    }
}

impl MultibodyResidual for FramePlacementResidual {
    frame_target_accessors!(6);
    fn calc(&self, data: &mut ResidualData, point: &MultibodyPoint, _x: &[f64], _u: &[f64]) {
        let err = self.reference.inv_compose(&point.data.o_m_f[self.target.frame]);
        data.r.as_mut_slice().copy_from_slice(log6(&err).to_vector6().as_slice());
    }
    fn calc_diff(&self, data: &mut ResidualData, point: &MultibodyPoint, _x: &[f64], _u: &[f64]) {
        let model = &*self.target.model;
        let s = workspace::<FrameScratch>(&mut data.workspace);
        let f = self.target.frame;
        // The frame was validated at construction and the scratch is 6 × nv: cannot fail.
        let _ = frame_jacobian_into(model, &point.data, f, ReferenceFrame::Local, &mut s.jac);
        let jl = jlog6(&self.reference.inv_compose(&point.data.o_m_f[f]));
        let nv = model.nv;
        for c in 0..nv {
            let col = jl * nalgebra::Vector6::from_column_slice(&s.jac.as_slice()[6 * c..6 * c + 6]);
            data.rx.view_mut((0, c), (6, 1)).copy_from(&col);
        }
        data.rx.view_mut((0, nv), (6, nv)).fill(0.0);
    }
}

/// `r = p_f − p_ref` (3), the world position error of frame `f`'s origin, with
/// `Rx = [R_f · J_f,local,lin, 0]` (the world-aligned linear Jacobian) and `Ru = 0`.
#[derive(Clone, Debug)]
pub struct FrameTranslationResidual {
    target: FrameTarget,
    reference: Vector3<f64>,
}

impl FrameTranslationResidual {
    /// Tracks `reference` (world) with the origin of frame `frame`.
    pub fn new(state: &Arc<MultibodyState>, frame: usize, reference: Vector3<f64>, nu: usize) -> Result<Self> {
        Ok(Self { target: FrameTarget::new(state, frame, nu)?, reference })
    }
    /// Changes the reference position.
    pub fn set_reference(&mut self, reference: Vector3<f64>) {
        self.reference = reference;
    }
}

impl MultibodyResidual for FrameTranslationResidual {
    frame_target_accessors!(3);
    fn calc(&self, data: &mut ResidualData, point: &MultibodyPoint, _x: &[f64], _u: &[f64]) {
        let p = point.data.o_m_f[self.target.frame].translation - self.reference;
        data.r.as_mut_slice().copy_from_slice(p.as_slice());
    }
    fn calc_diff(&self, data: &mut ResidualData, point: &MultibodyPoint, _x: &[f64], _u: &[f64]) {
        let model = &*self.target.model;
        let s = workspace::<FrameScratch>(&mut data.workspace);
        let _ =
            frame_jacobian_into(model, &point.data, self.target.frame, ReferenceFrame::LocalWorldAligned, &mut s.jac);
        let nv = model.nv;
        data.rx.view_mut((0, 0), (3, nv)).copy_from(&s.jac.rows(0, 3));
        data.rx.view_mut((0, nv), (3, nv)).fill(0.0);
    }
}

/// `r = v_f − v_ref` (6), the twist of frame `f` in `axes` (local or world-aligned) against a
/// reference twist, with `Rx = [∂v_f/∂q, ∂v_f/∂v]` and `Ru = 0`.
#[derive(Clone, Debug)]
pub struct FrameVelocityResidual {
    target: FrameTarget,
    reference: Motion,
    axes: ReferenceFrame,
}

impl FrameVelocityResidual {
    /// Tracks the twist `reference` (in `axes`) with frame `frame`.
    pub fn new(
        state: &Arc<MultibodyState>,
        frame: usize,
        reference: Motion,
        axes: ReferenceFrame,
        nu: usize,
    ) -> Result<Self> {
        Ok(Self { target: FrameTarget::new(state, frame, nu)?, reference, axes })
    }
}

impl MultibodyResidual for FrameVelocityResidual {
    frame_target_accessors!(6);
    fn requirements(&self) -> Requirements {
        Requirements { velocities: true, com: false }
    }
    fn calc(&self, data: &mut ResidualData, point: &MultibodyPoint, _x: &[f64], _u: &[f64]) {
        let model = &*self.target.model;
        let v = frame_velocity(model, &point.data, self.target.frame, self.axes).unwrap_or(Motion::zero());
        let e = (v.to_vector6()) - self.reference.to_vector6();
        data.r.as_mut_slice().copy_from_slice(e.as_slice());
    }
    fn calc_diff(&self, data: &mut ResidualData, point: &MultibodyPoint, _x: &[f64], _u: &[f64]) {
        let model = &*self.target.model;
        let s = workspace::<FrameScratch>(&mut data.workspace);
        let _ = frame_velocity_derivatives(model, &point.data, self.target.frame, self.axes, &mut s.jac, &mut s.other);
        let nv = model.nv;
        data.rx.view_mut((0, 0), (6, nv)).copy_from(&s.jac);
        data.rx.view_mut((0, nv), (6, nv)).copy_from(&s.other);
    }
}
