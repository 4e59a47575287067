//! Joint limits as a cost: the state residual against the neutral state with a quadratic
//! barrier on the model's position and velocity limits (Crocoddyl's quadruped examples'
//! `stateBounds` cost).

use crate::activation::QuadraticBarrierActivation;
use crate::multibody::{neutral, MultibodyState};
use crate::residual::StateResidual;
use nalgebra::DVector;
use ocp_core::{Result, StateManifold};
use std::sync::Arc;

/// The residual `r = x ⊖ x₀` (`x₀ = (neutral q, 0)`, so joint rows are `q_j − q₀_j` and velocity
/// rows `v`) and the barrier bounds `lb ≤ r ≤ ub` from the model's limits: the root's six rows
/// unbounded, joint rows `[lower − q₀, upper − q₀]`, velocity rows `[−v_max, v_max]` (infinite
/// limits leave a side free). Put them in a cost as `activation(residual)`.
pub fn joint_limits(state: &Arc<MultibodyState>, nu: usize) -> Result<(StateResidual, QuadraticBarrierActivation)> {
    let model = state.model();
    let nv = model.nv;
    let q0 = neutral(model);
    let mut x0 = DVector::zeros(model.nq + nv);
    x0.as_mut_slice()[..model.nq].copy_from_slice(&q0);
    let (mut lb, mut ub) =
        (DVector::from_element(2 * nv, f64::NEG_INFINITY), DVector::from_element(2 * nv, f64::INFINITY));
    for body in &model.bodies {
        if body.joint.nv() != 1 {
            continue;
        }
        let (iq, iv) = (body.idx_q, body.idx_v);
        let l = &body.limits;
        lb[iv] = l.lower - q0[iq];
        ub[iv] = l.upper - q0[iq];
        lb[nv + iv] = -l.velocity;
        ub[nv + iv] = l.velocity;
    }
    let s: Arc<dyn StateManifold> = state.clone();
    Ok((StateResidual::new(s, x0, nu)?, QuadraticBarrierActivation::new(lb, ub)?))
}
