//! Typed errors of the convex-MPC QP baseline.

use crate::planning::{FootstepError, GaitError, ReferenceError};
use ocp_core::OcpError;
use thiserror::Error;

/// Why the QP baseline or its comparison with the DDP could not produce a result.
#[derive(Debug, Error)]
pub enum QpError {
    /// The problem data are inconsistent (sizes, non-finite values, invalid parameters).
    #[error("invalid QP input: {0}")]
    InvalidInput(String),
    /// clarabel rejected the problem data or the settings at setup.
    #[error("clarabel setup failed: {0}")]
    Setup(String),
    /// clarabel terminated without a (possibly reduced-accuracy) solution, e.g. primal infeasible
    /// (`min_fz` larger than the stance feet can carry) or an iteration limit.
    #[error("clarabel did not solve the QP: status {status} after {iterations} iterations")]
    NotSolved {
        /// clarabel's termination status (its `Debug` name).
        status: String,
        /// Interior-point iterations run.
        iterations: u32,
    },
    /// The DDP side of the comparison failed.
    #[error("linear DDP MPC failed: {0}")]
    Ddp(#[from] OcpError),
    /// The scenario's gait is invalid.
    #[error("scenario gait: {0}")]
    Gait(#[from] GaitError),
    /// The scenario's footstep plan could not be built.
    #[error("scenario footsteps: {0}")]
    Footstep(#[from] FootstepError),
    /// The scenario's reference trajectory could not be built.
    #[error("scenario reference: {0}")]
    Reference(#[from] ReferenceError),
}
