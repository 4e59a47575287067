//! Centroidal OCP models of the four controllers of the paper (book: `docs/ocp-*.md`).
//!
//! | piece | file | used by |
//! |---|---|---|
//! | Solo-12 parameters | `params.rs` | all |
//! | centroidal dynamics (lever arm at `p*` or `p`, explicit/implicit) | `dynamics.rs` | all force nodes |
//! | friction-cone penalty (eq. 7) | `cone.rs` | all force nodes |
//! | shoulder-to-contact penalty (eq. 8) | `shoulder.rs` | all force nodes |
//! | force node (cost, optional foothold and Δt parameters) | `force_model.rs` | all |
//! | step and time nodes | `step_node.rs` | footstep, Δt |
//! | flying-foot speed penalty (eqs. 11–12) | `speed.rs` | Δt |
//! | state tracking (× Δt for the Δt OCP) | `tracking.rs` | all |
//! | layout of the augmented state (footholds, Δt) | `state_layout.rs` | all |
//!
//! The linear OCP is [`ForceModel`] with [`LeverArm::Reference`] and implicit integration; the
//! non-linear OCP uses [`LeverArm::State`]; the footstep OCP adds the footholds as parameters
//! ([`ParamLayout`]`{ feet: true, .. }`) with [`step_node`]s before touchdowns; the Δt OCP adds Δt
//! and [`time_node`]s.

mod cone;
mod dynamics;
mod force_model;
mod params;
mod shoulder;
mod speed;
mod state_layout;
mod step_node;
mod tracking;

pub use cone::FrictionCone;
pub use dynamics::{skew, CentroidalDynamics, Integration, LeverArm, StepJacobians};
pub use force_model::{ForceModel, ForceNodeSpec, ForceWeights};
pub use params::{CentroidalParams, ParamsError, FEET};
pub use shoulder::{ShoulderEval, ShoulderForm, ShoulderPenalty};
pub use speed::{quintic_velocity_coefficients, FootSpeedPenalty, SpeedEval, SPEED_ALPHAS};
pub use state_layout::{ParamLayout, StateLayout};
pub use step_node::{step_node, time_node, StepCost, TimeCost};
