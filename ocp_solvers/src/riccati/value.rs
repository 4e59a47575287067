//! The node's value function from its `Q` and gains, the gap terms of the infeasible solvers,
//! and the step's finiteness and convexity tests.

use super::factor::StageFactor;
use crate::kernels::{dispatch, gemm, symmetrize_lower, Arith, Init};

/// `Vxx = Qxx − Qxu·K` (lower triangle, mirrored) `+ preg·I` for the `Q` formed over `nu`
/// controls (`K`: `nu × ndx`, `Vxx`: `ndx × ndx`).
#[inline(always)]
fn value_hessian_sized<A: Arith>(f: &StageFactor, vxx: &mut [f64], kfb: &[f64], preg: f64, ndx: usize, nu: usize) {
    let nz = ndx + nu;
    let q = f.q.as_slice();
    gemm::<A>(vxx, ndx, Init::From(q, nz), &q[ndx * nz..], nz, kfb, nu, ndx, nu, ndx, -1.0, true);
    symmetrize_lower::<A>(vxx, ndx);
    for i in 0..ndx {
        vxx[i * ndx + i] += preg;
    }
}
step_kernel!(
    value_hessian,
    value_hessian_fixed,
    fn(f: &StageFactor, vxx: &mut [f64], kfb: &[f64], preg: f64; ndx, nu) -> (),
    value_hessian_sized
);

/// `Vx = Qx − Qxu·k` for the `Q` formed over `nu` controls; returns `Qu·k`.
#[inline(always)]
fn value_gradient_sized<A: Arith>(f: &StageFactor, vx: &mut [f64], kff: &[f64], ndx: usize, nu: usize) -> f64 {
    let nz = ndx + nu;
    let (q, qv) = (f.q.as_slice(), f.qv.as_slice());
    gemm::<A>(vx, ndx, Init::From(qv, nz), &q[ndx * nz..], nz, kff, nu, ndx, nu, 1, -1.0, false);
    qv[ndx..nz].iter().zip(kff).fold(0.0, |s, (a, b)| A::madd(*a, *b, s))
}
step_kernel!(
    value_gradient,
    value_gradient_fixed,
    fn(f: &StageFactor, vx: &mut [f64], kff: &[f64]; ndx, nu) -> f64,
    value_gradient_sized
);

/// The gap terms of a node: `dx = Vxx·f`, `Vx += dx`; returns `(Vx·f, fᵀVxx f)` (with the updated
/// `Vx`). `nu` is unused (the kernel table is per node shape).
#[inline(always)]
fn gap_terms_sized<A: Arith>(
    vx: &mut [f64],
    vxx: &[f64],
    gap: &[f64],
    dx: &mut [f64],
    n: usize,
    _nu: usize,
) -> (f64, f64) {
    gemm::<A>(dx, n, Init::Zero, vxx, n, gap, n, n, n, 1, 1.0, false);
    let (mut vf, mut fvf) = (0.0, 0.0);
    for ((v, &d), &fi) in vx.iter_mut().zip(&*dx).zip(gap) {
        *v += d;
        vf = A::madd(*v, fi, vf);
        fvf = A::madd(fi, d, fvf);
    }
    (vf, fvf)
}
step_kernel!(
    gap_terms,
    gap_terms_fixed,
    fn(vx: &mut [f64], vxx: &[f64], gap: &[f64], dx: &mut [f64]; ndx, nu) -> (f64, f64),
    gap_terms_sized
);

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
dispatch!(finite2_wide, fn(a: &[f64], b: &[f64]) -> bool, finite_generic);

/// True when every entry of `a` and `b` is finite: on scalars, inline, up to 16 entries (the
/// value function of a small knot; a dispatched call costs more there: the sweep's 4 × 2 and
/// unicycle iterations 0.97× and 0.86–0.97×), on 4-lane registers beyond.
#[inline]
pub(crate) fn finite2(a: &[f64], b: &[f64]) -> bool {
    if a.len() + b.len() <= 16 {
        let mut z = 0.0;
        for x in a.iter().chain(b) {
            z += 0.0 * x;
        }
        return z == 0.0;
    }
    finite2_wide(a, b)
}

/// True when every entry of `v` is finite.
pub(crate) fn finite(v: &[f64]) -> bool {
    finite2(v, &[])
}

/// The node's quadratic model is trusted when the reduction `r_i = (Qxu Quu⁻¹ Qux)_ii` of every
/// diagonal entry of `Vxx = Qxx − Qxu Quu⁻¹ Qux` stays below `max(Qxx_ii, 0) + max_j |Qxx_jj|`,
/// i.e. `Vxx_ii ≥ min(Qxx_ii, 0) − max_j |Qxx_jj|`. With `Quu` positive definite `r_i ≥ 0`, and a
/// reduction far beyond the scale of `Qxx` means `Quu` is nearly singular (huge gains) and would
/// poison every node upstream; a `Qxx` that is itself negative (a non-convex state cost, e.g. a
/// hinge penalty) is left alone, since shifting `Quu` cannot change it.
pub(crate) fn convex_enough(f: &StageFactor, nu: usize, vxx: &[f64], preg: f64) -> bool {
    let ndx = f.ndx();
    let nz = ndx + nu;
    // the diagonals of Qxx (the leading block of the nz × nz `q`) and of Vxx
    let (q, v) = (f.q.as_slice(), vxx);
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
