//! The initial guess: copied into the buffers, rolled out or checked, and the gaps of an iterate.

use super::DdpSolver;
use crate::finite;
use crate::solver::{NonFiniteQuantity, SolveStatus};
use ocp_core::error::check_vector;
use ocp_core::{DVector, DataBlock, Location, OcpError, Result};

/// Gaps a guess declared feasible may have, relative to `1 + max |x|` (round-off of a rollout
/// computed elsewhere, e.g. by another build of the same model).
const FEASIBLE_GUESS_TOL: f64 = 1e-9;

impl DdpSolver {
    /// Copies the guess into the solver's buffers (projected onto the control bounds by the box
    /// variants) and returns whether it may still be treated as feasible, or the status of a
    /// rollout that met a non-finite value.
    pub(super) fn set_candidate(
        &mut self,
        init_xs: &[DVector<f64>],
        init_us: &[DVector<f64>],
        is_feasible: bool,
    ) -> Result<std::result::Result<bool, SolveStatus>> {
        let t = self.problem.horizon();
        if !init_us.is_empty() {
            self.problem.check_controls(init_us)?;
        }
        if !init_xs.is_empty() {
            if init_xs.len() != t + 1 {
                return Err(OcpError::Count {
                    what: "states",
                    location: Location::Item("the initial guess xs"),
                    expected: t + 1,
                    found: init_xs.len(),
                });
            }
            for (k, x) in init_xs.iter().enumerate() {
                let loc = if k == t { Location::Terminal } else { Location::Node(k) };
                check_vector("initial state guess", loc, x.as_slice(), self.problem.nx())?;
            }
        }
        self.w.fit(&self.problem);
        let mut projected = false;
        for k in 0..t {
            if init_us.is_empty() {
                self.w.us[k].fill(0.0);
            } else {
                self.w.us[k].copy_from(&init_us[k]);
            }
            // box variants start inside the box: project the guess onto the bounds
            if self.kind.boxed() {
                if let Some(b) = self.problem.running_model(k).control_bounds() {
                    let u = &mut self.w.us[k];
                    for i in 0..u.len() {
                        let c = u[i].clamp(b.lb()[i], b.ub()[i]);
                        projected |= c != u[i];
                        u[i] = c;
                    }
                }
            }
        }
        // a projected guess is no longer the rollout the caller may have declared
        let is_feasible = is_feasible && !projected;
        if !init_xs.is_empty() {
            for (x, x_init) in self.w.xs.iter_mut().zip(init_xs) {
                x.copy_from(x_init);
            }
        } else if is_feasible {
            return Ok(self.roll_out_guess().map(|()| true));
        } else {
            let x0 = self.problem.x0().clone_owned();
            self.w.xs.iter_mut().for_each(|x| x.copy_from(&x0));
        }
        Ok(Ok(is_feasible))
    }

    /// `xs` ← the rollout of `us` from `x0` (through the trial datas); a non-finite state or cost
    /// stops it, names the node and leaves the states after it at the last finite one.
    fn roll_out_guess(&mut self) -> std::result::Result<(), SolveStatus> {
        let Self { problem, w, .. } = self;
        w.xs[0].copy_from(problem.x0());
        for k in 0..problem.horizon() {
            let d = problem.calc_trial(k, w.xs[k].as_slice(), w.us[k].as_slice());
            if let Some(b) = d.first_non_finite_among(&DataBlock::VALUES) {
                let last = w.xs[k].clone_owned();
                w.xs[k + 1..].iter_mut().for_each(|x| x.copy_from(&last));
                return Err(SolveStatus::NonFinite { node: k, quantity: NonFiniteQuantity::Model(b) });
            }
            w.xs[k + 1].copy_from(&d.xnext);
        }
        Ok(())
    }

    /// Gaps `f_0 = x0 ⊖ x_0`, `f_{t+1} = f(x_t, u_t) ⊖ x_{t+1}` from the current datas; zero when
    /// the iterate is declared feasible.
    pub(super) fn compute_gaps(&mut self) {
        let t_end = self.problem.horizon();
        if self.is_feasible {
            self.w.fs.iter_mut().for_each(|f| f.fill(0.0));
            self.ffeas = 0.0;
            return;
        }
        let state = self.problem.state().clone();
        state.diff(self.w.xs[0].as_slice(), self.problem.x0().as_slice(), self.w.fs[0].as_mut_slice());
        for t in 0..t_end {
            let xnext = &self.problem.running_data(t).xnext;
            state.diff(self.w.xs[t + 1].as_slice(), xnext.as_slice(), self.w.fs[t + 1].as_mut_slice());
        }
        self.ffeas = finite::max_abs_all(self.w.fs.iter().map(|f| f.as_slice()));
        if self.ffeas <= self.options.th_gaptol {
            self.is_feasible = true;
        }
    }

    /// Evaluates the iterate (with derivatives unless `max_iter == 0`), checks its values and,
    /// when the guess was declared feasible, that it is one.
    pub(super) fn evaluate_guess(&mut self, max_iter: usize) -> Result<Option<SolveStatus>> {
        self.cost = if max_iter == 0 {
            self.problem.calc_unchecked(&self.w.xs, &self.w.us)
        } else {
            self.problem.calc_and_diff_unchecked(&self.w.xs, &self.w.us)
        };
        if let Some(status) = finite::non_finite_value(&self.problem) {
            return Ok(Some(status));
        }
        if self.is_feasible {
            // measure the gaps of the declared rollout once
            self.is_feasible = false;
            self.compute_gaps();
            let (k, gap) = self.largest_gap();
            let scale = 1.0 + finite::max_abs_all(self.w.xs.iter().map(|x| x.as_slice()));
            if gap > FEASIBLE_GUESS_TOL * scale {
                let at = if k == 0 {
                    "x0 ⊖ xs[0]".to_string()
                } else {
                    format!("f(xs[{}], us[{}]) ⊖ xs[{k}]", k - 1, k - 1)
                };
                return Err(OcpError::InvalidArgument(format!(
                    "the guess was declared feasible (is_feasible = true) but is not the rollout of its \
                     controls from x0: the gap {at} is {gap:.3e}; pass is_feasible = false, or empty xs to \
                     have the solver roll the controls out"
                )));
            }
            self.is_feasible = true;
            self.ffeas = 0.0;
            self.w.fs.iter_mut().for_each(|f| f.fill(0.0));
        } else if max_iter > 0 {
            self.compute_gaps();
        }
        Ok(None)
    }

    /// The node `k` and ∞-norm of the largest gap `f_k`.
    fn largest_gap(&self) -> (usize, f64) {
        self.w.fs.iter().map(|f| finite::max_abs(f.as_slice())).enumerate().fold((0, 0.0), |(km, m), (k, g)| {
            if g > m || g.is_nan() && !m.is_nan() {
                (k, g)
            } else {
                (km, m)
            }
        })
    }
}
