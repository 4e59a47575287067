//! Planning components of the Solo-12 MPC: the gait scheduler, the footstep heuristic and the
//! reference trajectory (the "gait scheduler" block of the paper's Fig. 2).
//!
//! All quantities are expressed in the local frame L of the original code: origin at the base xy,
//! z = 0 on the ground, rotated by the base yaw only. Feet are ordered FL, FR, HL, HR ([`Foot`]).
//!
//! - [`Phase`], [`Foot`]: one row of a contact timeline (a number of nodes and the stance flags).
//! - [`Gait`]: the periodic contact timeline stored as a fixed-capacity ring of phases, the standard
//!   gaits, [`Gait::roll`] by one MPC node, and the contact queries (flags at node k, touchdown and
//!   lift-off events, time to the next touchdown/lift-off, swing/stance durations, phase iterator).
//! - [`yaw_rate_displacement`]: the closed-form displacement of a constant body-frame velocity under
//!   a constant yaw rate (shared by the footstep planner and the reference trajectory).
//! - [`FootstepPlanner`]: the Raibert-type heuristic of paper ref. \[1\] (facts §3) for the current
//!   and future phases of the horizon, written into a fixed-capacity [`FootholdPlan`].
//! - [`VelocityCommand`]: the commanded base velocity (vx, vy, ωz) with the ramp of the original
//!   simulations.
//! - [`ReferenceTrajectory`]: the 12-dimensional centroidal reference states of the horizon built
//!   from a commanded velocity (the original `getRefStates`).
//!
//! Nothing here allocates after construction: [`Gait::roll`], the gait queries, the footstep planner
//! and the reference update write into storage sized once. No function panics on user input; invalid
//! definitions are reported with [`GaitError`], [`FootstepError`] and [`ReferenceError`].

mod displacement;
mod error;
mod foothold_plan;
mod footstep;
mod gait;
mod gait_query;
mod phase;
mod reference;
mod velocity_command;

pub use displacement::yaw_rate_displacement;
pub use error::{FootstepError, GaitError, ReferenceError};
pub use foothold_plan::{FootholdPlan, PlannedPhase, MAX_PLAN_PHASES};
pub use footstep::{FootstepInput, FootstepParams, FootstepPlanner, StanceTime};
pub use gait::{Gait, MAX_PHASES};
pub use gait_query::{HorizonPhases, PhaseSlot};
pub use phase::{Foot, Phase, ALL_STANCE};
pub use reference::{ReferenceIntegration, ReferenceParams, ReferenceTrajectory, STATE_DIM};
pub use velocity_command::{BaseVelocity, RampParams, VelocityCommand};
