//! The DDP family: DDP, FDDP, box-DDP and box-FDDP share one engine and differ only in the
//! forward pass (gap handling), the acceptance test and the gains (box QP).

mod backward;
mod forward;
mod guess;
mod workspace;

use crate::callback::{Callback, IterationInfo};
use crate::finite;
use crate::options::SolverOptions;
use crate::solve_args::SolveArgs;
use crate::solver::{NonFiniteQuantity, SolveStatus, Solver};
use backward::{BackwardFailure, Improvement};
use ocp_core::{DMatrix, DVector, OcpError, Result, ShootingProblem};
use workspace::Workspace;

/// Which member of the DDP family a [`DdpSolver`] runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SolverKind {
    /// Gauss–Newton DDP with nonlinear rollouts (gaps closed by every trial).
    Ddp,
    /// Feasibility-driven DDP (Mastalli et al. 2020): trials keep `(1 − α)` of each gap.
    Fddp,
    /// DDP with control bounds through a box QP per node.
    BoxDdp,
    /// FDDP with control bounds through a box QP per node.
    BoxFddp,
}

impl SolverKind {
    /// FDDP or box-FDDP.
    pub fn feasibility_driven(self) -> bool {
        matches!(self, SolverKind::Fddp | SolverKind::BoxFddp)
    }
    /// Box-DDP or box-FDDP.
    pub fn boxed(self) -> bool {
        matches!(self, SolverKind::BoxDdp | SolverKind::BoxFddp)
    }
}

/// A DDP-family solver owning its problem and every buffer (allocated at the first solve and
/// when the problem's shapes change, never inside an iteration).
///
/// Each iteration:
/// 1. derivatives at the iterate (node-parallel if the problem has threads) and the gaps;
/// 2. backward pass `Q = ℓ + Vᵀ f` (Gauss–Newton), `k = Quu⁻¹Qu`, `K = Quu⁻¹Qux` (box variants:
///    the box QP of [`crate::BoxQp`], used whether or not the iterate is feasible), and
///    `Vx = Qx − Quxᵀk + Kᵀ(Quu k − Qu) + Vxx f`, `Vxx = Qxx − QuxᵀK + preg·I`;
/// 3. stop when feasible and `|d1 + ½d2| < th_stop` (`d1 = Σ Qu·k`, `d2 = −Σ kᵀQuu k`);
/// 4. line search over `alphas` with `ΔV_exp(α) = α(d1 + ½αd2)` (FDDP adds the gap terms
///    `d1 += −Σ Vx·f + dv`, `d2 += Σ fᵀVxx f − 2dv`), Crocoddyl's acceptance tests;
/// 5. regularisation schedule: ÷10 after a step `> th_stepdec`, ×10 after `≤ th_stepinc`.
///
/// **Regularisation when a node's quadratic model is not convex**: instead of discarding the whole
/// backward pass and starting again with a larger `preg` (Crocoddyl may do this several times
/// per iteration), only the failing node is recomputed, with a node-local shift
/// `Quu + (preg + μ)·I`, `μ` growing ×10 from `10·max(preg, reg_min)`, and the pass continues.
/// A node fails when `Quu` is not positive definite or when `Qxu Quu⁻¹ Qux` reduces a diagonal
/// entry of `Vxx` by more than `max(Qxx_ii, 0) + max|diag Qxx|` (then `Quu` is nearly singular:
/// the gains would be huge and every upstream node poisoned). The largest `μ` used becomes the floor
/// of `preg` for the next iteration.
///
/// **Box variants**: the box QP is solved at every node in every iteration (the anchor only
/// does so once the iterate is feasible, which on a bound-active LQR from a feasible start costs
/// it 94 iterations), warm-started with the previous `k`; the expected improvement uses the
/// full `Qu` and the box-QP `k`, so it matches the actual decrease and `th_stop = 1e-9` applies.
pub struct DdpSolver {
    kind: SolverKind,
    problem: ShootingProblem,
    /// Thresholds and schedules.
    pub options: SolverOptions,
    callbacks: Vec<Box<dyn Callback>>,
    w: Workspace,
    preg: f64,
    cost: f64,
    stop: f64,
    d1: f64,
    d2: f64,
    dv: f64,
    iter: usize,
    is_feasible: bool,
    ffeas: f64,
}

impl DdpSolver {
    /// A solver of `kind` for `problem` (buffers are allocated at the first solve).
    pub fn new(kind: SolverKind, problem: ShootingProblem) -> Self {
        Self {
            kind,
            problem,
            options: SolverOptions::default(),
            callbacks: Vec::new(),
            w: Workspace::empty(),
            preg: 1e-9,
            cost: f64::NAN,
            stop: f64::NAN,
            d1: 0.0,
            d2: 0.0,
            dv: 0.0,
            iter: 0,
            is_feasible: false,
            ffeas: f64::NAN,
        }
    }
    /// DDP.
    pub fn ddp(problem: ShootingProblem) -> Self {
        Self::new(SolverKind::Ddp, problem)
    }
    /// FDDP.
    pub fn fddp(problem: ShootingProblem) -> Self {
        Self::new(SolverKind::Fddp, problem)
    }
    /// Box-DDP.
    pub fn box_ddp(problem: ShootingProblem) -> Self {
        Self::new(SolverKind::BoxDdp, problem)
    }
    /// Box-FDDP.
    pub fn box_fddp(problem: ShootingProblem) -> Self {
        Self::new(SolverKind::BoxFddp, problem)
    }
    /// Registers a node shape whose Riccati kernels run with constant sizes (see
    /// [`crate::riccati::FixedShape`]); `None` (a CPU without AVX2 + FMA) changes nothing. The
    /// results are the same bit for bit; only the time changes.
    pub fn add_fixed_shape(&mut self, shape: Option<crate::riccati::FixedShape>) {
        if let Some(s) = shape {
            self.w.kernels.add_fixed_shape(s);
        }
    }
    /// The algorithm.
    pub fn kind(&self) -> SolverKind {
        self.kind
    }
    /// Gives the problem back.
    pub fn into_problem(self) -> ShootingProblem {
        self.problem
    }
    /// Value-function gradients `Vx_t` of the last backward pass (`T + 1`).
    pub fn vx(&self) -> &[DVector<f64>] {
        &self.w.vx
    }
    /// Value-function Hessians `Vxx_t` of the last backward pass (`T + 1`).
    pub fn vxx(&self) -> &[DMatrix<f64>] {
        &self.w.vxx
    }
    /// ∞-norm of the gaps at the current iterate.
    pub fn ffeas(&self) -> f64 {
        self.ffeas
    }

    fn improvement_with_gaps(&self, imp: &Improvement, alpha: f64) -> (f64, f64, f64) {
        let (mut d1, mut d2) = (imp.qu_k, -imp.k_quu_k);
        if self.kind.feasibility_driven() && !self.is_feasible {
            d1 += -imp.vx_f + self.dv;
            d2 += imp.f_vxx_f - 2.0 * self.dv;
        }
        (d1, d2, alpha * (d1 + 0.5 * alpha * d2))
    }

    fn accept(&self, d1: f64, dv_exp: f64, dv: f64) -> bool {
        let o = &self.options;
        if dv_exp >= 0.0 {
            d1 < o.th_grad || dv > o.th_acceptstep * dv_exp || (!self.kind.feasibility_driven() && !self.is_feasible)
        } else {
            self.kind.feasibility_driven() && !self.is_feasible && dv > o.th_acceptnegstep * dv_exp
        }
    }

    fn notify(&mut self, info: IterationInfo) {
        for c in self.callbacks.iter_mut() {
            c.on_iteration(&info);
        }
    }

    /// What a failed backward pass means: a non-finite model block (named), an overflow, or a
    /// regularisation that reached its limit.
    fn backward_failure(&self, failure: BackwardFailure) -> SolveStatus {
        let (node, non_finite) = match failure {
            BackwardFailure::NonFinite(node) => (node, true),
            BackwardFailure::RegularizationLimit(node) => (node, false),
        };
        match finite::non_finite_block(&self.problem, node) {
            Some(status) => status,
            None if non_finite => SolveStatus::NonFinite { node, quantity: NonFiniteQuantity::ValueFunction },
            None => SolveStatus::RegularizationLimit,
        }
    }

    /// Line search over `alphas`; accepts the first step that passes Crocoddyl's tests. Returns
    /// the first non-finite trial when every step length gave one.
    fn line_search(&mut self, imp: &Improvement, info: &mut IterationInfo) -> Option<SolveStatus> {
        let mut first_failure = None;
        let mut all_failed = true;
        for a in 0..self.options.alphas.len() {
            let alpha = self.options.alphas[a];
            info.step = alpha;
            let cost_try = match self.forward_pass(alpha) {
                Ok(c) => c,
                Err((node, block)) => {
                    first_failure
                        .get_or_insert(SolveStatus::NonFinite { node, quantity: NonFiniteQuantity::Trial(block) });
                    continue;
                }
            };
            all_failed = false;
            let (d1, _, dv_exp) = self.improvement_with_gaps(imp, alpha);
            let dv = self.cost - cost_try;
            info.dv_exp = dv_exp;
            info.dv = dv;
            if self.accept(d1, dv_exp, dv) {
                std::mem::swap(&mut self.w.xs, &mut self.w.xs_try);
                std::mem::swap(&mut self.w.us, &mut self.w.us_try);
                self.problem.accept_trials();
                self.cost = cost_try;
                if !self.kind.feasibility_driven() || alpha == 1.0 {
                    self.is_feasible = true;
                }
                info.accepted = true;
                return None;
            }
        }
        if all_failed {
            first_failure
        } else {
            None
        }
    }

    /// The iterations, in Crocoddyl's order: direction and stopping value at the iterate, line
    /// search, regularisation schedule, callbacks, then the stopping test on the direction of
    /// this iteration (computed at a feasible iterate), so the returned iterate includes the
    /// step that confirmed convergence.
    fn run(&mut self, max_iter: usize) -> Result<SolveStatus> {
        if let Some(status) = self.evaluate_guess(max_iter)? {
            return Ok(status);
        }
        let mut need_diff = false;
        for iter in 0..max_iter {
            self.iter = iter;
            if need_diff {
                self.problem.calc_diff_unchecked(&self.w.xs, &self.w.us);
                self.compute_gaps();
            }
            let imp = match self.backward_pass() {
                Ok(imp) => imp,
                Err(failure) => return Ok(self.backward_failure(failure)),
            };
            let preg_used = self.preg;
            self.preg = self.preg.max(imp.max_shift);
            self.d1 = imp.qu_k;
            self.d2 = -imp.k_quu_k;
            self.stop = (self.d1 + 0.5 * self.d2).abs();
            let was_feasible = self.is_feasible;
            let mut info = IterationInfo {
                iter,
                cost: self.cost,
                stop: self.stop,
                grad: self.d1.abs(),
                preg: preg_used,
                step: 0.0,
                ffeas: self.ffeas,
                dv_exp: 0.0,
                dv: 0.0,
                accepted: false,
            };
            if let Some(status) = self.line_search(&imp, &mut info) {
                return Ok(status);
            }
            need_diff = info.accepted;
            let o = &self.options;
            if info.step > o.th_stepdec {
                self.preg = (self.preg / o.reg_decfactor).max(o.reg_min);
            }
            if info.step <= o.th_stepinc {
                self.preg *= o.reg_incfactor;
            }
            info.cost = self.cost;
            self.iter = iter + 1;
            if need_diff && self.is_feasible {
                self.ffeas = 0.0;
            }
            self.notify(info);
            if self.preg >= self.options.reg_max {
                return Ok(SolveStatus::RegularizationLimit);
            }
            if was_feasible && self.stop < self.options.th_stop {
                // Crocoddyl's count: the index of the confirming iteration
                self.iter = iter;
                return Ok(SolveStatus::Converged);
            }
        }
        self.iter = max_iter;
        Ok(SolveStatus::MaxIterations)
    }
}

impl Solver for DdpSolver {
    fn solve(&mut self, args: SolveArgs<'_>) -> Result<SolveStatus> {
        let SolveArgs { xs: init_xs, us: init_us, max_iter, is_feasible, init_reg } = args;
        if let Some(r) = init_reg {
            if !(r.is_finite() && r >= 0.0) {
                return Err(OcpError::InvalidArgument(format!("init_reg must be finite and ≥ 0, got {r}")));
            }
        }
        let is_feasible = match self.set_candidate(init_xs, init_us, is_feasible)? {
            Ok(feasible) => feasible,
            Err(status) => {
                self.iter = 0;
                self.cost = f64::NAN;
                return Ok(status);
            }
        };
        self.is_feasible = is_feasible;
        self.preg = init_reg.unwrap_or(self.options.reg_min);
        self.iter = 0;
        self.stop = f64::NAN;
        self.ffeas = if is_feasible { 0.0 } else { f64::NAN };
        let status = self.run(max_iter)?;
        // accepted trials are finite, so this never fires unless a model breaks its contract
        debug_assert!(self.w.us.iter().chain(self.w.xs.iter()).all(|v| v.iter().all(|a| a.is_finite())));
        Ok(status)
    }
    fn problem(&self) -> &ShootingProblem {
        &self.problem
    }
    fn problem_mut(&mut self) -> &mut ShootingProblem {
        &mut self.problem
    }
    fn xs(&self) -> &[DVector<f64>] {
        &self.w.xs
    }
    fn us(&self) -> &[DVector<f64>] {
        &self.w.us
    }
    fn feedback_gains(&self) -> &[DMatrix<f64>] {
        &self.w.kfb
    }
    fn feedforward(&self) -> &[DVector<f64>] {
        &self.w.kff
    }
    fn gaps(&self) -> &[DVector<f64>] {
        &self.w.fs
    }
    fn cost(&self) -> f64 {
        self.cost
    }
    fn stop(&self) -> f64 {
        self.stop
    }
    fn iterations(&self) -> usize {
        self.iter
    }
    fn expected_improvement(&self) -> (f64, f64) {
        (self.d1, self.d2)
    }
    fn is_feasible(&self) -> bool {
        self.is_feasible
    }
    fn regularization(&self) -> f64 {
        self.preg
    }
    fn add_callback(&mut self, callback: Box<dyn Callback>) {
        self.callbacks.push(callback);
    }
    fn take_callbacks(&mut self) -> Vec<Box<dyn Callback>> {
        std::mem::take(&mut self.callbacks)
    }
}
