//! Per-iteration callbacks: a verbose table with Crocoddyl's columns and a logger.

use std::fmt::Write as _;
use std::io::Write;

/// The values reported after each iteration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IterationInfo {
    /// Iteration index (0-based).
    pub iter: usize,
    /// Cost after the iteration.
    pub cost: f64,
    /// Stopping value `|d1 + ½·d2|` of the direction computed in this iteration.
    pub stop: f64,
    /// `|d1|`, the gradient term of the expected improvement.
    pub grad: f64,
    /// Regularisation used by the backward pass.
    pub preg: f64,
    /// Accepted step length (the last tried one when none was accepted).
    pub step: f64,
    /// ∞-norm of the gaps of the iterate the direction was computed at (Crocoddyl's column).
    pub ffeas: f64,
    /// Expected improvement of the tried step.
    pub dv_exp: f64,
    /// Actual improvement `cost_before − cost_trial`.
    pub dv: f64,
    /// Whether the step was accepted.
    pub accepted: bool,
}

/// Called once per iteration, after the line search.
pub trait Callback: Send {
    /// Receives the iteration's values.
    fn on_iteration(&mut self, info: &IterationInfo);
    /// Downcasting support (to read a logger back from [`crate::Solver::take_callbacks`]).
    fn as_any(&self) -> &dyn std::any::Any;
}

/// Prints Crocoddyl's table (`iter cost stop |grad| preg step ||ffeas|| dV-exp dV`), the header
/// repeated every 10 iterations, to standard output or any writer.
pub struct VerboseCallback {
    out: Box<dyn Write + Send>,
}

impl Default for VerboseCallback {
    fn default() -> Self {
        Self { out: Box::new(std::io::stdout()) }
    }
}

impl VerboseCallback {
    /// Prints to `out`.
    pub fn to_writer(out: Box<dyn Write + Send>) -> Self {
        Self { out }
    }
}

/// The table header.
pub const VERBOSE_HEADER: &str =
    "iter     cost       stop       |grad|      preg      step    ||ffeas||    dV-exp       dV";

/// Formats one line of the verbose table.
pub fn format_row(i: &IterationInfo) -> String {
    let mut s = String::new();
    let _ = write!(
        s,
        "{:4} {:10.3e} {:10.3e} {:10.3e} {:10.3e} {:7.4} {:10.3e} {:10.3e} {:10.3e}",
        i.iter, i.cost, i.stop, i.grad, i.preg, i.step, i.ffeas, i.dv_exp, i.dv
    );
    s
}

impl Callback for VerboseCallback {
    fn on_iteration(&mut self, info: &IterationInfo) {
        if info.iter.is_multiple_of(10) {
            let _ = writeln!(self.out, "{VERBOSE_HEADER}");
        }
        let _ = writeln!(self.out, "{}", format_row(info));
    }
    fn as_any(&self) -> &dyn std::any::Any {
        self
    }
}

/// Records every iteration's values.
#[derive(Debug, Default, Clone)]
pub struct SolverLog {
    /// One record per iteration.
    pub iterations: Vec<IterationInfo>,
}

impl SolverLog {
    /// The log as the verbose table (one header).
    pub fn to_table(&self) -> String {
        let mut s = String::from(VERBOSE_HEADER);
        s.push('\n');
        for i in &self.iterations {
            s.push_str(&format_row(i));
            s.push('\n');
        }
        s
    }
}

impl Callback for SolverLog {
    fn on_iteration(&mut self, info: &IterationInfo) {
        self.iterations.push(*info);
    }
    fn as_any(&self) -> &dyn std::any::Any {
        self
    }
}
