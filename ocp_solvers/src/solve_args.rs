//! How a solve starts and how long it may run: the warm start, the iteration budget, whether the
//! guess is feasible and the initial regularisation, with Crocoddyl's defaults.

use ocp_core::DVector;

/// The arguments of [`crate::Solver::solve`], built from defaults:
///
/// ```
/// # use ocp_solvers::SolveArgs;
/// # use ocp_core::DVector;
/// # let (xs, us): (Vec<DVector<f64>>, Vec<DVector<f64>>) = (vec![], vec![]);
/// let cold = SolveArgs::cold(); // x0 everywhere, zero controls, 100 iterations
/// let warm = SolveArgs::from_guess(&xs, &us).max_iter(10).feasible().init_reg(1e-9);
/// # let _ = (cold, warm);
/// ```
///
/// - `xs`: `T + 1` states, or empty (then `x0` everywhere, or the rollout of the controls when
///   the guess is declared feasible);
/// - `us`: `T` controls of each node's size, or empty (zeros);
/// - `max_iter`: the iteration budget (default 100, as Crocoddyl's `solve`);
/// - `is_feasible`: declares that `xs` is the rollout of `us` from `x0` (checked: a guess whose
///   gaps exceed round-off is an error; default false);
/// - `init_reg`: the initial regularisation (default [`crate::SolverOptions::reg_min`]).
#[derive(Debug, Clone, Copy)]
pub struct SolveArgs<'a> {
    /// The states of the guess (`T + 1`, or empty).
    pub xs: &'a [DVector<f64>],
    /// The controls of the guess (`T`, or empty).
    pub us: &'a [DVector<f64>],
    /// At most this many iterations.
    pub max_iter: usize,
    /// The guess is the rollout of its controls.
    pub is_feasible: bool,
    /// The initial regularisation (`None`: the options' `reg_min`).
    pub init_reg: Option<f64>,
}

/// Crocoddyl's default iteration budget of `solve`.
pub const DEFAULT_MAX_ITER: usize = 100;

impl<'a> SolveArgs<'a> {
    /// No guess: `x0` everywhere and zero controls, the default budget.
    pub fn cold() -> Self {
        Self::from_guess(&[], &[])
    }
    /// The guess `(xs, us)` (either may be empty), the default budget.
    pub fn from_guess(xs: &'a [DVector<f64>], us: &'a [DVector<f64>]) -> Self {
        Self { xs, us, max_iter: DEFAULT_MAX_ITER, is_feasible: false, init_reg: None }
    }
    /// At most `n` iterations.
    pub fn max_iter(self, n: usize) -> Self {
        Self { max_iter: n, ..self }
    }
    /// Declares the guess feasible (`xs` is the rollout of `us`).
    pub fn feasible(self) -> Self {
        self.is_feasible(true)
    }
    /// Declares whether the guess is feasible.
    pub fn is_feasible(self, is_feasible: bool) -> Self {
        Self { is_feasible, ..self }
    }
    /// Starts from the regularisation `reg` (finite, ≥ 0; checked by the solve).
    pub fn init_reg(self, reg: f64) -> Self {
        self.init_reg_opt(Some(reg))
    }
    /// Starts from the regularisation `reg`, or the options' `reg_min` when `None`.
    pub fn init_reg_opt(self, reg: Option<f64>) -> Self {
        Self { init_reg: reg, ..self }
    }
}

impl Default for SolveArgs<'_> {
    fn default() -> Self {
        Self::cold()
    }
}
