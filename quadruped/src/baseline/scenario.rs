//! The open-loop scenario on which the QP and the DDP are compared (paper §IX-A).

use super::error::QpError;
use crate::mpc::{targets_from_plan, MpcInput};
use crate::planning::{
    BaseVelocity, FootstepInput, FootstepParams, FootstepPlanner, Gait, ReferenceParams, ReferenceTrajectory,
};
use nalgebra::Vector3;

/// The paper's gait period `T` (s) of §IX-A.
pub const PAPER_PERIOD: f64 = 0.32;
/// The paper's node duration `Δt` (s).
pub const PAPER_DT: f64 = 0.02;
/// The paper's number of force nodes (`0.32 s / 0.02 s`).
pub const PAPER_NODES: usize = 16;

/// One MPC cycle's data: a gait, the robot at the reference height moving at the commanded velocity
/// with its feet under the shoulders `(±0.1946, ±0.15005)`, the reference trajectory of the command
/// ([`ReferenceTrajectory`], original integration) and the per-node footholds of the footstep
/// heuristic ([`FootstepPlanner`] with its defaults, [`targets_from_plan`]): stance feet stay where
/// they are, swing feet land on the heuristic targets.
#[derive(Debug, Clone)]
pub struct BaselineScenario {
    /// The commanded base velocity.
    pub command: BaseVelocity,
    /// Contact timeline from node 0.
    pub gait: Gait,
    /// Current state `x̂ = [0, 0, z_ref, 0, 0, 0, vx, vy, 0, 0, 0, 0]`.
    pub state: [f64; 12],
    /// Current foot positions (xy).
    pub feet: [[f64; 2]; 4],
    /// Reference states `x*_0 … x*_n`.
    pub references: Vec<[f64; 12]>,
    /// Footholds of every foot at every node `0 … n`.
    pub targets: Vec<[[f64; 2]; 4]>,
}

impl BaselineScenario {
    /// The scenario for `gait`, `command` and `nodes` nodes of `dt = gait.dt()`.
    ///
    /// # Errors
    /// [`QpError::Reference`] / [`QpError::Footstep`] for a non-finite command or `nodes = 0`.
    pub fn new(gait: Gait, command: BaseVelocity, nodes: usize) -> Result<Self, QpError> {
        let rp = ReferenceParams { dt: gait.dt(), ..ReferenceParams::default() };
        let feet = [[0.1946, 0.15005], [0.1946, -0.15005], [-0.1946, 0.15005], [-0.1946, -0.15005]];
        let mut state = [0.0; 12];
        state[2] = rp.height;
        state[6] = command.vx;
        state[7] = command.vy;
        let mut refs = ReferenceTrajectory::new(nodes, rp)?;
        refs.update(&state, command)?;
        let planner = FootstepPlanner::new(FootstepParams::default())?;
        let plan = planner.plan(
            &gait,
            &FootstepInput {
                feet: feet.map(|f| Vector3::new(f[0], f[1], 0.0)),
                velocity: Vector3::new(state[6], state[7], state[8]),
                velocity_ref: Vector3::new(command.vx, command.vy, 0.0),
                angular_velocity_ref: Vector3::new(0.0, 0.0, command.wz),
                com_height: state[2],
            },
        )?;
        let targets = targets_from_plan(&plan, nodes, &feet);
        Ok(Self { command, gait, state, feet, references: refs.states().to_vec(), targets })
    }

    /// The paper's §IX-A scenario: trot `T = 0.32 s`, 16 nodes of 0.02 s, command `(vx, 0, 0)`.
    ///
    /// # Errors
    /// As [`BaselineScenario::new`] (a non-finite `vx`).
    pub fn paper(vx: f64) -> Result<Self, QpError> {
        Self::new(Gait::trot(PAPER_PERIOD, PAPER_DT)?, BaseVelocity::new(vx, 0.0, 0.0), PAPER_NODES)
    }

    /// The MPC input of this scenario (feet at rest).
    pub fn input(&self) -> MpcInput<'_> {
        MpcInput {
            state: self.state,
            feet: self.feet,
            foot_velocity: [[0.0; 2]; 4],
            gait: &self.gait,
            references: &self.references,
            targets: &self.targets,
        }
    }
}
