//! The Riccati backward pass (Gauss–Newton DDP), with the box-QP gains of the box variants.

use super::workspace::{NodeWork, Workspace};
use super::DdpSolver;
use crate::kernels::{axpy, cholesky, dispatch, gemm_nn, solve_right_llt, symmetrize_from_lower, Arith};
use crate::options::SolverOptions;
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
    /// Largest node-local shift used to make some node's model convex.
    pub max_shift: f64,
}

fn finite(v: &[f64]) -> bool {
    v.iter().all(|a| a.is_finite())
}

/// `W = V'xx·[Fx Fu]`, `Q = L + [Fx Fu]ᵀW` (lower triangle), `[Qx; Qu] = [Lx; Lu] + [Fx Fu]ᵀV'x`,
/// and `Qxu = Quxᵀ`.
#[inline(always)]
fn q_function_generic<A: Arith>(nw: &mut NodeWork, d: &ActionData, vx1: &DVector<f64>, vxx1: &DMatrix<f64>) {
    let (ndx, nu) = (d.lx.len(), nw.nu);
    let nz = ndx + nu;
    // W[:, j] = Σ_p V'xx[:, p]·[Fx Fu][p, j]
    let w = nw.w.as_mut_slice();
    w.iter_mut().for_each(|a| *a = 0.0);
    gemm_nn::<A>(&mut w[..ndx * ndx], vxx1.as_slice(), d.fx.as_slice(), ndx, ndx, ndx, 1.0, false);
    gemm_nn::<A>(&mut w[ndx * ndx..], vxx1.as_slice(), d.fu.as_slice(), ndx, ndx, nu, 1.0, false);
    // [Fx Fu]ᵀ, so that Q = L + [Fx Fu]ᵀ W runs in column (axpy) form
    let ft = nw.fxfut.as_mut_slice();
    for (j, col) in d.fx.as_slice().chunks_exact(ndx).chain(d.fu.as_slice().chunks_exact(ndx)).enumerate() {
        for (p, &v) in col.iter().enumerate() {
            ft[p * nz + j] = v;
        }
    }
    let q = nw.q.as_mut_slice();
    for j in 0..ndx {
        q[j * nz..j * nz + ndx].copy_from_slice(&d.lxx.as_slice()[j * ndx..(j + 1) * ndx]);
        for i in 0..nu {
            q[j * nz + ndx + i] = d.lxu[(j, i)];
        }
    }
    for j in 0..nu {
        q[(ndx + j) * nz + ndx..(ndx + j + 1) * nz].copy_from_slice(&d.luu.as_slice()[j * nu..(j + 1) * nu]);
    }
    gemm_nn::<A>(q, nw.fxfut.as_slice(), nw.w.as_slice(), nz, ndx, nz, 1.0, true);
    let qv = nw.qv.as_mut_slice();
    qv[..ndx].copy_from_slice(d.lx.as_slice());
    qv[ndx..].copy_from_slice(d.lu.as_slice());
    for p in 0..ndx {
        axpy::<A>(qv, vx1[p], &nw.fxfut.as_slice()[p * nz..(p + 1) * nz]);
    }
    for i in 0..nu {
        for j in 0..ndx {
            nw.qxu[(j, i)] = nw.q[(ndx + i, j)];
        }
    }
}
dispatch!(
    q_function,
    fn(nw: &mut NodeWork, d: &ActionData, vx1: &DVector<f64>, vxx1: &DMatrix<f64>) -> (),
    q_function_generic
);

/// Unconstrained gains: Cholesky of `Quu + shift·I`, then `[K k]ᵀ = [Qux | Qu]ᵀ Quu⁻¹` into
/// `kfb`/`kff`. Returns false when `Quu + shift·I` is not positive definite.
#[inline(always)]
fn unconstrained_gains_generic<A: Arith>(
    nw: &mut NodeWork,
    shift: f64,
    kfb: &mut DMatrix<f64>,
    kff: &mut DVector<f64>,
) -> bool {
    let (nu, ndx) = (nw.nu, nw.qxu.nrows());
    for j in 0..nu {
        for i in j..nu {
            nw.quu[(i, j)] = nw.q[(ndx + i, ndx + j)];
        }
        nw.quu[(j, j)] += shift;
    }
    if !cholesky::<A>(nw.quu.as_mut_slice(), nu) {
        return false;
    }
    let m = ndx + 1;
    for i in 0..nu {
        nw.rt.as_mut_slice()[i * m..i * m + ndx].copy_from_slice(&nw.qxu.as_slice()[i * ndx..(i + 1) * ndx]);
        nw.rt[(ndx, i)] = nw.qv[ndx + i];
    }
    solve_right_llt::<A>(nw.rt.as_mut_slice(), nw.quu.as_slice(), m, nu);
    for i in 0..nu {
        for j in 0..ndx {
            kfb[(i, j)] = nw.rt[(j, i)];
        }
        kff[i] = nw.rt[(ndx, i)];
    }
    true
}
dispatch!(
    unconstrained_gains,
    fn(nw: &mut NodeWork, shift: f64, kfb: &mut DMatrix<f64>, kff: &mut DVector<f64>) -> bool,
    unconstrained_gains_generic
);

/// `Vxx = Qxx − Qxu·K` (lower triangle, mirrored) `+ preg·I`.
#[inline(always)]
fn value_hessian_generic<A: Arith>(nw: &NodeWork, vxx: &mut DMatrix<f64>, kfb: &DMatrix<f64>, preg: f64) {
    let (ndx, nu) = (vxx.nrows(), nw.nu);
    let nz = ndx + nu;
    let v = vxx.as_mut_slice();
    // column j, rows from the 4-row boundary at or above the diagonal (Q holds the full Qxx there)
    for j in 0..ndx {
        let r0 = j / 4 * 4;
        v[j * ndx + r0..(j + 1) * ndx].copy_from_slice(&nw.q.as_slice()[j * nz + r0..j * nz + ndx]);
        let vj = &mut v[j * ndx + r0..(j + 1) * ndx];
        for p in 0..nu {
            axpy::<A>(vj, -kfb[(p, j)], &nw.qxu.as_slice()[p * ndx + r0..(p + 1) * ndx]);
        }
    }
    symmetrize_from_lower(vxx);
    for i in 0..ndx {
        vxx[(i, i)] += preg;
    }
}
dispatch!(
    value_hessian,
    fn(nw: &NodeWork, vxx: &mut DMatrix<f64>, kfb: &DMatrix<f64>, preg: f64) -> (),
    value_hessian_generic
);

/// Box gains: `δu* = argmin ½δuᵀH δu + Quᵀδu` over `lb − ū ≤ δu ≤ ub − ū` with
/// `H = Quu + shift·I`, `k = −δu*`, `K_f = H_ff⁻¹ Qux_f` on the free rows and 0 on the clamped ones.
#[allow(clippy::too_many_arguments)]
fn box_gains(
    nw: &mut NodeWork,
    qp: &mut crate::box_qp::BoxQp,
    shift: f64,
    u: &DVector<f64>,
    bounds: &ControlBounds,
    kfb: &mut DMatrix<f64>,
    kff: &mut DVector<f64>,
    opt: &SolverOptions,
) -> bool {
    let (nu, ndx) = (nw.nu, nw.qxu.nrows());
    for j in 0..nu {
        for i in j..nu {
            nw.quu[(i, j)] = nw.q[(ndx + i, ndx + j)];
        }
        nw.quu[(j, j)] += shift;
    }
    symmetrize_from_lower(&mut nw.quu);
    for i in 0..nu {
        nw.lb[i] = bounds.lb()[i] - u[i];
        nw.ub[i] = bounds.ub()[i] - u[i];
        nw.tmp[i] = -kff[i];
    }
    let qu = nw.qv.rows(ndx, nu);
    let res = qp.solve(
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
    for i in 0..nu {
        kff[i] = -nw.tmp[i];
    }
    kfb.fill(0.0);
    let free = qp.free();
    let nf = free.len();
    // `lb` is free scratch now
    for j in 0..ndx {
        for (a, &i) in free.iter().enumerate() {
            nw.lb[a] = nw.qxu[(j, i)];
        }
        qp.solve_free(&mut nw.lb.as_mut_slice()[..nf]);
        for (a, &i) in free.iter().enumerate() {
            kfb[(i, j)] = nw.lb[a];
        }
    }
    true
}

/// The node's quadratic model is trusted when `min diag(Vxx) ≥ −max diag|Qxx|`. With `Quu` positive
/// definite, `Vxx = Qxx − QxuQuu⁻¹Qux` is the Schur complement of `Q`, so it is positive
/// semidefinite whenever `Q` is; a diagonal entry below `−max|Qxx_ii|` means `Q` is strongly
/// indefinite or `Quu` nearly singular (huge gains) and would poison every node upstream.
fn convex_enough(nw: &NodeWork, vxx: &DMatrix<f64>) -> bool {
    let ndx = vxx.nrows();
    let scale = (0..ndx).fold(0.0f64, |m, i| m.max(nw.q[(i, i)].abs()));
    (0..ndx).all(|i| vxx[(i, i)] >= -scale)
}

impl DdpSolver {
    /// Backward pass from the terminal node, with node-local shifts where a node's quadratic
    /// model is not convex (the pass continues from that node instead of restarting).
    pub(crate) fn backward_pass(&mut self) -> Result<Improvement, BackwardFailure> {
        let boxed = self.kind.boxed();
        let preg = self.preg;
        let feasible = self.is_feasible;
        let Self { problem, w, options, .. } = self;
        let Workspace { vx, vxx, fs, nodes, kfb, kff, us, boxqp, ndx, dx, .. } = w;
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
            q_function(nw, problem.running_data(t), vx1, vxx1);
            if !finite(nw.qv.as_slice()) {
                return Err(BackwardFailure::NonFinite(t));
            }
            let bounds = if boxed { problem.running_model(t).control_bounds().filter(|b| b.is_active()) } else { None };
            let mut shift = preg;
            let mut local = 0.0f64;
            loop {
                let ok = match bounds {
                    Some(b) => box_gains(nw, boxqp, shift, &us[t], b, &mut kfb[t], &mut kff[t], options),
                    None => unconstrained_gains(nw, shift, &mut kfb[t], &mut kff[t]),
                };
                if ok {
                    value_hessian(nw, vxx_t, &kfb[t], preg);
                    if convex_enough(nw, vxx_t) {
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
            // Vx = Qx − Qxu k + Kᵀ (H k − Qu)   (the last term vanishes without active bounds)
            vx_t.copy_from(&nw.qv.rows(0, ndx));
            vx_t.gemv(-1.0, &nw.qxu, kk, 1.0);
            let qu_k = nw.qv.rows(ndx, nu).dot(kk);
            let k_quu_k = if bounds.is_some() {
                // quu holds the full shifted Hessian H in the box case
                nw.tmp.gemv(1.0, &nw.quu, kk, 0.0);
                let khk = nw.tmp.dot(kk);
                nw.tmp -= &nw.qv.rows(ndx, nu);
                vx_t.gemv_tr(1.0, kf, &nw.tmp, 1.0);
                khk
            } else {
                // k = H⁻¹Qu, so kᵀHk = Qu·k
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
