//! The backward pass of the DDP family: the knots' Riccati steps from the terminal node, and
//! the gap terms of the infeasible iterates.

use super::workspace::Workspace;
use super::DdpSolver;
use crate::riccati::{finite2, KnotOutput, NextValue, StepFailure};

/// Why a backward pass stopped, and at which node.
pub(crate) enum BackwardFailure {
    /// `Q`, the gains or the value function of the node are not finite.
    NonFinite(usize),
    /// No shift below `reg_max` made the node's model convex.
    RegularizationLimit(usize),
}

/// Expected-improvement pieces accumulated by the backward pass.
#[derive(Default, Clone, Copy)]
pub(crate) struct Improvement {
    /// `Σ Qu·k`.
    pub qu_k: f64,
    /// `Σ kᵀ Quu k`.
    pub k_quu_k: f64,
    /// `Σ Vx·f` over all nodes.
    pub vx_f: f64,
    /// `Σ fᵀ Vxx f` over all nodes.
    pub f_vxx_f: f64,
    /// Largest node-local shift used to make some node's model convex.
    pub max_shift: f64,
}

impl DdpSolver {
    /// Backward pass from the terminal node, with node-local shifts where a node's quadratic
    /// model is not convex (the pass continues from that node instead of restarting); with gaps
    /// (`f_t ≠ 0`), `Vx_t += Vxx_t·f_t` after each step.
    pub(crate) fn backward_pass(&mut self) -> Result<Improvement, BackwardFailure> {
        let boxed = self.kind.boxed();
        let preg = self.preg;
        let feasible = self.is_feasible;
        let Self { problem, w, options, .. } = self;
        let Workspace { vx, vxx, fs, factors, kfb, kff, us, ndx, dx, kernels, .. } = w;
        let ndx = *ndx;
        let t_end = problem.horizon();
        let mut imp = Improvement::default();

        let dt = problem.terminal_data();
        vxx[t_end].copy_from(&dt.l.lxx);
        for i in 0..ndx {
            vxx[t_end][(i, i)] += preg;
        }
        vx[t_end].copy_from(&dt.l.lx);
        if !feasible {
            let (vf, fvf) = kernels.gap_terms(&mut vx[t_end], &vxx[t_end], &fs[t_end], dx);
            imp.vx_f += vf;
            imp.f_vxx_f += fvf;
        }
        if !finite2(vx[t_end].as_slice(), vxx[t_end].as_slice()) {
            return Err(BackwardFailure::NonFinite(t_end));
        }

        for t in (0..t_end).rev() {
            let (vnow, vnext) = vx.split_at_mut(t + 1);
            let (vxxnow, vxxnext) = vxx.split_at_mut(t + 1);
            let next = NextValue { vx: vnext[0].as_slice(), vxx: vxxnext[0].as_slice() };
            let (vx_t, vxx_t) = (&mut vnow[t], &mut vxxnow[t]);
            let d = problem.running_data(t);
            let bounds = if boxed { problem.running_model(t).control_bounds().filter(|b| b.is_active()) } else { None };
            let out = KnotOutput { vx: vx_t, vxx: vxx_t, k: &mut kfb[t], kff: &mut kff[t] };
            let step = kernels
                .backward_step(&mut factors[t], d, bounds.map(|b| (b, &us[t])), next, out, preg, options)
                .map_err(|e| match e {
                    StepFailure::NonFinite => BackwardFailure::NonFinite(t),
                    StepFailure::RegularizationLimit => BackwardFailure::RegularizationLimit(t),
                })?;
            imp.max_shift = imp.max_shift.max(step.local_shift);
            imp.qu_k += step.qu_k;
            imp.k_quu_k += step.k_quu_k;
            if !feasible {
                let (vf, fvf) = kernels.gap_terms(&mut vnow[t], &vxxnow[t], &fs[t], dx);
                imp.vx_f += vf;
                imp.f_vxx_f += fvf;
            }
            // the feed-forward of controls outside the coupled step is not in V: checked here
            if !finite2(vnow[t].as_slice(), vxxnow[t].as_slice()) || !finite2(kff[t].as_slice(), &[]) {
                return Err(BackwardFailure::NonFinite(t));
            }
        }
        Ok(imp)
    }
}
