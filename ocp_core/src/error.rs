//! Typed errors returned on bad user input.

use std::fmt;

/// Where in a problem an error was found.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Location {
    /// The initial state `x0`.
    InitialState,
    /// Running node `k` (0-based).
    Node(usize),
    /// The terminal node.
    Terminal,
    /// A model or object outside a problem, named by its kind.
    Item(&'static str),
}

impl fmt::Display for Location {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Location::InitialState => write!(f, "the initial state x0"),
            Location::Node(k) => write!(f, "running node {k}"),
            Location::Terminal => write!(f, "the terminal node"),
            Location::Item(name) => write!(f, "{name}"),
        }
    }
}

impl Location {
    /// `what` placed at this location for a message: `x at running node 3`, `the initial state
    /// x0`, `u_ub of the control bounds`.
    fn subject(&self, what: &str) -> String {
        match self {
            Location::InitialState => "the initial state x0".to_string(),
            Location::Node(_) | Location::Terminal => format!("{what} at {self}"),
            Location::Item(name) => format!("{what} of {name}"),
        }
    }
}

/// Errors of the framework. Every variant names what was wrong and where.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum OcpError {
    /// A vector or matrix has the wrong size.
    #[error("{} has size {found}, expected {expected}", location.subject(what))]
    Dimension {
        /// What was measured (`"x"`, `"u"`, `"nx"`, …).
        what: &'static str,
        /// Where.
        location: Location,
        /// The expected size.
        expected: usize,
        /// The size found.
        found: usize,
    },
    /// A list has the wrong number of items (states, controls).
    #[error("{location} holds {found} {what}, expected {expected}")]
    Count {
        /// What was counted (`"states"`, `"controls"`).
        what: &'static str,
        /// Where.
        location: Location,
        /// The expected count.
        expected: usize,
        /// The count found.
        found: usize,
    },
    /// A value is NaN or infinite.
    #[error("{} is not finite (entry {index} = {value})", location.subject(what))]
    NonFinite {
        /// What was checked.
        what: &'static str,
        /// Where.
        location: Location,
        /// First offending entry.
        index: usize,
        /// Its value.
        value: f64,
    },
    /// A shooting problem was built without running nodes.
    #[error("empty horizon: a shooting problem needs at least one running node")]
    EmptyHorizon,
    /// Lower bound above upper bound.
    #[error("{location}: the lower bound u_lb[{index}] = {lb} is above the upper bound u_ub[{index}] = {ub}")]
    InfeasibleBounds {
        /// Where.
        location: Location,
        /// Offending component.
        index: usize,
        /// Its lower bound.
        lb: f64,
        /// Its upper bound.
        ub: f64,
    },
    /// A model to update in place is shared: another `Arc` (e.g. a handle the caller kept) holds
    /// it.
    #[error("cannot update the model of {location} in place: it is shared (another Arc holds it)")]
    SharedModel {
        /// Where the model is.
        location: Location,
    },
    /// A model to update in place is not of the type asked for.
    #[error("cannot update the model of {location} in place: it is `{found}`, not a `{expected}`")]
    ModelType {
        /// Where the model is.
        location: Location,
        /// The type asked for.
        expected: &'static str,
        /// The model's name.
        found: String,
    },
    /// A node index past the horizon.
    #[error("node index {index} is out of range for a horizon of {horizon} nodes")]
    NodeOutOfRange {
        /// The index asked for.
        index: usize,
        /// The horizon length.
        horizon: usize,
    },
    /// A data created by a model does not have the shapes the model needs.
    #[error(
        "the data of model `{model}` at {location} has {block} of shape {}×{}, expected {}×{} \
         (create_data must size every buffer for the model's nx, ndx and nu)",
        found.0, found.1, expected.0, expected.1
    )]
    DataShape {
        /// The model's name.
        model: String,
        /// Where the model sits.
        location: Location,
        /// The mis-sized block.
        block: crate::action::DataBlock,
        /// Rows × columns the model needs.
        expected: (usize, usize),
        /// Rows × columns found.
        found: (usize, usize),
    },
    /// A data created by a parametric model does not have the shapes the model needs.
    #[error(
        "the data of parametric model `{model}` at {location} has {block} of shape {}×{}, expected {}×{} \
         (create_data must size every buffer for the model's nx, ndx, np and nu)",
        found.0, found.1, expected.0, expected.1
    )]
    ParametricDataShape {
        /// The model's name.
        model: String,
        /// Where the model sits.
        location: Location,
        /// The mis-sized block (`Fp`, `Lpu`, …).
        block: &'static str,
        /// Rows × columns the model needs.
        expected: (usize, usize),
        /// Rows × columns found.
        found: (usize, usize),
    },
    /// Any other invalid argument, with an explanation.
    #[error("invalid argument: {0}")]
    InvalidArgument(String),
}

/// Result alias of the framework.
pub type Result<T> = std::result::Result<T, OcpError>;

/// Checks that `v` has `expected` entries.
pub fn check_len(what: &'static str, location: Location, v: &[f64], expected: usize) -> Result<()> {
    if v.len() != expected {
        return Err(OcpError::Dimension { what, location, expected, found: v.len() });
    }
    Ok(())
}

/// Checks that every entry of `v` is finite.
pub fn check_finite(what: &'static str, location: Location, v: &[f64]) -> Result<()> {
    match v.iter().position(|a| !a.is_finite()) {
        Some(index) => Err(OcpError::NonFinite { what, location, index, value: v[index] }),
        None => Ok(()),
    }
}

/// Checks size and finiteness at once.
pub fn check_vector(what: &'static str, location: Location, v: &[f64], expected: usize) -> Result<()> {
    check_len(what, location.clone(), v, expected)?;
    check_finite(what, location, v)
}
