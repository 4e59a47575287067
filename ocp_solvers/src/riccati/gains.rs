//! The unconstrained gains of a knot: `LDLᵀ` (or Cholesky) of `Quu + shift·I`, then
//! `[K k]ᵀ = [Qxu; Quᵀ]·(Quu + shift·I)⁻¹`.

use super::factor::{StageFactor, MAX_REGISTER_NU};
use crate::kernels::{for_each_const, ldl4, solve_panels, solve_right_llt, solve_scalar, Arith};
use ocp_core::cholesky::factor_in_place;

/// `l ← Quu + shift·I` padded to `C × C` with the identity (lower triangle; `q` is the
/// `nz × nz` Q-function Hessian with `Quu` in its last `nu` rows and columns).
#[inline(always)]
fn padded_quu<const C: usize>(l: &mut [f64], q: &[f64], shift: f64, ndx: usize, nu: usize) {
    let nz = ndx + nu;
    if nu == C {
        // whole columns (the strict upper triangle is scratch for `ldl4` and unread by the
        // panel solve): constant-length copies
        for j in 0..C {
            let src = &q[(ndx + j) * nz + ndx..(ndx + j) * nz + ndx + C];
            l[j * C..(j + 1) * C].copy_from_slice(src);
            l[j * C + j] += shift;
        }
        return;
    }
    for j in 0..C {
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
}

/// Register-panel gains for `nu` padded to `C`: `LDLᵀ` of the padded `Quu + shift·I`, then
/// each 4-row panel of `[Qxu; Quᵀ]·Quu⁻¹ = [K k]ᵀ` solved in registers and stored transposed
/// (`K` is `nu × ndx`, column-major).
#[inline(always)]
fn panel_gains<A: Arith, const C: usize>(
    f: &mut StageFactor,
    shift: f64,
    kfb: &mut [f64],
    kff: &mut [f64],
    ndx: usize,
    nu: usize,
) -> bool {
    let nz = ndx + nu;
    let q = f.q.as_slice();
    let l = &mut f.ldl.as_mut_slice()[..C * C];
    padded_quu::<C>(l, q, shift, ndx, nu);
    if !ldl4::<A>(l, C) {
        return false;
    }
    let l = &f.ldl.as_slice()[..C * C];
    let kff = &mut kff[..nu];
    assert!(q.len() >= nz * nz && kfb.len() >= nu * ndx);
    // with ndx a multiple of 4, `k` would be a padded panel of its own (a quarter of its lanes
    // used): solve it on scalars instead, first (a long serial chain of few instructions, which
    // the panels of K overlap)
    let m = if ndx.is_multiple_of(4) {
        let mut y = [0.0; C];
        y[..nu].copy_from_slice(&f.qv.as_slice()[ndx..nz]);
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
                    y[i] = A::load(&[f.qv[ndx + i], 0.0, 0.0, 0.0]);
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
                            *ba = f.qv[ndx + i];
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
fn column_gains<A: Arith>(f: &mut StageFactor, shift: f64, kfb: &mut [f64], kff: &mut [f64]) -> bool {
    let (nu, ndx) = (f.nu, f.q.nrows() - f.nu);
    for j in 0..nu {
        for i in j..nu {
            f.quu[(i, j)] = f.q[(ndx + i, ndx + j)];
        }
        f.quu[(j, j)] += shift;
    }
    if factor_in_place::<A>(f.quu.as_mut_slice(), nu).is_err() {
        return false;
    }
    let m = ndx + 1;
    for i in 0..nu {
        let qxu_i = &f.q.as_slice()[(ndx + i) * (ndx + nu)..(ndx + i) * (ndx + nu) + ndx];
        f.rt.as_mut_slice()[i * m..i * m + ndx].copy_from_slice(qxu_i);
        f.rt[(ndx, i)] = f.qv[ndx + i];
    }
    solve_right_llt::<A>(f.rt.as_mut_slice(), f.quu.as_slice(), m, nu);
    for i in 0..nu {
        for j in 0..ndx {
            kfb[j * nu + i] = f.rt[(j, i)];
        }
        kff[i] = f.rt[(ndx, i)];
    }
    true
}

/// Unconstrained gains of the `Q` formed over `ndx` states and `nu` controls: `LDLᵀ` of
/// `Quu + shift·I`, then `[K k]ᵀ = [Qxu; Quᵀ] Quu⁻¹` into `kfb` (`nu × ndx`) and `kff`.
/// Returns false when `Quu + shift·I` is not positive definite.
#[inline(always)]
fn unconstrained_gains_sized<A: Arith>(
    f: &mut StageFactor,
    shift: f64,
    kfb: &mut [f64],
    kff: &mut [f64],
    ndx: usize,
    nu: usize,
) -> bool {
    match nu.div_ceil(4) * 4 {
        _ if nu > MAX_REGISTER_NU => column_gains::<A>(f, shift, kfb, kff),
        0 => true,
        4 => panel_gains::<A, 4>(f, shift, kfb, kff, ndx, nu),
        8 => panel_gains::<A, 8>(f, shift, kfb, kff, ndx, nu),
        12 => panel_gains::<A, 12>(f, shift, kfb, kff, ndx, nu),
        16 => panel_gains::<A, 16>(f, shift, kfb, kff, ndx, nu),
        20 => panel_gains::<A, 20>(f, shift, kfb, kff, ndx, nu),
        _ => panel_gains::<A, 24>(f, shift, kfb, kff, ndx, nu),
    }
}
step_kernel!(
    unconstrained_gains,
    unconstrained_gains_fixed,
    fn(f: &mut StageFactor, shift: f64, kfb: &mut [f64], kff: &mut [f64]; ndx, nu) -> bool,
    unconstrained_gains_sized
);
