//! Typed errors of the rigid-body models and algorithms.

use thiserror::Error;

/// Errors returned by model construction and by the rigid-body algorithms.
///
/// No algorithm of [`crate::multibody`] panics on user input; wrong sizes, non-finite values or
/// inconsistent model descriptions are reported through this enum.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum MultibodyError {
    /// A vector or matrix argument has the wrong length or shape.
    #[error("{what}: expected size {expected}, got {got}")]
    WrongSize {
        /// Which argument.
        what: &'static str,
        /// Expected length (rows for matrices).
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
    /// The base quaternion is too far from unit norm to be trusted.
    #[error("base quaternion has norm {norm}, expected 1 (tolerance 1e-3)")]
    BadQuaternion {
        /// Its Euclidean norm.
        norm: f64,
    },
    /// A body, joint or frame name is not in the model.
    #[error("unknown name `{0}`")]
    UnknownName(String),
    /// A name is used twice.
    #[error("duplicate name `{0}`")]
    DuplicateName(String),
    /// A frame or body index is out of range.
    #[error("index {index} out of range (count {count})")]
    IndexOutOfRange {
        /// The index given.
        index: usize,
        /// The number of items.
        count: usize,
    },
    /// A physical parameter is invalid (negative mass, non-positive-definite inertia, zero axis...).
    #[error("invalid parameter: {0}")]
    InvalidParameter(String),
    /// The mass matrix is not positive definite (numerically), so forward dynamics failed.
    #[error("mass matrix is not positive definite (pivot {pivot} at row {row})")]
    NotPositiveDefinite {
        /// Row where the factorisation broke down.
        row: usize,
        /// The offending pivot value.
        pivot: f64,
    },
    /// An inverse-kinematics target is out of the chain's workspace.
    #[error("target out of reach: {0}")]
    Unreachable(String),
}

impl From<ocp_core::cholesky::NotPositiveDefinite> for MultibodyError {
    fn from(e: ocp_core::cholesky::NotPositiveDefinite) -> Self {
        MultibodyError::NotPositiveDefinite { row: e.row, pivot: e.pivot }
    }
}

/// Shorthand result type of the rigid-body module.
pub type Result<T> = std::result::Result<T, MultibodyError>;

/// Checks a slice length and finiteness.
pub(crate) fn check_vec(what: &'static str, x: &[f64], expected: usize) -> Result<()> {
    if x.len() != expected {
        return Err(MultibodyError::WrongSize { what, expected, got: x.len() });
    }
    if let Some(index) = x.iter().position(|v| !v.is_finite()) {
        return Err(MultibodyError::NonFinite { what, index });
    }
    Ok(())
}
