//! Open-loop scenarios of the paper's benchmarks: a robot at the reference height moving at the
//! commanded velocity, feet under the shoulders, with the gait, references and footholds
//! of the horizon.

use super::controller::MpcInput;
use crate::planning::{
    BaseVelocity, FootstepError, FootstepInput, FootstepParams, FootstepPlanner, Gait, GaitError, ReferenceError,
    ReferenceParams, ReferenceTrajectory,
};
use nalgebra::Vector3;

/// Errors building a scenario.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ScenarioError {
    /// Invalid gait.
    #[error(transparent)]
    Gait(#[from] GaitError),
    /// Invalid reference.
    #[error(transparent)]
    Reference(#[from] ReferenceError),
    /// Invalid footstep input.
    #[error(transparent)]
    Footstep(#[from] FootstepError),
}

/// Everything an [`MpcInput`] borrows.
#[derive(Debug, Clone)]
pub struct Scenario {
    /// The commanded base velocity.
    pub command: BaseVelocity,
    /// Contact timeline.
    pub gait: Gait,
    /// Reference states `0 ..= n`.
    pub references: Vec<[f64; 12]>,
    /// Foothold footholds `0 ..= n`.
    pub footholds: Vec<[[f64; 2]; 4]>,
    /// Current centroidal state.
    pub state: [f64; 12],
    /// Current foot positions.
    pub feet: [[f64; 2]; 4],
}

/// Feet under the OCP's shoulders (FL, FR, HL, HR).
pub const NOMINAL_FEET: [[f64; 2]; 4] =
    [[0.1946, 0.15005], [0.1946, -0.15005], [-0.1946, 0.15005], [-0.1946, -0.15005]];

impl Scenario {
    /// `gait` over `n` nodes of `dt`, the base at the reference height with velocity
    /// `(vx, vy)`, commanded `command`.
    pub fn new(
        gait: Gait,
        n: usize,
        dt: f64,
        velocity: [f64; 2],
        command: BaseVelocity,
    ) -> Result<Self, ScenarioError> {
        let mut state = [0.0; 12];
        state[2] = 0.2027682;
        state[6] = velocity[0];
        state[7] = velocity[1];
        let mut refs = ReferenceTrajectory::new(n, ReferenceParams { dt, ..ReferenceParams::default() })?;
        refs.update(&state, command)?;
        let planner = FootstepPlanner::new(FootstepParams::default())?;
        let input = FootstepInput {
            feet: NOMINAL_FEET.map(|f| Vector3::new(f[0], f[1], 0.0)),
            velocity: Vector3::new(velocity[0], velocity[1], 0.0),
            velocity_ref: Vector3::new(command.vx, command.vy, 0.0),
            angular_velocity_ref: Vector3::new(0.0, 0.0, command.wz),
            com_height: state[2],
        };
        let plan = planner.plan(&gait, &input)?;
        let footholds = super::footholds::footholds_from_plan(&plan, n, &NOMINAL_FEET);
        Ok(Self { command, gait, references: refs.states().to_vec(), footholds, state, feet: NOMINAL_FEET })
    }
    /// The paper's Table I setup: trot of period 0.32 s on 16 nodes of 0.02 s at `vx`.
    pub fn table_one(vx: f64) -> Result<Self, ScenarioError> {
        Self::new(Gait::trot(0.32, 0.02)?, 16, 0.02, [vx, 0.0], BaseVelocity::new(vx, 0.0, 0.0))
    }
    /// The MPC input of this scenario.
    pub fn input(&self) -> MpcInput<'_> {
        MpcInput {
            state: self.state,
            feet: self.feet,
            foot_velocity: [[0.0; 2]; 4],
            foot_acceleration: [[0.0; 2]; 4],
            gait: &self.gait,
            references: &self.references,
            footholds: &self.footholds,
        }
    }
}
