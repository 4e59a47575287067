//! Whole-body gait problems of a quadruped in the style of Crocoddyl's
//! `SimpleQuadrupedalGaitProblem` (`crocoddyl/utils/quadruped.py`, 3.2.1): contact nodes
//! (contact forward dynamics integrated by semi-implicit Euler), an impulse node at every
//! touchdown, and the same costs, weights and references, so the optimum can be compared with
//! Crocoddyl's to round-off.

use super::costs::{contact_node_costs, impulse_node_costs, NodeCosts};
use nalgebra::{DVector, Vector3};
use ocp_core::{ActionModel, ControlBounds, OcpError, Result, ShootingProblem};
use ocp_models::multibody::{
    center_of_mass, forward_kinematics, ContactKind, ContactSet, Data, Model, MultibodyState, ReferenceFrame,
    RigidContact, Se3,
};
use ocp_models::multibody_ocp::{Actuation, ContactForwardDynamics, FreeForwardDynamics, ImpulseDynamics};
use ocp_models::SemiImplicitEuler;
use std::sync::Arc;

/// The legs, in the order of the feet arrays: front left, front right, hind left, hind right.
pub const LEGS: [&str; 4] = ["FL", "FR", "HL", "HR"];

/// What one node of a gait problem is.
#[derive(Clone, Debug, PartialEq)]
pub enum GaitNode {
    /// Contact dynamics over `dt` with these legs on the ground (none: flight).
    Contact {
        /// Legs in contact (indices into [`LEGS`]).
        stance: Vec<usize>,
        /// Time step (s).
        dt: f64,
    },
    /// The impact of these legs touching down (no duration, no control).
    Impulse {
        /// Legs touching down.
        legs: Vec<usize>,
    },
}

/// A gait problem with its node list and Crocoddyl's initial guess (`x0` at every node,
/// quasi-static controls).
pub struct GaitProblem {
    /// The shooting problem (running nodes, then the terminal node).
    pub problem: ShootingProblem,
    /// The running nodes, in order, then the terminal node.
    pub nodes: Vec<GaitNode>,
    /// Quasi-static controls at `x0` for every running node (empty for impulse nodes).
    pub initial_controls: Vec<DVector<f64>>,
}

/// A trot: `support_knots` four-foot nodes, then `step_knots` nodes on one diagonal while the
/// other diagonal's feet swing `step_length` forward along a triangle of height `step_height`,
/// the impulse of their touchdown, and the same for the other diagonal; the first step is half
/// as long (Crocoddyl's `createTrottingProblem` on a fresh builder).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TrotParams {
    /// Step length (m).
    pub step_length: f64,
    /// Swing apex height (m).
    pub step_height: f64,
    /// Time step (s).
    pub dt: f64,
    /// Knots per swing.
    pub step_knots: usize,
    /// Four-foot knots before each swing.
    pub support_knots: usize,
}

impl Default for TrotParams {
    /// Crocoddyl's `quadrupedal_gaits_fwddyn.py`: 0.15 m, 0.1 m, 0.01 s, 25 and 2 knots.
    fn default() -> Self {
        Self { step_length: 0.15, step_height: 0.1, dt: 0.01, step_knots: 25, support_knots: 2 }
    }
}

/// A jump: `ground_knots` four-foot nodes, `flying_knots` flight nodes rising towards the CoM
/// apex, `flying_knots` more falling, the four-foot landing impulse, and `ground_knots − 1` landed
/// nodes (Crocoddyl's `createJumpingProblem`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JumpParams {
    /// CoM rise above the start at the apex (m).
    pub jump_height: f64,
    /// Displacement of the feet (m, world).
    pub jump_length: Vector3<f64>,
    /// Time step (s).
    pub dt: f64,
    /// Four-foot knots before take-off (and, less one, after landing).
    pub ground_knots: usize,
    /// Flight knots up (and as many down).
    pub flying_knots: usize,
}

impl Default for JumpParams {
    /// Crocoddyl's example: 0.15 m high, 0.3 m sideways (+y), 0.01 s, 10 and 20 knots.
    fn default() -> Self {
        Self {
            jump_height: 0.15,
            jump_length: Vector3::new(0.0, 0.3, 0.0),
            dt: 0.01,
            ground_knots: 10,
            flying_knots: 20,
        }
    }
}

/// Builds gait problems for a floating-base model with four point feet.
pub struct GaitBuilder {
    model: Arc<Model>,
    state: Arc<MultibodyState>,
    feet: [usize; 4],
    x0: DVector<f64>,
    costs: NodeCosts,
    torque_limit: f64,
}

/// The contact name of foot frame `frame` (`FL_FOOT_contact`, Crocoddyl's names).
fn contact(model: &Model, frame: usize, suffix: &str, gains: (f64, f64)) -> RigidContact {
    RigidContact {
        name: format!("{}_{suffix}", model.frames[frame].name),
        frame,
        kind: ContactKind::Point,
        reference: ReferenceFrame::LocalWorldAligned,
        gains,
        target: Se3::identity(),
    }
}

fn invalid(what: &str) -> impl Fn(ocp_models::multibody::MultibodyError) -> OcpError + '_ {
    move |e| OcpError::InvalidArgument(format!("{what}: {e}"))
}

impl GaitBuilder {
    /// A builder for `model` with the foot frames `feet` (in [`LEGS`] order), the default state
    /// `x0` (the regularisation reference and the start), and torque bounds `±torque_limit`
    /// (used by the box solvers).
    pub fn new(model: Arc<Model>, feet: [&str; 4], x0: DVector<f64>, torque_limit: f64) -> Result<Self> {
        let mut ids = [0; 4];
        for (id, name) in ids.iter_mut().zip(feet) {
            *id = model.frame_id(name).map_err(invalid("the gait's feet"))?;
        }
        if x0.len() != model.nq + model.nv || x0.iter().any(|v| !v.is_finite()) {
            return Err(OcpError::InvalidArgument(format!(
                "the gait's x0 must hold {} finite entries, got {}",
                model.nq + model.nv,
                x0.len()
            )));
        }
        if !(torque_limit.is_finite() && torque_limit > 0.0) {
            return Err(OcpError::InvalidArgument(format!("the torque limit must be > 0, got {torque_limit}")));
        }
        let state = Arc::new(MultibodyState::new(model.clone()));
        let costs = NodeCosts::crocoddyl(&state, x0.clone());
        Ok(Self { model, state, feet: ids, x0, costs, torque_limit })
    }

    /// The state manifold.
    pub fn state(&self) -> &Arc<MultibodyState> {
        &self.state
    }

    /// World positions of the feet and the CoM at the configuration of `x`.
    pub fn feet_and_com(&self, x: &DVector<f64>) -> Result<([Vector3<f64>; 4], Vector3<f64>)> {
        let mut data = Data::new(&self.model);
        let q = &x.as_slice()[..self.model.nq];
        forward_kinematics(&self.model, &mut data, q).map_err(invalid("the gait's kinematics"))?;
        let feet = self.feet.map(|f| data.o_m_f[f].translation);
        let com = center_of_mass(&self.model, &mut data, q).map_err(invalid("the gait's kinematics"))?;
        Ok((feet, com))
    }

    /// A contact node of `dt` with `stance` legs, an optional CoM target and swing-foot targets
    /// (flight when `stance` is empty), and its quasi-static controls at `x0`.
    fn contact_node(
        &self,
        dt: f64,
        stance: &[usize],
        com: Option<Vector3<f64>>,
        swing: &[(usize, Vector3<f64>)],
    ) -> Result<(Arc<dyn ActionModel>, DVector<f64>)> {
        let list = stance.iter().map(|&l| contact(&self.model, self.feet[l], "contact", (0.0, 50.0))).collect();
        let set = ContactSet::new(&self.model, list).map_err(invalid("the gait's contacts"))?;
        let nu = Actuation::FloatingBase.nu(&self.model);
        let swing: Vec<(usize, Vector3<f64>)> = swing.iter().map(|&(l, p)| (self.feet[l], p)).collect();
        let costs = contact_node_costs(&self.costs, &set, nu, com, &swing)?;
        let bounds = ControlBounds::symmetric(nu, self.torque_limit)?;
        let (model, u0): (Arc<dyn ocp_models::DifferentialActionModel>, _) = if stance.is_empty() {
            let m = FreeForwardDynamics::new(self.state.clone(), Actuation::FloatingBase, costs)?
                .with_control_bounds(bounds)?;
            let u0 = m.quasi_static(self.x0.as_slice())?;
            (Arc::new(m), u0)
        } else {
            let m = ContactForwardDynamics::new(self.state.clone(), Actuation::FloatingBase, set, costs)?
                .with_control_bounds(bounds)?;
            let u0 = m.quasi_static(self.x0.as_slice())?;
            (Arc::new(m), u0)
        };
        Ok((Arc::new(SemiImplicitEuler::new(model, dt)?), u0))
    }

    /// The touchdown impulse of `legs` with their foot targets.
    fn impulse_node(&self, legs: &[usize], targets: &[(usize, Vector3<f64>)]) -> Result<Arc<dyn ActionModel>> {
        let list = legs.iter().map(|&l| contact(&self.model, self.feet[l], "impulse", (0.0, 0.0))).collect();
        let mut set = ContactSet::new(&self.model, list).map_err(invalid("the gait's impulses"))?;
        set.damping = 1e-12;
        let targets: Vec<(usize, Vector3<f64>)> = targets.iter().map(|&(l, p)| (self.feet[l], p)).collect();
        let costs = impulse_node_costs(&self.costs, &targets)?;
        Ok(Arc::new(ImpulseDynamics::new(self.state.clone(), set, 0.0, costs)?))
    }

    /// One swing of `swing` legs on the `stance` legs (Crocoddyl's `createFootstepModels`): knot
    /// `k` moves the swing feet by `(L(k+1)/K, 0, z_k)` (`z_k` rising linearly to `h` at `K/2`,
    /// then falling) and the CoM target by the stance share of it, then the touchdown impulse at
    /// the last knot's targets. Advances `com` and the swing feet by the step.
    #[allow(clippy::too_many_arguments)]
    fn footstep(
        &self,
        nodes: &mut Nodes,
        com: &mut Vector3<f64>,
        feet: &mut [Vector3<f64>; 4],
        (length, height, dt, knots): (f64, f64, f64, usize),
        stance: &[usize],
        swing: &[usize],
    ) -> Result<()> {
        let share = swing.len() as f64 / 4.0;
        let half = knots as f64 / 2.0;
        let mut targets = Vec::new();
        for k in 0..knots {
            let kf = k as f64;
            let dx = length * (kf + 1.0) / knots as f64;
            let dz = if kf < half {
                height * kf / half
            } else if kf == half {
                height
            } else {
                height * (1.0 - (kf - half) / half)
            };
            targets = swing.iter().map(|&l| (l, feet[l] + Vector3::new(dx, 0.0, dz))).collect();
            let com_k = Vector3::new(dx * share, 0.0, 0.0) + *com;
            nodes.push_contact(self.contact_node(dt, stance, Some(com_k), &targets)?, stance, dt);
        }
        nodes.push_impulse(self.impulse_node(swing, &targets)?, swing);
        *com += Vector3::new(length * share, 0.0, 0.0);
        for &l in swing {
            feet[l] += Vector3::new(length, 0.0, 0.0);
        }
        Ok(())
    }

    /// The trot of [`TrotParams`] from `x0` (the builder's default state).
    pub fn trot(&self, p: TrotParams) -> Result<GaitProblem> {
        check_step("trot", p.dt, p.step_knots)?;
        let (mut feet, com0) = self.feet_and_com(&self.x0)?;
        let mut com = (feet[1] + feet[3] + feet[0] + feet[2]) / 4.0;
        com.z = com0.z;
        let all = [0, 1, 2, 3];
        let mut nodes = Nodes::default();
        let steps = [(0.5 * p.step_length, [0, 3], [1, 2]), (p.step_length, [1, 2], [0, 3])];
        for (length, stance, swing) in steps {
            for _ in 0..p.support_knots {
                nodes.push_contact(self.contact_node(p.dt, &all, None, &[])?, &all, p.dt);
            }
            let step = (length, p.step_height, p.dt, p.step_knots);
            self.footstep(&mut nodes, &mut com, &mut feet, step, &stance, &swing)?;
        }
        let terminal = self.contact_node(p.dt, &all, None, &[])?.0;
        nodes.finish(self.x0.clone(), terminal, GaitNode::Contact { stance: all.to_vec(), dt: p.dt })
    }

    /// The jump of [`JumpParams`] from `x0` (the builder's default state).
    pub fn jump(&self, p: JumpParams) -> Result<GaitProblem> {
        check_step("jump", p.dt, p.flying_knots)?;
        if p.ground_knots < 2 {
            return Err(OcpError::InvalidArgument(format!("a jump needs ≥ 2 ground knots, got {}", p.ground_knots)));
        }
        let (mut feet, com0) = self.feet_and_com(&self.x0)?;
        let df = p.jump_length.z - feet[1].z;
        for f in &mut feet {
            f.z = 0.0;
        }
        let mut com = (feet[1] + feet[3] + feet[0] + feet[2]) / 4.0;
        com.z = com0.z;
        let (all, none) = ([0, 1, 2, 3], []);
        let mut nodes = Nodes::default();
        for _ in 0..p.ground_knots {
            nodes.push_contact(self.contact_node(p.dt, &all, None, &[])?, &all, p.dt);
        }
        let apex = Vector3::new(p.jump_length.x / 2.0, p.jump_length.y / 2.0, p.jump_length.z / 2.0 + p.jump_height);
        for k in 0..p.flying_knots {
            let target = apex * (k as f64 + 1.0) / p.flying_knots as f64 + com;
            nodes.push_contact(self.contact_node(p.dt, &none, Some(target), &[])?, &none, p.dt);
        }
        for _ in 0..p.flying_knots {
            nodes.push_contact(self.contact_node(p.dt, &none, None, &[])?, &none, p.dt);
        }
        let shift = Vector3::new(p.jump_length.x, p.jump_length.y, 0.0);
        let targets: Vec<(usize, Vector3<f64>)> = all.iter().map(|&l| (l, feet[l] + shift)).collect();
        nodes.push_impulse(self.impulse_node(&all, &targets)?, &all);
        let landed = com + Vector3::new(p.jump_length.x, p.jump_length.y, df);
        for _ in 0..p.ground_knots - 1 {
            nodes.push_contact(self.contact_node(p.dt, &all, Some(landed), &[])?, &all, p.dt);
        }
        let terminal = self.contact_node(p.dt, &all, Some(landed), &[])?.0;
        nodes.finish(self.x0.clone(), terminal, GaitNode::Contact { stance: all.to_vec(), dt: p.dt })
    }
}

fn check_step(gait: &str, dt: f64, knots: usize) -> Result<()> {
    if !(dt.is_finite() && dt > 0.0) || knots == 0 {
        return Err(OcpError::InvalidArgument(format!(
            "a {gait} needs dt > 0 and at least one knot per phase, got dt = {dt}, {knots} knots"
        )));
    }
    Ok(())
}

/// The running nodes collected so far.
#[derive(Default)]
struct Nodes {
    models: Vec<Arc<dyn ActionModel>>,
    nodes: Vec<GaitNode>,
    controls: Vec<DVector<f64>>,
}

impl Nodes {
    fn push_contact(&mut self, (model, u0): (Arc<dyn ActionModel>, DVector<f64>), stance: &[usize], dt: f64) {
        self.models.push(model);
        self.nodes.push(GaitNode::Contact { stance: stance.to_vec(), dt });
        self.controls.push(u0);
    }
    fn push_impulse(&mut self, model: Arc<dyn ActionModel>, legs: &[usize]) {
        self.models.push(model);
        self.nodes.push(GaitNode::Impulse { legs: legs.to_vec() });
        self.controls.push(DVector::zeros(0));
    }
    fn finish(mut self, x0: DVector<f64>, terminal: Arc<dyn ActionModel>, last: GaitNode) -> Result<GaitProblem> {
        self.nodes.push(last);
        let problem = ShootingProblem::new(x0, self.models, terminal)?;
        Ok(GaitProblem { problem, nodes: self.nodes, initial_controls: self.controls })
    }
}
