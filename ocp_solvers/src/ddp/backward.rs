//! The Riccati backward pass (Gauss–Newton DDP), with the box-QP gains of the box variants.

use super::decoupled::{scatter_gains, split_controls};
use super::workspace::{NodeWork, Workspace, MAX_REGISTER_NU};
use super::DdpSolver;
#[cfg(target_arch = "x86_64")]
use crate::kernels::{avx512_available, q_products_12};
use crate::kernels::{
    cholesky, column_masks, dispatch, for_each_const, gemm, gemm_runs, gemm_sparse, gemv_t_sparse, ldl4, solve_panels,
    solve_right_llt, solve_scalar, symmetrize_from_lower, symmetrize_lower, transpose, Arith, Init, MAX_SPARSE_ROWS,
};
use crate::options::SolverOptions;
use ocp_core::{ActionData, ControlBounds, DMatrix, DVector};

/// `ndx` and `nu` of the size-specialised fast paths inlined in every kernel (the force nodes of
/// the linear and non-linear OCPs, the benchmark LQR).
pub(super) const FAST: usize = 12;

/// The coupled controls of a trot node (two stance feet of [`FAST`] controls): fast paths of
/// their own after the decoupled swing-foot forces are removed.
const HALF: usize = 6;

/// Smallest state size at which the backward pass removes decoupled controls: the work saved
/// (the gains' panels and `Vxx`, `∝ ndx²` per removed control) must beat gathering the blocks and
/// scattering the gains (`∝ ndx·nu`). Measured on the quadruped's trot nodes (same-run A/B, 3000
/// iterations): at 12 states −3 % (linear) and +3.5 % (non-linear), at 20 and 21 −4 % and −8 %.
const MIN_REDUCED_STATES: usize = 16;

/// State sizes of the force nodes with footholds (20) and with footholds and Δt (21), `nu = 12`:
/// constant-size copies of the kernels, each [`hardware_copies`] function of its own.
pub(super) const WIDE: [usize; 2] = [20, 21];

/// For each node shape `(N, M)` of [`COPIES`] (and each state size `N` of [`WIDE`] for the gap
/// terms), a copy `$copy::<N, M>` of a kernel with the constants `N` states and `M` controls,
/// compiled with AVX2 + FMA on [`Fused`] registers and marked `#[inline(never)]`: inlined into the
/// dispatcher with the other sizes, the large kernels (`Q` products, gains) took the optimiser
/// minutes per copy over the one giant function (the small ones get inlined anyway, harmlessly).
///
/// # Safety
/// The copies may only run where AVX2, FMA, POPCNT and BMI1/2 are available (inside a
/// [`dispatch`]ed `Fused` path).
macro_rules! hardware_copies {
    ($copy:ident, fn($($arg:ident: $ty:ty),*) -> $ret:ty, |$n:ident, $m:ident| $body:expr) => {
        #[cfg(target_arch = "x86_64")]
        #[target_feature(enable = "avx2,fma,popcnt,bmi1,bmi2")]
        #[inline(never)]
        unsafe fn $copy<const N: usize, const M: usize>($($arg: $ty),*) -> $ret {
            type A = crate::kernels::Fused;
            let ($n, $m) = (N, M);
            $body
        }
    };
}

/// Node shapes `(ndx, nu)` with [`hardware_copies`]: the force nodes with footholds (and Δt), and
/// their coupled controls in a trot (two stance feet, see [`super::decoupled`]).
const COPIES: [(usize, usize); 4] = [(WIDE[0], FAST), (WIDE[1], FAST), (WIDE[0], HALF), (WIDE[1], HALF)];

/// Runs the [`hardware_copies`] copy `$copy` for the node shape `($ndx, $nu)` when it is one of
/// [`COPIES`] (or for the state size `$ndx` when it is one of [`WIDE`], without a control count:
/// the gap terms have none) and `$A` holds hardware registers (returning its result from the
/// caller).
macro_rules! run_wide_copy {
    ($A:ty, $ndx:expr, $nu:expr, $copy:ident($($arg:expr),*)) => {
        #[cfg(target_arch = "x86_64")]
        if <$A>::HARDWARE {
            // SAFETY: `$A` is `Fused`, whose kernels only run once AVX2 and FMA were detected
            unsafe {
                let shape = ($ndx, $nu);
                if shape == COPIES[0] {
                    return $copy::<{ COPIES[0].0 }, { COPIES[0].1 }>($($arg),*);
                } else if shape == COPIES[1] {
                    return $copy::<{ COPIES[1].0 }, { COPIES[1].1 }>($($arg),*);
                } else if shape == COPIES[2] {
                    return $copy::<{ COPIES[2].0 }, { COPIES[2].1 }>($($arg),*);
                } else if shape == COPIES[3] {
                    return $copy::<{ COPIES[3].0 }, { COPIES[3].1 }>($($arg),*);
                }
            }
        }
    };
    ($A:ty, $ndx:expr, $copy:ident($($arg:expr),*)) => {
        #[cfg(target_arch = "x86_64")]
        if <$A>::HARDWARE && WIDE.contains(&$ndx) {
            // SAFETY: `$A` is `Fused`, whose kernels only run once AVX2 and FMA were detected
            return unsafe {
                if $ndx == WIDE[0] { $copy::<{ WIDE[0] }, 0>($($arg),*) } else { $copy::<{ WIDE[1] }, 0>($($arg),*) }
            };
        }
    };
}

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

/// True when every entry of `a` and `b` is finite: `0·x` is ±0 for finite `x` and NaN for ±∞
/// and NaN, accumulated on 4-lane registers (no early exit: the vectors are short).
#[inline(always)]
fn finite_generic<A: Arith>(a: &[f64], b: &[f64]) -> bool {
    // four independent accumulators: the test is latency-bound otherwise
    let z = A::splat(0.0);
    let mut acc = [z; 4];
    let mut tail = 0.0;
    for v in [a, b] {
        let mut blocks = v.chunks_exact(16);
        for c in &mut blocks {
            for (g, ag) in acc.iter_mut().enumerate() {
                *ag = A::fmadd(z, A::load(&c[4 * g..]), *ag);
            }
        }
        let mut chunks = blocks.remainder().chunks_exact(4);
        for c in &mut chunks {
            acc[0] = A::fmadd(z, A::load(c), acc[0]);
        }
        tail = chunks.remainder().iter().fold(tail, |s, x| A::madd(0.0, *x, s));
    }
    let mut sum = 0.0;
    for ag in acc {
        let mut lanes = [0.0; 4];
        A::store(&mut lanes, ag);
        sum += (lanes[0] + lanes[1]) + (lanes[2] + lanes[3]);
    }
    sum + tail == 0.0
}
dispatch!(finite2, fn(a: &[f64], b: &[f64]) -> bool, finite_generic);

/// True when every entry of `v` is finite.
fn finite(v: &[f64]) -> bool {
    finite2(v, &[])
}

/// The derivative blocks of a node read by its Riccati step, column-major: the node's own data,
/// or its coupled controls only (gathered by [`super::decoupled::DecoupledControls`]).
#[derive(Clone, Copy)]
pub(crate) struct NodeBlocks<'a> {
    pub fx: &'a [f64],
    pub fu: &'a [f64],
    pub lx: &'a [f64],
    pub lu: &'a [f64],
    pub lxx: &'a [f64],
    pub lxu: &'a [f64],
    pub luu: &'a [f64],
}

impl<'a> NodeBlocks<'a> {
    /// The blocks of a node's data.
    pub fn of(d: &'a ActionData) -> Self {
        Self {
            fx: d.fx.as_slice(),
            fu: d.fu.as_slice(),
            lx: d.lx.as_slice(),
            lu: d.lu.as_slice(),
            lxx: d.lxx.as_slice(),
            lxu: d.lxu.as_slice(),
            luu: d.luu.as_slice(),
        }
    }
}

/// Where the sparsity masks of `Fu` come from in [`q_function`].
#[derive(Clone, Copy, PartialEq, Eq)]
pub(crate) enum FuMasks {
    /// Found by `q_function` (when the state size allows masks).
    Compute,
    /// Already in `masks[ndx..ndx + nu]`.
    Given,
    /// Given, for the coupled controls of a node with decoupled ones: the products take the
    /// sparse form, as they would over the whole node (whose `Fu` has zero columns).
    Reduced,
}

/// `W = V'xx·[Fx Fu]`, `Q = L + [Fx Fu]ᵀW` (lower triangles of `Qxx`, `Quu` and the full `Qxu`
/// block, leading dimension `ndx + nu`) and `[Qx; Qu] = [Lx; Lu] + [Fx Fu]ᵀV'x`.
#[inline(always)]
fn q_function_generic<A: Arith>(
    nw: &mut NodeWork,
    d: &NodeBlocks,
    fu_masks: FuMasks,
    vx1: &DVector<f64>,
    vxx1: &DMatrix<f64>,
) {
    let (ndx, nu) = (d.lx.len(), d.lu.len());
    // the sizes of the quadruped's OCPs: constant sizes through the inlined kernels
    if ndx == FAST && nu == FAST {
        return q_function_sized::<A>(nw, d, fu_masks, vx1, vxx1, FAST, FAST);
    }
    run_wide_copy!(A, ndx, nu, q_function_wide(nw, d, fu_masks, vx1, vxx1));
    q_function_sized::<A>(nw, d, fu_masks, vx1, vxx1, ndx, nu);
}

hardware_copies!(
    q_function_wide,
    fn(nw: &mut NodeWork, d: &NodeBlocks, fu_masks: FuMasks, vx1: &DVector<f64>, vxx1: &DMatrix<f64>) -> (),
    |n, m| q_function_sized::<A>(nw, d, fu_masks, vx1, vxx1, n, m)
);

/// [`q_function_generic`] with `ndx = d.lx.len()` and `nu = d.lu.len()` passed in (constants in
/// the fast path; every slice is length-checked by the kernels).
#[inline(always)]
fn q_function_sized<A: Arith>(
    nw: &mut NodeWork,
    d: &NodeBlocks,
    fu_masks: FuMasks,
    vx1: &DVector<f64>,
    vxx1: &DMatrix<f64>,
    ndx: usize,
    nu: usize,
) {
    debug_assert!(ndx == d.lx.len() && nu == d.lu.len());
    let nz = ndx + nu;
    let (fx, fu) = (d.fx, d.fu);
    // the exact zeros of the Jacobians, found afresh at each pass (a node's structure may change
    // with its model): sparse products when they pay (not below 8 states, where the dense
    // products cost about as much as finding the zeros)
    if (8..=MAX_SPARSE_ROWS).contains(&ndx) {
        let masks = &mut nw.masks;
        let nnx = column_masks::<A>(fx, ndx, ndx, masks);
        let nnu = match fu_masks {
            FuMasks::Compute => column_masks::<A>(fu, ndx, nu, &mut masks[ndx..]),
            _ => masks[ndx..nz].iter().map(|m| m.count_ones() as usize).sum(),
        };
        let form = |nnz: usize, cols: usize, masks: &[u64]| {
            if SPARSE_DENSITY * nnz <= ndx * cols {
                Form::Sparse
            } else if masks.contains(&0) {
                Form::Runs
            } else {
                Form::Dense
            }
        };
        let (fx_form, mut fu_form) = (form(nnx, ndx, &masks[..ndx]), form(nnu, nu, &masks[ndx..nz]));
        if fu_masks == FuMasks::Reduced && fu_form == Form::Dense {
            fu_form = Form::Runs;
        }
        if fx_form != Form::Dense || fu_form != Form::Dense {
            q_function_sparse::<A>(nw, d, vx1, vxx1, ndx, nu, fx_form, fu_form);
            return;
        }
    }
    q_function_dense::<A>(nw, d, vx1, vxx1, ndx, nu);
}

/// The dense products of [`q_function_sized`].
#[inline(always)]
fn q_function_dense<A: Arith>(
    nw: &mut NodeWork,
    d: &NodeBlocks,
    vx1: &DVector<f64>,
    vxx1: &DMatrix<f64>,
    ndx: usize,
    nu: usize,
) {
    let nz = ndx + nu;
    let (fx, fu, v) = (d.fx, d.fu, vxx1.as_slice());
    let w = nw.w.as_mut_slice();
    // [Fx Fu]ᵀ, so that Q = L + [Fx Fu]ᵀ W runs in column (axpy) form
    let ft = nw.fxfut.as_mut_slice();
    transpose::<A>(ft, nz, fx, ndx, ndx, ndx);
    transpose::<A>(&mut ft[ndx..], nz, fu, ndx, ndx, nu);
    let ft = nw.fxfut.as_slice();
    let q = nw.q.as_mut_slice();
    let qv = &mut nw.qv.as_mut_slice()[..nz];
    qv[..ndx].copy_from_slice(d.lx);
    qv[ndx..].copy_from_slice(d.lu);
    gemm::<A>(qv, nz, Init::Acc, ft, nz, vx1.as_slice(), ndx, nz, ndx, 1, 1.0, false);
    #[cfg(target_arch = "x86_64")]
    if A::HARDWARE && ndx == FAST && nu == FAST && avx512_available() {
        // SAFETY: AVX-512F is available (checked)
        unsafe { q_products_12(q, w, ft, v, d.lxx, d.lxu, d.luu) };
        return;
    }
    q_products_dense::<A>(q, w, ft, [fx, fu, v], [d.lxx, d.lxu, d.luu], ndx, nu);
}

/// `W = V'xx·[Fx Fu]` into `w` (`ndx × nz`), then `Qxu`, the lower parts of `Quu` and `Qxx` of
/// `Q = L + [Fx Fu]ᵀ·W` into the `nz × nz` `q`, for `ft = [Fx Fu]ᵀ` and `L`'s blocks
/// `[Lxx, Lxu, Luu]` (the 4-lane products of [`q_function_dense`]).
#[inline(always)]
fn q_products_dense<A: Arith>(
    q: &mut [f64],
    w: &mut [f64],
    ft: &[f64],
    [fx, fu, v]: [&[f64]; 3],
    [lxx, lxu, luu]: [&[f64]; 3],
    ndx: usize,
    nu: usize,
) {
    let nz = ndx + nu;
    let (wx, wu) = w.split_at_mut(ndx * ndx);
    // control columns first: the gains only need them (and Qu)
    gemm::<A>(wu, ndx, Init::Zero, v, ndx, fu, ndx, ndx, ndx, nu, 1.0, false);
    gemm::<A>(&mut q[ndx * nz..], nz, Init::From(lxu, ndx), ft, nz, wu, ndx, ndx, ndx, nu, 1.0, false);
    gemm::<A>(&mut q[ndx * nz + ndx..], nz, Init::From(luu, nu), &ft[ndx..], nz, wu, ndx, nu, ndx, nu, 1.0, true);
    gemm::<A>(wx, ndx, Init::Zero, v, ndx, fx, ndx, ndx, ndx, ndx, 1.0, false);
    gemm::<A>(q, nz, Init::From(lxx, ndx), ft, nz, wx, ndx, ndx, ndx, ndx, 1.0, true);
}
/// A Jacobian at most `1/SPARSE_DENSITY` nonzero takes the entry-by-entry products.
const SPARSE_DENSITY: usize = 4;

/// How a product with a Jacobian on the right is formed.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Form {
    /// Entry by entry over the nonzeros of each column ([`gemm_sparse`]).
    Sparse,
    /// Dense over the runs of nonzero columns ([`gemm_runs`]).
    Runs,
    /// Dense.
    Dense,
}

/// [`q_function_sized`] skipping the exact zeros of `[Fx Fu]` (column masks in `nw.masks`):
/// `W = V'xx·[Fx Fu]`, `Wᵀ` by register transposes, then `Q = L + Wᵀ·[Fx Fu]` (`= [Fx Fu]ᵀ V'xx
/// [Fx Fu]`, `V'xx` symmetric) and `[Qx; Qu] = [Lx; Lu] + [Fx Fu]ᵀ V'x`, every product with the
/// Jacobian on the right, in the [`Form`] chosen for each of `Fx` and `Fu` (a dense `Fx` of a
/// node whose `Fu` has zero columns takes [`gemm_runs`], which is dense for it).
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn q_function_sparse<A: Arith>(
    nw: &mut NodeWork,
    d: &NodeBlocks,
    vx1: &DVector<f64>,
    vxx1: &DMatrix<f64>,
    ndx: usize,
    nu: usize,
    fx_form: Form,
    fu_form: Form,
) {
    let nz = ndx + nu;
    let (fx, fu, v) = (d.fx, d.fu, vxx1.as_slice());
    let (mx, mu) = nw.masks.split_at(ndx);
    // (no function pointer: it would not inherit the caller's target features)
    macro_rules! product {
        ($form:expr; $($arg:expr),*) => {
            if $form == Form::Sparse { gemm_sparse::<A>($($arg),*) } else { gemm_runs::<A>($($arg),*) }
        };
    }
    let w = nw.w.as_mut_slice();
    product!(fx_form; w, ndx, Init::Zero, v, ndx, fx, ndx, mx, ndx, ndx, ndx, false);
    product!(fu_form; &mut w[ndx * ndx..], ndx, Init::Zero, v, ndx, fu, ndx, mu, ndx, ndx, nu, false);
    let wt = nw.fxfut.as_mut_slice();
    transpose::<A>(wt, nz, w, ndx, ndx, nz);
    let (wt, q) = (nw.fxfut.as_slice(), nw.q.as_mut_slice());
    product!(fx_form; q, nz, Init::From(d.lxx, ndx), wt, nz, fx, ndx, mx, ndx, ndx, ndx, true);
    let qu = &mut q[ndx * nz..];
    product!(fu_form; qu, nz, Init::From(d.lxu, ndx), wt, nz, fu, ndx, mu, ndx, ndx, nu, false);
    let (quu, wtu) = (&mut qu[ndx..], &wt[ndx..]);
    product!(fu_form; quu, nz, Init::From(d.luu, nu), wtu, nz, fu, ndx, mu, nu, ndx, nu, true);
    let (qx, qu) = nw.qv.as_mut_slice()[..nz].split_at_mut(ndx);
    gemv_t_sparse::<A>(qx, d.lx, fx, ndx, mx, vx1.as_slice());
    gemv_t_sparse::<A>(qu, d.lu, fu, ndx, mu, vx1.as_slice());
}

dispatch!(
    q_function,
    fn(nw: &mut NodeWork, d: &NodeBlocks, fu_masks: FuMasks, vx1: &DVector<f64>, vxx1: &DMatrix<f64>) -> (),
    q_function_generic
);

/// Register-panel gains for `nu` padded to `C`: `LDLᵀ` of the padded `Quu + shift·I`, then
/// each 4-row panel of `[Qxu; Quᵀ]·Quu⁻¹ = [K k]ᵀ` solved in registers and stored transposed
/// (`K` is `nu × ndx`, column-major).
#[inline(always)]
fn panel_gains<A: Arith, const C: usize>(
    nw: &mut NodeWork,
    shift: f64,
    kfb: &mut [f64],
    kff: &mut [f64],
    ndx: usize,
    nu: usize,
) -> bool {
    let nz = ndx + nu;
    let q = nw.q.as_slice();
    let l = &mut nw.llt.as_mut_slice()[..C * C];
    if nu == C {
        // whole columns (the strict upper triangle is scratch for `ldl4` and unread by the
        // panel solve): constant-length copies
        for j in 0..C {
            let src = &q[(ndx + j) * nz + ndx..(ndx + j) * nz + ndx + C];
            l[j * C..(j + 1) * C].copy_from_slice(src);
            l[j * C + j] += shift;
        }
    }
    for j in 0..C {
        if nu == C {
            break;
        }
        let col = &mut l[j * C..(j + 1) * C];
        if j < nu {
            col[j..nu].copy_from_slice(&q[(ndx + j) * nz + ndx + j..(ndx + j) * nz + nz]);
            col[j] += shift;
            col[nu..].iter_mut().for_each(|a| *a = 0.0);
        } else {
            col[j..].iter_mut().for_each(|a| *a = 0.0);
            col[j] = 1.0;
        }
    }
    if !ldl4::<A>(l, C) {
        return false;
    }
    let l = &nw.llt.as_slice()[..C * C];
    let kff = &mut kff[..nu];
    assert!(q.len() >= nz * nz && kfb.len() >= nu * ndx);
    // with ndx a multiple of 4, `k` would be a padded panel of its own (a quarter of its lanes
    // used): solve it on scalars instead, first (a long serial chain of few instructions, which
    // the panels of K overlap)
    let m = if ndx.is_multiple_of(4) {
        let mut y = [0.0; C];
        y[..nu].copy_from_slice(&nw.qv.as_slice()[ndx..nz]);
        solve_scalar::<A, C>(&mut y, l);
        kff.copy_from_slice(&y[..nu]);
        ndx
    } else {
        ndx + 1
    };
    for r in (0..m).step_by(4) {
        // rows r..r+4 of B = [Qxu; Quᵀ] (zero beyond), column i
        // (constant trip counts and indices throughout: `y` must stay in registers)
        let mut y = [[A::splat(0.0); C]];
        let y = &mut y[0];
        if r + 4 <= ndx {
            for i in 0..C {
                if i < nu {
                    // SAFETY: rows r..r + 4 ≤ ndx of column ndx + i < nz of the nz × nz `q`
                    // (length checked at entry)
                    y[i] = unsafe { A::loadp(q.as_ptr().add((ndx + i) * nz + r)) };
                }
            }
        } else if r == ndx {
            // the padded panel of `k` alone: [Quᵢ 0 0 0]
            for i in 0..C {
                if i < nu {
                    y[i] = A::load(&[nw.qv[ndx + i], 0.0, 0.0, 0.0]);
                }
            }
        } else {
            for i in 0..C {
                if i < nu {
                    let qi = &q[(ndx + i) * nz..(ndx + i) * nz + ndx];
                    let mut b = [0.0; 4];
                    for (a, ba) in b.iter_mut().enumerate() {
                        if r + a < ndx {
                            *ba = qi[r + a];
                        } else if r + a == ndx {
                            *ba = nw.qv[ndx + i];
                        }
                    }
                    y[i] = A::load(&b);
                }
            }
        }
        solve_panels::<A, C, 1>(std::array::from_mut(y), l);
        if r + 4 <= ndx && nu == C {
            // a full panel of K: four columns r..r+4 of the nu × ndx `kfb`, rows in 4-blocks
            let kp = kfb.as_mut_ptr();
            for_each_const!(G in [0 4 8 12 16 20] {
                if G < C {
                    let t = A::transpose4([y[G], y[G + 1], y[G + 2], y[G + 3]]);
                    for (a, ta) in t.into_iter().enumerate() {
                        // SAFETY: column r + a < ndx, rows G..G + 4 ≤ C = nu of the nu × ndx
                        // `kfb` (length checked at entry)
                        unsafe { A::storep(kp.add((r + a) * nu + G), ta) };
                    }
                }
            });
            continue;
        }
        for_each_const!(G in [0 4 8 12 16 20] {
            if G < C {
                // t[a] = K[G..G+4, r+a] (k for r + a = ndx)
                let t = A::transpose4([y[G], y[G + 1], y[G + 2], y[G + 3]]);
                for (a, ta) in t.into_iter().enumerate() {
                    let dst = match r + a {
                        col if col < ndx => &mut kfb[col * nu..(col + 1) * nu],
                        col if col == ndx => &mut *kff,
                        _ => break,
                    };
                    if G + 4 <= nu {
                        A::store(&mut dst[G..], ta);
                    } else {
                        let mut tmp = [0.0; 4];
                        A::store(&mut tmp, ta);
                        dst[G..].copy_from_slice(&tmp[..nu - G]);
                    }
                }
            }
        });
    }
    true
}

/// Column-kernel gains for large `nu` (the node's own, never a reduced one): Cholesky of
/// `Quu + shift·I` and `[K k]ᵀ` by `solve_right_llt`.
#[inline(always)]
fn column_gains<A: Arith>(nw: &mut NodeWork, shift: f64, kfb: &mut [f64], kff: &mut [f64]) -> bool {
    let (nu, ndx) = (nw.nu, nw.q.nrows() - nw.nu);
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
        let qxu_i = &nw.q.as_slice()[(ndx + i) * (ndx + nu)..(ndx + i) * (ndx + nu) + ndx];
        nw.rt.as_mut_slice()[i * m..i * m + ndx].copy_from_slice(qxu_i);
        nw.rt[(ndx, i)] = nw.qv[ndx + i];
    }
    solve_right_llt::<A>(nw.rt.as_mut_slice(), nw.quu.as_slice(), m, nu);
    for i in 0..nu {
        for j in 0..ndx {
            kfb[j * nu + i] = nw.rt[(j, i)];
        }
        kff[i] = nw.rt[(ndx, i)];
    }
    true
}

/// Unconstrained gains of the `Q` formed over `ndx` states and `nu` controls: `LDLᵀ` of
/// `Quu + shift·I`, then `[K k]ᵀ = [Qxu; Quᵀ] Quu⁻¹` into `kfb` (`nu × ndx`) and `kff`.
/// Returns false when `Quu + shift·I` is not positive definite.
#[inline(always)]
fn unconstrained_gains_generic<A: Arith>(
    nw: &mut NodeWork,
    ndx: usize,
    nu: usize,
    shift: f64,
    kfb: &mut [f64],
    kff: &mut [f64],
) -> bool {
    match nu.div_ceil(4) * 4 {
        _ if nu > MAX_REGISTER_NU => column_gains::<A>(nw, shift, kfb, kff),
        0 => true,
        // the fast paths: constant sizes
        12 if nu == FAST && ndx == FAST => panel_gains::<A, 12>(nw, shift, kfb, kff, FAST, FAST),
        8 | 12 if COPIES.contains(&(ndx, nu)) => {
            run_wide_copy!(A, ndx, nu, panel_gains_wide(nw, shift, kfb, kff));
            if nu == HALF {
                panel_gains::<A, 8>(nw, shift, kfb, kff, ndx, nu)
            } else {
                panel_gains::<A, 12>(nw, shift, kfb, kff, ndx, nu)
            }
        }
        4 => panel_gains::<A, 4>(nw, shift, kfb, kff, ndx, nu),
        8 => panel_gains::<A, 8>(nw, shift, kfb, kff, ndx, nu),
        12 => panel_gains::<A, 12>(nw, shift, kfb, kff, ndx, nu),
        16 => panel_gains::<A, 16>(nw, shift, kfb, kff, ndx, nu),
        20 => panel_gains::<A, 20>(nw, shift, kfb, kff, ndx, nu),
        _ => panel_gains::<A, 24>(nw, shift, kfb, kff, ndx, nu),
    }
}
hardware_copies!(
    panel_gains_wide,
    fn(nw: &mut NodeWork, shift: f64, kfb: &mut [f64], kff: &mut [f64]) -> bool,
    |n, m| if m == HALF {
        panel_gains::<A, 8>(nw, shift, kfb, kff, n, m)
    } else {
        panel_gains::<A, 12>(nw, shift, kfb, kff, n, m)
    }
);
dispatch!(
    unconstrained_gains,
    fn(nw: &mut NodeWork, ndx: usize, nu: usize, shift: f64, kfb: &mut [f64], kff: &mut [f64]) -> bool,
    unconstrained_gains_generic
);

/// `Vxx = Qxx − Qxu·K` (lower triangle, mirrored) `+ preg·I` for the `Q` formed over `nu`
/// controls (`K`: `nu × ndx`).
#[inline(always)]
fn value_hessian_generic<A: Arith>(nw: &NodeWork, nu: usize, vxx: &mut DMatrix<f64>, kfb: &[f64], preg: f64) {
    if vxx.nrows() == FAST && nu == FAST {
        return value_hessian_sized::<A>(nw, vxx, kfb, preg, FAST, FAST);
    }
    run_wide_copy!(A, vxx.nrows(), nu, value_hessian_wide(nw, vxx, kfb, preg));
    value_hessian_sized::<A>(nw, vxx, kfb, preg, vxx.nrows(), nu);
}

hardware_copies!(
    value_hessian_wide,
    fn(nw: &NodeWork, vxx: &mut DMatrix<f64>, kfb: &[f64], preg: f64) -> (),
    |n, m| value_hessian_sized::<A>(nw, vxx, kfb, preg, n, m)
);

/// [`value_hessian_generic`] with the sizes passed in (constants in the fast path).
#[inline(always)]
fn value_hessian_sized<A: Arith>(nw: &NodeWork, vxx: &mut DMatrix<f64>, kfb: &[f64], preg: f64, ndx: usize, nu: usize) {
    let nz = ndx + nu;
    let q = nw.q.as_slice();
    let v = vxx.as_mut_slice();
    gemm::<A>(v, ndx, Init::From(q, nz), &q[ndx * nz..], nz, kfb, nu, ndx, nu, ndx, -1.0, true);
    symmetrize_lower::<A>(v, ndx);
    for i in 0..ndx {
        v[i * ndx + i] += preg;
    }
}
dispatch!(
    value_hessian,
    fn(nw: &NodeWork, nu: usize, vxx: &mut DMatrix<f64>, kfb: &[f64], preg: f64) -> (),
    value_hessian_generic
);

/// `Vx = Qx − Qxu·k` for the `Q` formed over `nu = kff.len()` controls; returns `Qu·k`.
#[inline(always)]
fn value_gradient_generic<A: Arith>(nw: &NodeWork, vx: &mut DVector<f64>, kff: &[f64]) -> f64 {
    if vx.len() == FAST && kff.len() == FAST {
        return value_gradient_sized::<A>(nw, vx, kff, FAST, FAST);
    }
    run_wide_copy!(A, vx.len(), kff.len(), value_gradient_wide(nw, vx, kff));
    value_gradient_sized::<A>(nw, vx, kff, vx.len(), kff.len())
}

hardware_copies!(value_gradient_wide, fn(nw: &NodeWork, vx: &mut DVector<f64>, kff: &[f64]) -> f64, |n, m| {
    value_gradient_sized::<A>(nw, vx, kff, n, m)
});

/// [`value_gradient_generic`] with the sizes passed in (constants in the fast path).
#[inline(always)]
fn value_gradient_sized<A: Arith>(nw: &NodeWork, vx: &mut DVector<f64>, kff: &[f64], ndx: usize, nu: usize) -> f64 {
    let nz = ndx + nu;
    let (q, qv) = (nw.q.as_slice(), nw.qv.as_slice());
    gemm::<A>(vx.as_mut_slice(), ndx, Init::From(qv, nz), &q[ndx * nz..], nz, kff, nu, ndx, nu, 1, -1.0, false);
    qv[ndx..nz].iter().zip(kff).fold(0.0, |s, (a, b)| A::madd(*a, *b, s))
}
dispatch!(value_gradient, fn(nw: &NodeWork, vx: &mut DVector<f64>, kff: &[f64]) -> f64, value_gradient_generic);

/// The gap terms of a node: `dx = Vxx·f`, `Vx += dx`; returns `(Vx·f, fᵀVxx f)` (with the updated
/// `Vx`).
#[inline(always)]
fn gap_terms_generic<A: Arith>(
    vx: &mut DVector<f64>,
    vxx: &DMatrix<f64>,
    f: &DVector<f64>,
    dx: &mut DVector<f64>,
) -> (f64, f64) {
    run_wide_copy!(A, vx.len(), gap_terms_wide(vx, vxx, f, dx));
    if vx.len() == FAST {
        gap_terms_sized::<A>(vx, vxx, f, dx, FAST)
    } else {
        gap_terms_sized::<A>(vx, vxx, f, dx, vx.len())
    }
}

hardware_copies!(
    gap_terms_wide,
    fn(vx: &mut DVector<f64>, vxx: &DMatrix<f64>, f: &DVector<f64>, dx: &mut DVector<f64>) -> (f64, f64),
    |n, _m| gap_terms_sized::<A>(vx, vxx, f, dx, n)
);

/// [`gap_terms_generic`] with the size passed in (a constant in the fast path).
#[inline(always)]
fn gap_terms_sized<A: Arith>(
    vx: &mut DVector<f64>,
    vxx: &DMatrix<f64>,
    f: &DVector<f64>,
    dx: &mut DVector<f64>,
    n: usize,
) -> (f64, f64) {
    gemm::<A>(dx.as_mut_slice(), n, Init::Zero, vxx.as_slice(), n, f.as_slice(), n, n, n, 1, 1.0, false);
    let (mut vf, mut fvf) = (0.0, 0.0);
    for ((v, &d), &fi) in vx.as_mut_slice().iter_mut().zip(dx.as_slice()).zip(f.as_slice()) {
        *v += d;
        vf = A::madd(*v, fi, vf);
        fvf = A::madd(fi, d, fvf);
    }
    (vf, fvf)
}
dispatch!(
    gap_terms,
    fn(vx: &mut DVector<f64>, vxx: &DMatrix<f64>, f: &DVector<f64>, dx: &mut DVector<f64>) -> (f64, f64),
    gap_terms_generic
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
    let (nu, ndx) = (nw.nu, nw.q.nrows() - nw.nu);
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
            nw.lb[a] = nw.q[(j, ndx + i)];
        }
        qp.solve_free(&mut nw.lb.as_mut_slice()[..nf]);
        for (a, &i) in free.iter().enumerate() {
            kfb[(i, j)] = nw.lb[a];
        }
    }
    true
}

/// The node's quadratic model is trusted when the reduction `r_i = (Qxu Quu⁻¹ Qux)_ii` of every
/// diagonal entry of `Vxx = Qxx − Qxu Quu⁻¹ Qux` stays below `max(Qxx_ii, 0) + max_j |Qxx_jj|`,
/// i.e. `Vxx_ii ≥ min(Qxx_ii, 0) − max_j |Qxx_jj|`. With `Quu` positive definite `r_i ≥ 0`, and a
/// reduction far beyond the scale of `Qxx` means `Quu` is nearly singular (huge gains) and would
/// poison every node upstream; a `Qxx` that is itself negative (a non-convex state cost, e.g. a
/// hinge penalty) is left alone, since shifting `Quu` cannot change it.
fn convex_enough(nw: &NodeWork, nu: usize, vxx: &DMatrix<f64>, preg: f64) -> bool {
    let ndx = vxx.nrows();
    let nz = ndx + nu;
    // the diagonals of Qxx (the leading block of the nz × nz `q`) and of Vxx
    let (q, v) = (nw.q.as_slice(), vxx.as_slice());
    assert!(q.len() >= nz * nz && v.len() == ndx * ndx);
    // SAFETY: i·(nz + 1) < nz² and i·(ndx + 1) < ndx² for i < ndx ≤ nz (lengths asserted)
    let qd = |i: usize| unsafe { *q.get_unchecked(i * (nz + 1)) };
    let vd = |i: usize| unsafe { *v.get_unchecked(i * (ndx + 1)) };
    // `max`/`min` by comparisons (NaN ignored, as `f64::max`/`f64::min` do)
    let scale = (0..ndx).fold(0.0f64, |s, i| if qd(i).abs() > s { qd(i).abs() } else { s });
    // no early exit (the diagonals are short); `&` keeps NaN failing as before
    let mut ok = true;
    for i in 0..ndx {
        let qi = qd(i);
        ok &= vd(i) - preg >= if qi < 0.0 { qi } else { 0.0 } - scale;
    }
    ok
}

impl DdpSolver {
    /// Backward pass from the terminal node, with node-local shifts where a node's quadratic
    /// model is not convex (the pass continues from that node instead of restarting).
    pub(crate) fn backward_pass(&mut self) -> Result<Improvement, BackwardFailure> {
        let boxed = self.kind.boxed();
        let preg = self.preg;
        let feasible = self.is_feasible;
        let Self { problem, w, options, .. } = self;
        let Workspace { vx, vxx, fs, nodes, kfb, kff, us, boxqp, ndx, dx, decoupled, .. } = w;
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
            let (vf, fvf) = gap_terms(&mut vx[t_end], &vxx[t_end], &fs[t_end], dx);
            imp.vx_f += vf;
            imp.f_vxx_f += fvf;
        }
        if !finite2(vx[t_end].as_slice(), vxx[t_end].as_slice()) {
            return Err(BackwardFailure::NonFinite(t_end));
        }

        for t in (0..t_end).rev() {
            let (vnow, vnext) = vx.split_at_mut(t + 1);
            let (vxxnow, vxxnext) = vxx.split_at_mut(t + 1);
            let (vx_t, vx1) = (&mut vnow[t], &vnext[0]);
            let (vxx_t, vxx1) = (&mut vxxnow[t], &vxxnext[0]);
            let nw = &mut nodes[t];
            let nu = nw.nu;
            let d = problem.running_data(t);
            let bounds = if boxed { problem.running_model(t).control_bounds().filter(|b| b.is_active()) } else { None };
            // the controls that drop out of the step (swing-foot forces): Q, the gains and Vxx
            // over the coupled ones only (unconstrained nodes of MIN_REDUCED_STATES or more
            // states, few enough for masks)
            let split =
                bounds.is_none() && nu <= MAX_REGISTER_NU && (MIN_REDUCED_STATES..=MAX_SPARSE_ROWS).contains(&ndx);
            let reduced = split && split_controls(decoupled, &mut nw.masks, d);
            let (blocks, fu_masks) = match (reduced, split) {
                (true, _) => (decoupled.blocks(d), FuMasks::Reduced),
                // the masks of Fu were found by the split
                (false, true) => (NodeBlocks::of(d), FuMasks::Given),
                (false, false) => (NodeBlocks::of(d), FuMasks::Compute),
            };
            // the control count of the step: the coupled ones, or all
            let nq = blocks.lu.len();
            q_function(nw, &blocks, fu_masks, vx1, vxx1);
            if !finite(&nw.qv.as_slice()[..ndx + nq]) {
                return Err(BackwardFailure::NonFinite(t));
            }
            let mut shift = preg;
            let mut local = 0.0f64;
            loop {
                let ok = match bounds {
                    Some(b) => box_gains(nw, boxqp, shift, &us[t], b, &mut kfb[t], &mut kff[t], options),
                    None if reduced => {
                        let (kr, kfr) = (&mut decoupled.kfb[..nq * ndx], &mut decoupled.kff[..nq]);
                        unconstrained_gains(nw, ndx, nq, shift, kr, kfr) && decoupled.pivots_positive(d, shift)
                    }
                    None => unconstrained_gains(nw, ndx, nu, shift, kfb[t].as_mut_slice(), kff[t].as_mut_slice()),
                };
                if ok {
                    let k = if reduced { &decoupled.kfb[..nq * ndx] } else { kfb[t].as_slice() };
                    value_hessian(nw, nq, vxx_t, k, preg);
                    if convex_enough(nw, nq, vxx_t, preg) {
                        break;
                    }
                }
                local = if local == 0.0 { 10.0 * preg.max(options.reg_min) } else { local * options.reg_incfactor };
                shift = preg + local;
                if shift >= options.reg_max || !local.is_finite() {
                    return Err(BackwardFailure::RegularizationLimit(t));
                }
            }
            imp.max_shift = imp.max_shift.max(local);
            // Vx = Qx − Qxu k + Kᵀ (H k − Qu)   (the last term vanishes without active bounds)
            let qu_k = if reduced {
                value_gradient(nw, vx_t, &decoupled.kff[..nq]);
                let qu = &nw.qv.as_slice()[ndx..ndx + nq];
                scatter_gains(decoupled, d, qu, shift, &mut kfb[t], &mut kff[t])
            } else {
                value_gradient(nw, vx_t, kff[t].as_slice())
            };
            let (kf, kk) = (&kfb[t], &kff[t]);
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
                let (vf, fvf) = gap_terms(vx_t, vxx_t, &fs[t], dx);
                imp.vx_f += vf;
                imp.f_vxx_f += fvf;
            }
            // the feed-forward of controls outside the coupled step is not in V: checked here
            if !finite2(vx_t.as_slice(), vxx_t.as_slice()) || !finite2(kff[t].as_slice(), &[]) {
                return Err(BackwardFailure::NonFinite(t));
            }
        }
        Ok(imp)
    }
}

#[cfg(all(test, target_arch = "x86_64"))]
mod tests {
    use super::*;
    use crate::kernels::Fused;

    /// `N` states and `N` controls, `NZ = 2N` rows of `Q`.
    const N: usize = FAST;
    const NZ: usize = 2 * FAST;

    #[target_feature(enable = "avx2,fma")]
    unsafe fn transposed(fx: &[f64], fu: &[f64]) -> Vec<f64> {
        let mut ft = vec![0.0; NZ * N];
        transpose::<Fused>(&mut ft, NZ, fx, N, N, N);
        transpose::<Fused>(&mut ft[N..], NZ, fu, N, N, N);
        ft
    }

    #[target_feature(enable = "avx2,fma")]
    unsafe fn four_lane(q: &mut [f64], w: &mut [f64], ft: &[f64], fv: [&[f64]; 3], l: [&[f64]; 3]) {
        q_products_dense::<Fused>(q, w, ft, fv, l, N, N);
    }

    #[test]
    fn the_avx512_q_products_equal_the_four_lane_ones_bit_for_bit() {
        if !avx512_available() {
            eprintln!("skipped: this CPU has no AVX-512F");
            return;
        }
        let m = |seed: usize| -> Vec<f64> { (0..N * N).map(|i| ((i * 37 + seed * 11) as f64 * 0.173).sin()).collect() };
        let (fx, fu, g) = (m(1), m(2), m(3));
        // an exactly symmetric V'xx, as the pass leaves it
        let mut v = vec![0.0; N * N];
        for j in 0..N {
            for i in 0..N {
                v[j * N + i] = if i >= j { g[j * N + i] } else { g[i * N + j] };
            }
        }
        let (lxx, lxu, luu) = (m(4), m(5), m(6));
        let (mut q4, mut w4) = (vec![f64::NAN; NZ * NZ], vec![0.0; N * NZ]);
        let (mut q8, mut wt) = (vec![f64::NAN; NZ * NZ], vec![0.0; NZ * N]);
        // SAFETY: AVX-512F, AVX2 and FMA are available (checked above)
        unsafe {
            let ft = transposed(&fx, &fu);
            four_lane(&mut q4, &mut w4, &ft, [&fx, &fu, &v], [&lxx, &lxu, &luu]);
            q_products_12(&mut q8, &mut wt, &ft, &v, &lxx, &lxu, &luu);
        }
        let mut compared = 0;
        for (k, (a, b)) in q4.iter().zip(&q8).enumerate() {
            if !a.is_nan() {
                assert_eq!(a.to_bits(), b.to_bits(), "entry ({}, {})", k % NZ, k / NZ);
                compared += 1;
            }
        }
        // every entry of the lower triangles and of Qxu
        assert!(compared >= NZ * (NZ + 1) / 2, "{compared}");
        // and Wᵀ is the transpose of W
        for j in 0..NZ {
            for i in 0..N {
                assert_eq!(wt[i * NZ + j].to_bits(), w4[j * N + i].to_bits());
            }
        }
    }
}
