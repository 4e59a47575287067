//! Trial rollouts of the line search.

use super::workspace::Workspace;
use super::DdpSolver;
use ocp_core::DataBlock;

impl DdpSolver {
    /// Rolls out the trial `û_t = ū_t − α·k_t − K_t·(x̂_t ⊖ x̄_t)` (clamped into the bounds by
    /// the box variants) into the trial buffers and the problem's trial datas.
    ///
    /// DDP, and FDDP when feasible or `α = 1`: `x̂_0 = x0`, `x̂_{t+1} = f(x̂_t, û_t)` (gaps closed).
    /// FDDP otherwise: `x̂_0 = x0 ⊕ (α−1)·f_0`, `x̂_{t+1} = f(x̂_t, û_t) ⊕ (α−1)·f_{t+1}` (a
    /// fraction `1 − α` of each gap kept). Returns the trial cost, or the node and block where the
    /// model produced a non-finite value; for FDDP also `dv = −Σ f_tᵀ V_xx,t (x̄_t ⊖ x̂_t)` in
    /// `self.dv`.
    pub(crate) fn forward_pass(&mut self, alpha: f64) -> Result<f64, (usize, DataBlock)> {
        let fddp = self.kind.feasibility_driven();
        let boxed = self.kind.boxed();
        let close = !fddp || self.is_feasible || alpha == 1.0;
        let Self { problem, w, .. } = self;
        let Workspace { xs, us, xs_try, us_try, fs, kfb, kff, vxx, dx, dx2, kernels, .. } = w;
        let state = problem.state().clone();
        let t_end = problem.horizon();
        if close {
            xs_try[0].copy_from(problem.x0());
        } else {
            dx.copy_from(&fs[0]);
            *dx *= alpha - 1.0;
            state.integrate(problem.x0().as_slice(), dx.as_slice(), xs_try[0].as_mut_slice());
        }
        let mut cost = 0.0;
        let mut dv = 0.0;
        for t in 0..t_end {
            state.diff(xs[t].as_slice(), xs_try[t].as_slice(), dx.as_mut_slice());
            let u = &mut us_try[t];
            kernels.control(
                u.as_mut_slice(),
                us[t].as_slice(),
                kff[t].as_slice(),
                kfb[t].as_slice(),
                dx.as_slice(),
                alpha,
            );
            if boxed {
                if let Some(b) = problem.running_model(t).control_bounds() {
                    b.clamp(u.as_mut_slice());
                }
            }
            if !close {
                // dv accumulates f_tᵀ V_xx,t (x̂_t ⊖ x̄_t)
                dx2.gemv(1.0, &vxx[t], dx, 0.0);
                dv += fs[t].dot(dx2);
            }
            let (xt, xnext) = {
                let (a, b) = xs_try.split_at_mut(t + 1);
                (&a[t], &mut b[0])
            };
            let d = problem.calc_trial(t, xt.as_slice(), u.as_slice());
            // 0·a is ±0 for finite a and NaN otherwise: one branch-free reduction
            let zero = d.xnext.as_slice().iter().fold(0.0 * d.cost, |s, a| s + 0.0 * a);
            if zero != 0.0 {
                return Err((t, if d.cost.is_finite() { DataBlock::Xnext } else { DataBlock::Cost }));
            }
            cost += d.cost;
            if close {
                xnext.copy_from(&d.xnext);
            } else {
                dx.copy_from(&fs[t + 1]);
                *dx *= alpha - 1.0;
                state.integrate(d.xnext.as_slice(), dx.as_slice(), xnext.as_mut_slice());
            }
        }
        if !close {
            state.diff(xs[t_end].as_slice(), xs_try[t_end].as_slice(), dx.as_mut_slice());
            dx2.gemv(1.0, &vxx[t_end], dx, 0.0);
            dv += fs[t_end].dot(dx2);
        }
        let d = problem.calc_trial_terminal(xs_try[t_end].as_slice());
        if !d.cost.is_finite() {
            return Err((t_end, DataBlock::Cost));
        }
        cost += d.cost;
        self.dv = if fddp { dv } else { 0.0 };
        Ok(cost)
    }
}
