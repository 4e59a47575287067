//! Typed errors of the simulators.

use thiserror::Error;

use crate::robot::MultibodyError;

/// Errors returned by [`super::Simulator`] implementations. Simulators never panic on user input.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum SimError {
    /// A vector argument has the wrong length.
    #[error("{what}: expected length {expected}, got {got}")]
    WrongSize {
        /// Which argument.
        what: &'static str,
        /// Expected length.
        expected: usize,
        /// Actual length.
        got: usize,
    },
    /// An argument contains NaN or an infinity.
    #[error("{what} contains a non-finite value")]
    NonFinite {
        /// Which argument.
        what: &'static str,
    },
    /// A configuration parameter is out of range.
    #[error("invalid parameter: {0}")]
    InvalidParameter(String),
    /// Too many external wrenches are pending (the buffer is fixed-size to avoid allocation).
    #[error("too many pending external wrenches (capacity {0})")]
    TooManyWrenches(usize),
    /// The integration produced a non-finite state; the state was rolled back to the step's start.
    #[error("simulation diverged at t = {time} s (non-finite state)")]
    Diverged {
        /// Simulated time when it happened.
        time: f64,
    },
    /// An error from the rigid-body layer (bad quaternion, singular mass matrix...).
    #[error(transparent)]
    Robot(#[from] MultibodyError),
}
