//! The cost terms of the whole-body gait nodes, with the weights of Crocoddyl's quadruped gait
//! builder (`crocoddyl/utils/quadruped.py`, 3.2.1).
//!
//! | node | term | residual | activation | weight |
//! |---|---|---|---|---|
//! | contact | `comTrack` | CoM − target | `½‖r‖²` | 1e6 |
//! | contact | `<foot>_frictionCone` per stance foot | `A λ` (μ = 0.7, 4 facets) | barrier `A λ ≤ 0`, `λ_z ≥ 0` | 10 |
//! | contact | `<foot>_footTrack` per swing foot | foot − target | `½‖r‖²` | 1e6 |
//! | contact | `stateReg` | `x ⊖ x₀` | `½ Σ wᵢ² rᵢ²`, `w = (0₃, 500₃, 0.01₁₂, 10₆, 1₁₂)` | 10 |
//! | contact | `ctrlReg` | `u` | `½‖r‖²` | 0.1 |
//! | contact | `stateBounds` | `x ⊖ x_neutral` | barrier, joints ±10 rad, velocities ±1000 rad/s | 1e3 |
//! | impulse | `<foot>_footTrack` per landing foot | foot − target | `½‖r‖²` | 1e7 |
//! | impulse | `stateReg` | `x ⊖ x₀` | `½ Σ wᵢ² rᵢ²`, `w = (1₆, 10₃₀)` | 10 |
//!
//! The state bounds are those of example-robot-data's Solo-12 model (its URDF's ±10 rad and
//! 1000 rad/s placeholders), kept so the problem is Crocoddyl's; they are never reached.

use nalgebra::{DVector, Matrix3, Vector3};
use ocp_core::{Result, StateManifold};
use ocp_models::multibody::{neutral, ContactSet, MultibodyState};
use ocp_models::multibody_ocp::{
    ComPositionResidual, FrameTranslationResidual, FrictionCone, FrictionConeResidual, MultibodyCosts,
};
use ocp_models::{
    Activation, ControlResidual, QuadraticActivation, QuadraticBarrierActivation, StateResidual,
    WeightedQuadraticActivation,
};
use std::sync::Arc;

/// Friction coefficient of the cones.
pub const FRICTION: f64 = 0.7;

/// The pieces every node shares, built once.
pub(crate) struct NodeCosts {
    state: Arc<MultibodyState>,
    x0: DVector<f64>,
    contact_weights: Arc<WeightedQuadraticActivation>,
    impulse_weights: Arc<WeightedQuadraticActivation>,
    bounds: Arc<QuadraticBarrierActivation>,
    cone: FrictionCone,
    cone_bounds: Arc<QuadraticBarrierActivation>,
}

fn squared(blocks: &[(usize, f64)]) -> DVector<f64> {
    DVector::from_iterator(
        blocks.iter().map(|b| b.0).sum(),
        blocks.iter().flat_map(|&(n, w)| std::iter::repeat_n(w * w, n)),
    )
}

impl NodeCosts {
    /// Crocoddyl's weights for a model with a free-flyer root and `nv − 6` joints, regularising
    /// towards `x0`.
    pub fn crocoddyl(state: &Arc<MultibodyState>, x0: DVector<f64>) -> Self {
        let nj = state.model().nv - 6;
        let contact_weights = squared(&[(3, 0.0), (3, 500.0), (nj, 0.01), (6, 10.0), (nj, 1.0)]);
        let impulse_weights = squared(&[(6, 1.0), (nj, 10.0), (6 + nj, 10.0)]);
        let big = f64::INFINITY;
        let lb = DVector::from_iterator(
            2 * (6 + nj),
            [(6, -big), (nj, -10.0), (6, -big), (nj, -1000.0)].iter().flat_map(|&(n, v)| std::iter::repeat_n(v, n)),
        );
        let cone = FrictionCone::new(Matrix3::identity(), FRICTION, 4, false, 0.0, f64::INFINITY)
            .unwrap_or_else(|e| unreachable!("constant cone parameters: {e}"));
        let weighted = |w| Arc::new(WeightedQuadraticActivation::new(w).unwrap_or_else(|e| unreachable!("{e}")));
        let barrier = |lb: DVector<f64>, ub: DVector<f64>| {
            Arc::new(QuadraticBarrierActivation::new(lb, ub).unwrap_or_else(|e| unreachable!("{e}")))
        };
        Self {
            state: state.clone(),
            x0,
            contact_weights: weighted(contact_weights),
            impulse_weights: weighted(impulse_weights),
            bounds: barrier(lb.clone(), -lb),
            cone_bounds: barrier(cone.lb.clone(), cone.ub.clone()),
            cone,
        }
    }

    fn dyn_state(&self) -> Arc<dyn StateManifold> {
        self.state.clone()
    }
}

fn quad(n: usize) -> Arc<dyn Activation> {
    Arc::new(QuadraticActivation::new(n))
}

/// The costs of a contact node: friction cones on `contacts`, the CoM target, swing-foot targets
/// `(frame, position)`, and the regularisations.
pub(crate) fn contact_node_costs(
    c: &NodeCosts,
    contacts: &ContactSet,
    nu: usize,
    com: Option<Vector3<f64>>,
    swing: &[(usize, Vector3<f64>)],
) -> Result<MultibodyCosts> {
    let s = c.dyn_state();
    let mut costs = MultibodyCosts::new(s.clone(), nu);
    if let Some(target) = com {
        costs.add("comTrack", Arc::new(ComPositionResidual::new(&c.state, target, nu)?), quad(3), 1e6)?;
    }
    for contact in contacts.contacts() {
        let name = contact.name.trim_end_matches("_contact");
        let r = FrictionConeResidual::new(&c.state, contacts, &contact.name, c.cone.clone(), nu)?;
        costs.add(&format!("{name}_frictionCone"), Arc::new(r), c.cone_bounds.clone(), 10.0)?;
    }
    for &(frame, target) in swing {
        let name = &c.state.model().frames[frame].name;
        let r = FrameTranslationResidual::new(&c.state, frame, target, nu)?;
        costs.add(&format!("{name}_footTrack"), Arc::new(r), quad(3), 1e6)?;
    }
    let reg = StateResidual::new(s.clone(), c.x0.clone(), nu)?;
    costs.add("stateReg", Arc::new(reg), c.contact_weights.clone(), 10.0)?;
    costs.add("ctrlReg", Arc::new(ControlResidual::new(s.clone(), DVector::zeros(nu))?), quad(nu), 0.1)?;
    let model = c.state.model();
    let mut x_neutral = DVector::zeros(model.nq + model.nv);
    x_neutral.as_mut_slice()[..model.nq].copy_from_slice(&neutral(model));
    costs.add("stateBounds", Arc::new(StateResidual::new(s, x_neutral, nu)?), c.bounds.clone(), 1e3)?;
    Ok(costs)
}

/// The costs of an impulse node: landing-foot targets and the state regularisation.
pub(crate) fn impulse_node_costs(c: &NodeCosts, targets: &[(usize, Vector3<f64>)]) -> Result<MultibodyCosts> {
    let s = c.dyn_state();
    let mut costs = MultibodyCosts::new(s.clone(), 0);
    for &(frame, target) in targets {
        let name = &c.state.model().frames[frame].name;
        let r = FrameTranslationResidual::new(&c.state, frame, target, 0)?;
        costs.add(&format!("{name}_footTrack"), Arc::new(r), quad(3), 1e7)?;
    }
    let reg = StateResidual::new(s, c.x0.clone(), 0)?;
    costs.add("stateReg", Arc::new(reg), c.impulse_weights.clone(), 10.0)?;
    Ok(costs)
}
