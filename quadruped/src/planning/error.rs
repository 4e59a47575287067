//! Typed errors of the planning module.

use thiserror::Error;

/// Invalid gait definitions.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum GaitError {
    /// The list of phases is empty.
    #[error("a gait needs at least one phase")]
    Empty,
    /// A phase lasts zero nodes.
    #[error("phase {index} has zero nodes; every phase must last at least one node")]
    ZeroNodes {
        /// Index of the offending phase in the given list.
        index: usize,
    },
    /// More phases than the fixed-capacity storage can hold.
    #[error("a gait has at most {max} phases (one slot is kept for rolling), got {count}")]
    TooManyPhases {
        /// Number of phases given.
        count: usize,
        /// Maximum accepted.
        max: usize,
    },
    /// The node duration is not a positive finite number.
    #[error("node duration dt must be positive and finite, got {dt}")]
    InvalidDt {
        /// The given node duration (s).
        dt: f64,
    },
    /// The gait period is not a positive finite number.
    #[error("gait period must be positive and finite, got {period}")]
    InvalidPeriod {
        /// The given period (s).
        period: f64,
    },
    /// The period is not a whole number of nodes.
    #[error("gait period {period} s is not a whole number of nodes of dt = {dt} s")]
    PeriodNotWholeNodes {
        /// The given period (s).
        period: f64,
        /// The node duration (s).
        dt: f64,
    },
    /// The period in nodes cannot be split into the equal parts the gait needs.
    #[error("a {gait} needs a period that splits into {parts} equal whole-node parts, got {nodes} nodes")]
    PeriodNotDivisible {
        /// Name of the gait.
        gait: &'static str,
        /// Period in nodes.
        nodes: usize,
        /// Number of equal parts required.
        parts: usize,
    },
    /// The period is too short for the gait's structure (e.g. a walking trot needs N − 1 ≥ 1).
    #[error("a {gait} needs at least {min} nodes per period, got {nodes}")]
    PeriodTooShort {
        /// Name of the gait.
        gait: &'static str,
        /// Period in nodes.
        nodes: usize,
        /// Minimum number of nodes.
        min: usize,
    },
}

/// Invalid footstep-planner parameters or inputs.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum FootstepError {
    /// A parameter is out of its valid range.
    #[error("invalid footstep parameter `{name}` = {value}: {reason}")]
    InvalidParameter {
        /// Parameter name.
        name: &'static str,
        /// Its value.
        value: f64,
        /// What is required.
        reason: &'static str,
    },
    /// An input (velocity, foot position, height) is NaN or infinite.
    #[error("footstep input `{name}` is not finite")]
    NonFiniteInput {
        /// Which input.
        name: &'static str,
    },
    /// The CoM height used by the centrifugal term is negative.
    #[error("CoM height must be non-negative, got {height}")]
    NegativeHeight {
        /// The given height (m).
        height: f64,
    },
    /// The horizon has more phases than the fixed-capacity plan holds.
    #[error("the horizon has more than {max} phases; use a shorter horizon")]
    TooManyPhases {
        /// Capacity of the plan.
        max: usize,
    },
}

/// Invalid reference-trajectory or velocity-command parameters or inputs.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ReferenceError {
    /// A parameter is out of its valid range.
    #[error("invalid reference parameter `{name}` = {value}: {reason}")]
    InvalidParameter {
        /// Parameter name.
        name: &'static str,
        /// Its value.
        value: f64,
        /// What is required.
        reason: &'static str,
    },
    /// An input is NaN or infinite.
    #[error("reference input `{name}` is not finite")]
    NonFiniteInput {
        /// Which input.
        name: &'static str,
    },
    /// The horizon has zero nodes.
    #[error("a reference trajectory needs at least one node")]
    EmptyHorizon,
}
