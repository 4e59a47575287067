//! The solver interface shared by every algorithm.

use crate::callback::Callback;
use ocp_core::{DMatrix, DVector, Result, ShootingProblem};

/// Why a solve stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SolveStatus {
    /// Feasible and the expected improvement of a full step is below the threshold.
    Converged,
    /// `max_iter` iterations ran without meeting the stopping test.
    MaxIterations,
    /// The regularisation reached its maximum: no acceptable descent step could be found.
    RegularizationLimit,
    /// The model produced NaN/inf at the current iterate (cost or derivatives) at `node`
    /// (`node == T` is the terminal node); the iterate is the last finite one.
    NonFinite {
        /// Node whose values were not finite.
        node: usize,
    },
}

impl SolveStatus {
    /// True for [`SolveStatus::Converged`].
    pub fn converged(&self) -> bool {
        matches!(self, SolveStatus::Converged)
    }
}

/// What an iterative solver offers: solve from a warm start, then read the trajectory, the
/// feedback policy `u = ū − k − K·(x ⊖ x̄)` and the convergence measures.
pub trait Solver {
    /// Solves from `(init_xs, init_us)` (empty slices: zeros / rollout), with at most `max_iter`
    /// iterations. `is_feasible` declares that `init_xs` is the rollout of `init_us` from `x0`;
    /// `init_reg` overrides the initial regularisation. Errors only on malformed input.
    fn solve(
        &mut self,
        init_xs: &[DVector<f64>],
        init_us: &[DVector<f64>],
        max_iter: usize,
        is_feasible: bool,
        init_reg: Option<f64>,
    ) -> Result<SolveStatus>;
    /// The problem being solved.
    fn problem(&self) -> &ShootingProblem;
    /// Mutable access to the problem (MPC: `set_x0`, `circular_append`, `replace_node`).
    fn problem_mut(&mut self) -> &mut ShootingProblem;
    /// States of the current iterate (`T + 1`).
    fn xs(&self) -> &[DVector<f64>];
    /// Controls of the current iterate (`T`).
    fn us(&self) -> &[DVector<f64>];
    /// Feedback gains `K_t` (`nu_t × ndx`).
    fn feedback_gains(&self) -> &[DMatrix<f64>];
    /// Feed-forward terms `k_t` (`nu_t`), with the sign convention `u = ū − α·k − K·δx`.
    fn feedforward(&self) -> &[DVector<f64>];
    /// Gaps `f_t` (`f_0 = x0 ⊖ x_0`, `f_{t+1} = f(x_t, u_t) ⊖ x_{t+1}`) at the current iterate.
    fn gaps(&self) -> &[DVector<f64>];
    /// Total cost of the current iterate.
    fn cost(&self) -> f64;
    /// The last stopping value `|d1 + ½·d2|`.
    fn stop(&self) -> f64;
    /// Iterations performed by the last solve.
    fn iterations(&self) -> usize;
    /// Expected-improvement coefficients `(d1, d2)`: `ΔV_exp(α) = α·(d1 + ½·α·d2)`.
    fn expected_improvement(&self) -> (f64, f64);
    /// True when the current iterate has no gaps.
    fn is_feasible(&self) -> bool;
    /// Current regularisation.
    fn regularization(&self) -> f64;
    /// Registers a callback called once per iteration.
    fn add_callback(&mut self, callback: Box<dyn Callback>);
    /// Removes all callbacks (returned so their records can be read).
    fn take_callbacks(&mut self) -> Vec<Box<dyn Callback>>;
}
