//! Typed errors of the closed loop: [`LoopError`] for a run, [`ControlError`] for one controller
//! tick.

use crate::planning::{FootstepError, ReferenceError};
use crate::sim::SimError;
use crate::wbc::WbcError;
use ocp_core::OcpError;

/// A run could not be set up or carried out (its message names the layer).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("closed loop: {0}")]
pub struct LoopError(pub String);

impl LoopError {
    /// The error of a layer, by its message.
    pub fn from_display(e: impl std::fmt::Display) -> Self {
        LoopError(e.to_string())
    }
}

/// Why one [`super::LocomotionController::tick`] (or a simulator step) failed; the message is the
/// failing layer's own.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ControlError {
    /// The measurement has the wrong size or the state could not be computed from it.
    #[error(transparent)]
    State(#[from] LoopError),
    /// The reference trajectory rejected the state or the command.
    #[error(transparent)]
    Reference(#[from] ReferenceError),
    /// The footstep planner failed.
    #[error(transparent)]
    Footstep(#[from] FootstepError),
    /// The MPC failed.
    #[error(transparent)]
    Mpc(#[from] OcpError),
    /// The whole-body controller (or a swing trajectory) failed.
    #[error(transparent)]
    Wbc(#[from] WbcError),
    /// The simulator failed.
    #[error(transparent)]
    Sim(#[from] SimError),
}
