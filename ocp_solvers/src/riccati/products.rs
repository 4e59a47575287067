//! `Q = L + [Fx Fu]ᵀ V'xx [Fx Fu]` and `[Qx; Qu] = [Lx; Lu] + [Fx Fu]ᵀ V'x`: the products of a
//! knot, dense or over the exact zeros of the Jacobians (found afresh at each step: a node's
//! structure may change with its model).

use super::factor::StageFactor;
use super::knot::LqKnot;
use crate::kernels::{
    column_masks, gemm, gemm_runs, gemm_sparse, gemv_t_sparse, transpose, Arith, Init, MAX_SPARSE_ROWS,
};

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
/// block, leading dimension `ndx + nu`) and `[Qx; Qu] = [Lx; Lu] + [Fx Fu]ᵀV'x`, for the knot's
/// `ndx = d.lx.len()` and `nu = d.lu.len()` (constants in a fixed shape; every slice is
/// length-checked by the kernels).
#[inline(always)]
fn q_function_sized<A: Arith>(
    f: &mut StageFactor,
    d: &LqKnot,
    fu_masks: FuMasks,
    vx1: &[f64],
    vxx1: &[f64],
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
        let masks = &mut f.masks;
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
            q_function_sparse::<A>(f, d, vx1, vxx1, ndx, nu, fx_form, fu_form);
            return;
        }
    }
    q_function_dense::<A>(f, d, vx1, vxx1, ndx, nu);
}

/// The dense products of [`q_function_sized`].
#[inline(always)]
fn q_function_dense<A: Arith>(f: &mut StageFactor, d: &LqKnot, vx1: &[f64], vxx1: &[f64], ndx: usize, nu: usize) {
    let nz = ndx + nu;
    let (fx, fu, v) = (d.fx, d.fu, vxx1);
    let w = f.w.as_mut_slice();
    // [Fx Fu]ᵀ, so that Q = L + [Fx Fu]ᵀ W runs in column (axpy) form
    let ft = f.transposed.as_mut_slice();
    transpose::<A>(ft, nz, fx, ndx, ndx, ndx);
    transpose::<A>(&mut ft[ndx..], nz, fu, ndx, ndx, nu);
    let ft = f.transposed.as_slice();
    let q = f.q.as_mut_slice();
    let qv = &mut f.qv.as_mut_slice()[..nz];
    qv[..ndx].copy_from_slice(d.lx);
    qv[ndx..].copy_from_slice(d.lu);
    gemm::<A>(qv, nz, Init::Acc, ft, nz, vx1, ndx, nz, ndx, 1, 1.0, false);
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

/// [`q_function_sized`] skipping the exact zeros of `[Fx Fu]` (column masks in `f.masks`):
/// `W = V'xx·[Fx Fu]`, `Wᵀ` by register transposes, then `Q = L + Wᵀ·[Fx Fu]` (`= [Fx Fu]ᵀ V'xx
/// [Fx Fu]`, `V'xx` symmetric) and `[Qx; Qu] = [Lx; Lu] + [Fx Fu]ᵀ V'x`, every product with the
/// Jacobian on the right, in the [`Form`] chosen for each of `Fx` and `Fu` (a dense `Fx` of a
/// node whose `Fu` has zero columns takes [`gemm_runs`], which is dense for it).
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn q_function_sparse<A: Arith>(
    f: &mut StageFactor,
    d: &LqKnot,
    vx1: &[f64],
    vxx1: &[f64],
    ndx: usize,
    nu: usize,
    fx_form: Form,
    fu_form: Form,
) {
    let nz = ndx + nu;
    let (fx, fu, v) = (d.fx, d.fu, vxx1);
    let (mx, mu) = f.masks.split_at(ndx);
    // (no function pointer: it would not inherit the caller's target features)
    macro_rules! product {
        ($form:expr; $($arg:expr),*) => {
            if $form == Form::Sparse { gemm_sparse::<A>($($arg),*) } else { gemm_runs::<A>($($arg),*) }
        };
    }
    let w = f.w.as_mut_slice();
    product!(fx_form; w, ndx, Init::Zero, v, ndx, fx, ndx, mx, ndx, ndx, ndx, false);
    if nu > 0 {
        product!(fu_form; &mut w[ndx * ndx..], ndx, Init::Zero, v, ndx, fu, ndx, mu, ndx, ndx, nu, false);
    }
    let wt = f.transposed.as_mut_slice();
    transpose::<A>(wt, nz, w, ndx, ndx, nz);
    let (wt, q) = (f.transposed.as_slice(), f.q.as_mut_slice());
    product!(fx_form; q, nz, Init::From(d.lxx, ndx), wt, nz, fx, ndx, mx, ndx, ndx, ndx, true);
    // A node without controls (an impulse) has no Qu, Quu blocks.
    if nu > 0 {
        let qu = &mut q[ndx * nz..];
        product!(fu_form; qu, nz, Init::From(d.lxu, ndx), wt, nz, fu, ndx, mu, ndx, ndx, nu, false);
        let (quu, wtu) = (&mut qu[ndx..], &wt[ndx..]);
        product!(fu_form; quu, nz, Init::From(d.luu, nu), wtu, nz, fu, ndx, mu, nu, ndx, nu, true);
    }
    let (qx, qu) = f.qv.as_mut_slice()[..nz].split_at_mut(ndx);
    gemv_t_sparse::<A>(qx, d.lx, fx, ndx, mx, vx1);
    gemv_t_sparse::<A>(qu, d.lu, fu, ndx, mu, vx1);
}

step_kernel!(
    q_function,
    q_function_fixed,
    fn(f: &mut StageFactor, d: &LqKnot, fu_masks: FuMasks, vx1: &[f64], vxx1: &[f64]; ndx, nu) -> (),
    q_function_sized
);
