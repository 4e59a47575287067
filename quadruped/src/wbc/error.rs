//! Typed errors of the whole-body controller.

use thiserror::Error;

use crate::robot::MultibodyError;

/// Errors of [`crate::wbc`]; no function of the module panics on user input.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum WbcError {
    /// An argument has the wrong length.
    #[error("{what}: expected size {expected}, got {got}")]
    WrongSize {
        /// Which argument.
        what: &'static str,
        /// Expected length.
        expected: usize,
        /// Actual length.
        got: usize,
    },
    /// An argument contains NaN or an infinity.
    #[error("{what} contains a non-finite value at index {index}")]
    NonFinite {
        /// Which argument.
        what: &'static str,
        /// First offending index.
        index: usize,
    },
    /// A setting is out of range.
    #[error("invalid parameter: {0}")]
    InvalidParameter(String),
    /// The rigid-body algorithms rejected the state.
    #[error("robot model: {0}")]
    Robot(#[from] MultibodyError),
    /// The equality constraints (floating-base dynamics and stance-foot accelerations) are rank
    /// deficient, e.g. a stance leg at a kinematic singularity.
    #[error("equality constraints are rank deficient (pivot {pivot:e} at column {column})")]
    RankDeficient {
        /// Column of the QR factorisation where the pivot vanished.
        column: usize,
        /// The pivot.
        pivot: f64,
    },
    /// The reduced Hessian is not positive definite.
    #[error("QP Hessian is not positive definite (pivot {pivot:e} at row {row})")]
    NotConvex {
        /// Row of the Cholesky factorisation.
        row: usize,
        /// The pivot.
        pivot: f64,
    },
    /// The inequality constraints cannot be satisfied.
    #[error("QP is infeasible (constraint {constraint} cannot be satisfied)")]
    Infeasible {
        /// Index of the violated constraint.
        constraint: usize,
    },
    /// The active-set solver hit its iteration limit.
    #[error("QP solver did not converge in {iterations} iterations")]
    MaxIterations {
        /// Iterations performed.
        iterations: usize,
    },
    /// The solution or the torques are not finite.
    #[error("non-finite WBC result ({0})")]
    NonFiniteResult(&'static str),
}

/// Checks a slice length and finiteness.
pub(crate) fn check_slice(what: &'static str, x: &[f64], expected: usize) -> Result<(), WbcError> {
    if x.len() != expected {
        return Err(WbcError::WrongSize { what, expected, got: x.len() });
    }
    if let Some(index) = x.iter().position(|v| !v.is_finite()) {
        return Err(WbcError::NonFinite { what, index });
    }
    Ok(())
}
