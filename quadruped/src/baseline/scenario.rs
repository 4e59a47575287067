//! The open-loop scenario of the QP comparison (paper §IX-A) is [`crate::mpc::Scenario::table_one`];
//! this file holds the paper's figures and the error conversion.

use super::error::QpError;
use crate::mpc::ScenarioError;

/// The paper's gait period `T` (s) of §IX-A.
pub const PAPER_PERIOD: f64 = 0.32;
/// The paper's node duration `Δt` (s).
pub const PAPER_DT: f64 = 0.02;
/// The paper's number of force nodes (`0.32 s / 0.02 s`).
pub const PAPER_NODES: usize = 16;

impl From<ScenarioError> for QpError {
    fn from(e: ScenarioError) -> Self {
        match e {
            ScenarioError::Gait(e) => QpError::Gait(e),
            ScenarioError::Reference(e) => QpError::Reference(e),
            ScenarioError::Footstep(e) => QpError::Footstep(e),
        }
    }
}
