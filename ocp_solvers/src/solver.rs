//! The solver interface shared by every algorithm.

use crate::callback::Callback;
use crate::solve_args::SolveArgs;
use ocp_core::{DMatrix, DVector, DataBlock, Result, ShootingProblem};
use std::fmt;

/// Why a solve stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SolveStatus {
    /// Feasible and the expected improvement of a full step is below the threshold.
    Converged,
    /// `max_iter` iterations ran without meeting the stopping test.
    MaxIterations,
    /// The regularisation reached its maximum: no acceptable descent step could be found.
    RegularizationLimit,
    /// A NaN or an infinity appeared at `node` (`node == T` is the terminal node): `quantity`
    /// says which. The returned iterate is the last finite one, and the solver can be used again.
    NonFinite {
        /// Node whose values were not finite (`T` for the terminal node).
        node: usize,
        /// What was not finite.
        quantity: NonFiniteQuantity,
    },
}

/// What was not finite in a [`SolveStatus::NonFinite`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NonFiniteQuantity {
    /// A block the model wrote at the current iterate (`calc` or `calc_diff`).
    Model(DataBlock),
    /// A block the model wrote at a line-search trial point; every step length tried gave a
    /// non-finite value (a single failing trial only shortens the step, as in Crocoddyl).
    Trial(DataBlock),
    /// The value function or the gains of the backward pass overflowed although the model's
    /// blocks were finite.
    ValueFunction,
    /// The dense Newton step of the [`crate::KktSolver`] overflowed although the model's blocks
    /// were finite.
    Step,
}

impl fmt::Display for NonFiniteQuantity {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            NonFiniteQuantity::Model(b) => write!(f, "{b} at the iterate"),
            NonFiniteQuantity::Trial(b) => write!(f, "{b} at every line-search trial"),
            NonFiniteQuantity::ValueFunction => write!(f, "the value function (overflow)"),
            NonFiniteQuantity::Step => write!(f, "the Newton step (overflow)"),
        }
    }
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
    /// Solves from the guess and within the budget of `args` ([`SolveArgs`]: e.g.
    /// `SolveArgs::from_guess(&xs, &us).max_iter(10)`).
    ///
    /// Errors only on malformed input; what happened numerically is the [`SolveStatus`].
    fn solve(&mut self, args: SolveArgs<'_>) -> Result<SolveStatus>;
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
    /// Iterations of the last solve, counted as Crocoddyl counts them: on
    /// [`SolveStatus::Converged`], the index of the iteration whose direction met the stopping
    /// test (that iteration's step is applied too and appears in the log, so a converged LQR
    /// reports 1 and logs iterations 0 and 1); otherwise the iterations run (`max_iter` on
    /// [`SolveStatus::MaxIterations`]).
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
