//! The Riccati backward pass (Gauss–Newton DDP), with the box-QP gains of the box variants.

use super::workspace::{NodeWork, Workspace};
use super::DdpSolver;
use crate::dense::{fm, fr, symmetrize_from_lower};
use crate::options::SolverOptions;
use faer::dyn_stack::MemStack;
use faer::linalg::cholesky::llt;
use faer::linalg::matmul::matmul;
use faer::linalg::matmul::triangular::{self, BlockStructure};
use faer::{Accum, Par};
use ocp_core::{ActionData, ControlBounds, DMatrix, DVector};

/// Why a backward pass stopped.
pub(crate) enum BackwardFailure {
    NonFinite(usize),
    RegularizationLimit,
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
    /// Largest node-local shift used to make some `Quu` positive definite.
    pub max_shift: f64,
}

fn finite(v: &[f64]) -> bool {
    v.iter().all(|a| a.is_finite())
}

/// One node: `Q = L + [Fx Fu]ᵀ V'xx [Fx Fu]`, `[Qx; Qu] = [Lx; Lu] + [Fx Fu]ᵀ V'x`.
fn q_function(nw: &mut NodeWork, d: &ActionData, vx1: &DVector<f64>, vxx1: &DMatrix<f64>, ndx: usize) {
    let nu = nw.nu;
    nw.fxfu.view_mut((0, 0), (ndx, ndx)).copy_from(&d.fx);
    nw.fxfu.view_mut((0, ndx), (ndx, nu)).copy_from(&d.fu);
    matmul(fm(&mut nw.w), Accum::Replace, fr(vxx1), fr(&nw.fxfu), 1.0, Par::Seq);
    nw.q.view_mut((0, 0), (ndx, ndx)).copy_from(&d.lxx);
    nw.q.view_mut((ndx, 0), (nu, ndx)).tr_copy_from(&d.lxu);
    nw.q.view_mut((ndx, ndx), (nu, nu)).copy_from(&d.luu);
    triangular::matmul(
        fm(&mut nw.q),
        BlockStructure::TriangularLower,
        Accum::Add,
        fr(&nw.fxfu).transpose(),
        BlockStructure::Rectangular,
        fr(&nw.w),
        BlockStructure::Rectangular,
        1.0,
        Par::Seq,
    );
    nw.qv.rows_mut(0, ndx).copy_from(&d.lx);
    nw.qv.rows_mut(ndx, nu).copy_from(&d.lu);
    nw.qv.gemv_tr(1.0, &nw.fxfu, vx1, 1.0);
}

/// Copies the regularised `Quu + shift·I` (lower triangle, or full when `full`) into `quu`.
fn load_quu(nw: &mut NodeWork, ndx: usize, shift: f64, full: bool) {
    let nu = nw.nu;
    for j in 0..nu {
        for i in j..nu {
            nw.quu[(i, j)] = nw.q[(ndx + i, ndx + j)];
        }
        nw.quu[(j, j)] += shift;
    }
    if full {
        symmetrize_from_lower(&mut nw.quu);
    }
}

/// Unconstrained gains: `[K k] = Quu⁻¹ [Qux Qu]`. Returns false when `Quu` is not PD.
fn unconstrained_gains(nw: &mut NodeWork, ndx: usize, shift: f64, stack: &mut MemStack) -> bool {
    let nu = nw.nu;
    load_quu(nw, ndx, shift, false);
    if llt::factor::cholesky_in_place(fm(&mut nw.quu), Default::default(), Par::Seq, stack, Default::default()).is_err()
    {
        return false;
    }
    nw.rhs.view_mut((0, 0), (nu, ndx)).copy_from(&nw.q.view((ndx, 0), (nu, ndx)));
    nw.rhs.view_mut((0, ndx), (nu, 1)).copy_from(&nw.qv.rows(ndx, nu));
    llt::solve::solve_in_place(fr(&nw.quu), fm(&mut nw.rhs), Par::Seq, stack);
    true
}

/// Box gains: `δu* = argmin ½δuᵀQuu δu + Quᵀδu` over `lb − ū ≤ δu ≤ ub − ū`, `k = −δu*`,
/// `K_f = Quu_ff⁻¹ Qux_f` on the free rows and 0 on the clamped ones.
fn box_gains(
    nw: &mut NodeWork,
    ws_qp: &mut crate::box_qp::BoxQp,
    ndx: usize,
    shift: f64,
    u: &DVector<f64>,
    bounds: &ControlBounds,
    kff_prev: &DVector<f64>,
    opt: &SolverOptions,
) -> bool {
    let nu = nw.nu;
    load_quu(nw, ndx, shift, true);
    for i in 0..nu {
        nw.lb[i] = bounds.lb()[i] - u[i];
        nw.ub[i] = bounds.ub()[i] - u[i];
        nw.tmp[i] = -kff_prev[i];
    }
    let qu = nw.qv.rows(ndx, nu);
    let res = ws_qp.solve(
        &nw.quu,
        qu.as_slice(),
        nw.lb.as_slice(),
        nw.ub.as_slice(),
        nw.tmp.as_mut_slice(),
        opt.boxqp_max_iter,
        opt.boxqp_th_grad,
    );
    if res.is_err() {
        return false;
    }
    nw.rhs.fill(0.0);
    for i in 0..nu {
        nw.rhs[(i, ndx)] = -nw.tmp[i];
    }
    let free = ws_qp.free();
    let nf = free.len();
    // reuse `lb` as scratch for the free-set solves (its bound values are no longer needed)
    for j in 0..ndx {
        for (a, &i) in free.iter().enumerate() {
            nw.lb[a] = nw.q[(ndx + i, j)];
        }
        ws_qp.solve_free(&mut nw.lb.as_mut_slice()[..nf]);
        for (a, &i) in free.iter().enumerate() {
            nw.rhs[(i, j)] = nw.lb[a];
        }
    }
    true
}

/// `Vxx = Qxx − Quxᵀ K` (lower triangle, then mirrored) `+ preg·I`.
fn value_hessian(nw: &NodeWork, vxx: &mut DMatrix<f64>, kf: &DMatrix<f64>, ndx: usize, preg: f64) {
    let nu = nw.nu;
    vxx.copy_from(&nw.q.view((0, 0), (ndx, ndx)));
    triangular::matmul(
        fm(vxx),
        BlockStructure::TriangularLower,
        Accum::Add,
        fr(&nw.q).submatrix(ndx, 0, nu, ndx).transpose(),
        BlockStructure::Rectangular,
        fr(kf),
        BlockStructure::Rectangular,
        -1.0,
        Par::Seq,
    );
    symmetrize_from_lower(vxx);
    for i in 0..ndx {
        vxx[(i, i)] += preg;
    }
}

/// The node's quadratic model is trusted when `min diag(Vxx) ≥ −max diag|Qxx|`. With `Quu` positive
/// definite, `Vxx = Qxx − QxuQuu⁻¹Qux` is the Schur complement of `Q`, so it is positive
/// semidefinite whenever `Q` is; a diagonal entry below `−max|Qxx_ii|` means `Q` is strongly
/// indefinite or `Quu` nearly singular (huge gains) and would poison every node upstream.
fn convex_enough(nw: &NodeWork, vxx: &DMatrix<f64>, ndx: usize) -> bool {
    let scale = (0..ndx).fold(0.0f64, |m, i| m.max(nw.q[(i, i)].abs()));
    (0..ndx).all(|i| vxx[(i, i)] >= -scale)
}

impl DdpSolver {
    /// Backward pass from the terminal node, with node-local shifts where `Quu + preg·I` is not
    /// positive definite (the pass continues from that node instead of restarting).
    pub(crate) fn backward_pass(&mut self) -> Result<Improvement, BackwardFailure> {
        let boxed = self.kind.boxed();
        let preg = self.preg;
        let feasible = self.is_feasible;
        let Self { problem, w, options, .. } = self;
        let Workspace { vx, vxx, fs, nodes, kfb, kff, us, boxqp, stack, ndx, dx, .. } = w;
        let ndx = *ndx;
        let t_end = problem.horizon();
        let mut imp = Improvement::default();

        let dt = problem.terminal_data();
        vxx[t_end].copy_from(&dt.lxx);
        for i in 0..ndx {
            vxx[t_end][(i, i)] += preg;
        }
        vx[t_end].copy_from(&dt.lx);
        if !feasible {
            vx[t_end].gemv(1.0, &vxx[t_end], &fs[t_end], 1.0);
        }
        if !finite(vx[t_end].as_slice()) || !finite(vxx[t_end].as_slice()) {
            return Err(BackwardFailure::NonFinite(t_end));
        }
        if !feasible {
            imp.vx_f += vx[t_end].dot(&fs[t_end]);
            dx.gemv(1.0, &vxx[t_end], &fs[t_end], 0.0);
            imp.f_vxx_f += fs[t_end].dot(dx);
        }

        for t in (0..t_end).rev() {
            let (vnow, vnext) = vx.split_at_mut(t + 1);
            let (vxxnow, vxxnext) = vxx.split_at_mut(t + 1);
            let (vx_t, vx1) = (&mut vnow[t], &vnext[0]);
            let (vxx_t, vxx1) = (&mut vxxnow[t], &vxxnext[0]);
            let nw = &mut nodes[t];
            let nu = nw.nu;
            let d = problem.running_data(t);
            q_function(nw, d, vx1, vxx1, ndx);
            if !finite(nw.qv.as_slice()) {
                return Err(BackwardFailure::NonFinite(t));
            }
            let bounds = if boxed { problem.running_model(t).control_bounds().filter(|b| b.is_active()) } else { None };
            let mut shift = preg;
            let mut local = 0.0f64;
            loop {
                let mut ms = MemStack::new(stack);
                let ok = match bounds {
                    Some(b) => box_gains(nw, boxqp, ndx, shift, &us[t], b, &kff[t], options),
                    None => unconstrained_gains(nw, ndx, shift, &mut ms),
                };
                if ok {
                    kfb[t].copy_from(&nw.rhs.view((0, 0), (nu, ndx)));
                    kff[t].copy_from(&nw.rhs.column(ndx));
                    value_hessian(nw, vxx_t, &kfb[t], ndx, preg);
                    if convex_enough(nw, vxx_t, ndx) {
                        break;
                    }
                }
                local = if local == 0.0 { 10.0 * preg.max(options.reg_min) } else { local * options.reg_incfactor };
                shift = preg + local;
                if shift >= options.reg_max || !local.is_finite() {
                    return Err(BackwardFailure::RegularizationLimit);
                }
            }
            imp.max_shift = imp.max_shift.max(local);
            let (kf, kk) = (&kfb[t], &kff[t]);
            // Vx = Qx − Quxᵀ k + Kᵀ (Quu k − Qu)   (the last term vanishes without active bounds)
            vx_t.copy_from(&nw.qv.rows(0, ndx));
            vx_t.gemv_tr(-1.0, &nw.q.view((ndx, 0), (nu, ndx)), kk, 1.0);
            let qu_k = nw.qv.rows(ndx, nu).dot(kk);
            let k_quu_k = if bounds.is_some() {
                // quu holds the full regularised Hessian in the box case
                nw.tmp.gemv(1.0, &nw.quu, kk, 0.0);
                let khk = nw.tmp.dot(kk);
                nw.tmp -= &nw.qv.rows(ndx, nu);
                vx_t.gemv_tr(1.0, kf, &nw.tmp, 1.0);
                khk
            } else {
                qu_k
            };
            imp.qu_k += qu_k;
            imp.k_quu_k += k_quu_k;
            if !feasible {
                vx_t.gemv(1.0, vxx_t, &fs[t], 1.0);
            }
            if !finite(vx_t.as_slice()) || !finite(vxx_t.as_slice()) {
                return Err(BackwardFailure::NonFinite(t));
            }
            if !feasible {
                imp.vx_f += vx_t.dot(&fs[t]);
                dx.gemv(1.0, vxx_t, &fs[t], 0.0);
                imp.f_vxx_f += fs[t].dot(dx);
            }
        }
        Ok(imp)
    }
}
