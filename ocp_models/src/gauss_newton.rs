//! The Gauss–Newton products of a residual cost, `Rᵀ a_r` and `Raᵀ A_rr Rb`, skipping the
//! residual Jacobian blocks declared zero or the identity and scaling rows for a diagonal
//! activation Hessian. Every skipped term is an exact zero or a product by one, so the results
//! equal the dense products.

use crate::residual::JacobianBlock;
use ocp_core::{DMatrix, DVector};

/// `g += w·Rᵀ a` for the Jacobian block `r` of structure `block`.
pub(crate) fn add_gradient(g: &mut DVector<f64>, w: f64, block: JacobianBlock, r: &DMatrix<f64>, a: &DVector<f64>) {
    match block {
        JacobianBlock::Zero => {}
        JacobianBlock::Identity => g.axpy(w, a, 1.0),
        JacobianBlock::IdentityBut(k) => {
            let n = g.len();
            g.rows_mut(0, k).gemv_tr(w, &r.view((0, 0), (k, k)), &a.rows(0, k), 1.0);
            g.rows_mut(k, n - k).axpy(w, &a.rows(k, n - k), 1.0);
        }
        JacobianBlock::General => g.gemv_tr(w, r, a, 1.0),
    }
}

/// `h += w·Rᵀ diag(d) R` for `R` of structure [`JacobianBlock::IdentityBut`]`(k)`: the leading
/// block `R_kᵀ D_k R_k` and the diagonal `dᵢ` beyond it (`arr` diagonal, `nr × nr`).
pub(crate) fn add_hessian_identity_but(h: &mut DMatrix<f64>, w: f64, k: usize, r: &DMatrix<f64>, arr: &DMatrix<f64>) {
    let n = r.nrows();
    let (rs, d) = (r.as_slice(), arr.as_slice());
    for c in 0..k {
        for j in 0..k {
            let mut s = 0.0;
            for i in 0..k {
                s += rs[j * n + i] * d[i * (n + 1)] * rs[c * n + i];
            }
            h[(j, c)] += w * s;
        }
    }
    for i in k..n {
        h[(i, i)] += w * d[i * (n + 1)];
    }
}

/// One Jacobian block and its structure.
pub(crate) type Block<'a> = (JacobianBlock, &'a DMatrix<f64>);

/// `h += w·Raᵀ A Rb` with `A = arr` (diagonal when `diagonal`); `scratch` holds `A·Rb`
/// (`nr × cols(Rb)`).
pub(crate) fn add_hessian_block(
    h: &mut DMatrix<f64>,
    w: f64,
    (ba, ra): Block,
    (bb, rb): Block,
    arr: &DMatrix<f64>,
    diagonal: bool,
    scratch: &mut DMatrix<f64>,
) {
    use JacobianBlock::{General, Identity, IdentityBut, Zero};
    // A block that is the identity but for a leading block is held whole: dense products.
    let dense = |b| if let IdentityBut(_) = b { General } else { b };
    let (ba, bb) = (dense(ba), dense(bb));
    match (ba, bb) {
        (Zero, _) | (_, Zero) => {}
        (Identity, Identity) if diagonal => {
            let n = h.nrows();
            let (hs, a) = (h.as_mut_slice(), arr.as_slice());
            for i in 0..n {
                hs[i * (n + 1)] += w * a[i * (n + 1)];
            }
        }
        (Identity, Identity) => {
            for (hij, aij) in h.as_mut_slice().iter_mut().zip(arr.as_slice()) {
                *hij += w * aij;
            }
        }
        _ => {
            // S = A·Rb
            let s: &DMatrix<f64> = match bb {
                Identity => arr,
                _ if diagonal => {
                    let nr = rb.nrows();
                    assert_eq!(scratch.shape(), rb.shape(), "the scratch block is A·Rb");
                    let (sc, a, r) = (scratch.as_mut_slice(), arr.as_slice(), rb.as_slice());
                    for (sj, rj) in sc.chunks_exact_mut(nr).zip(r.chunks_exact(nr)) {
                        for i in 0..nr {
                            sj[i] = a[i * (nr + 1)] * rj[i];
                        }
                    }
                    scratch
                }
                _ => {
                    scratch.gemm(1.0, arr, rb, 0.0);
                    scratch
                }
            };
            if ba == General {
                h.gemm_tr(w, ra, s, 1.0);
            } else {
                for (hij, sij) in h.as_mut_slice().iter_mut().zip(s.as_slice()) {
                    *hij += w * sij;
                }
            }
        }
    }
}

/// `h += w·Raᵀ diag(d) Rb` row by row, over the nonzero entries of each row: row `i` adds
/// `w·dᵢ·Ra[i, j]·Rb[i, k]` to `h[j, k]` for the nonzero `Ra[i, j]`, `Rb[i, k]`, and rows with
/// `dᵢ = 0` (inactive barrier rows, zero weights) are skipped. For residuals whose rows are
/// sparse (a state residual on a floating base: a 6 × 6 block and an identity) this costs
/// `Σ nnzᵢ²` instead of the `nr·cols(Ra)·cols(Rb)` of the dense product; the result equals it up to
/// the order of the sums. `ia`, `ib` are index scratch of at least `cols(Ra)`, `cols(Rb)`;
/// `same` says `Rb` is `Ra` (then `ib` is unused).
#[allow(clippy::too_many_arguments)]
pub(crate) fn add_hessian_rows_diagonal(
    h: &mut DMatrix<f64>,
    w: f64,
    ra: &DMatrix<f64>,
    rb: &DMatrix<f64>,
    arr: &DMatrix<f64>,
    ia: &mut [usize],
    ib: &mut [usize],
    same: bool,
) {
    let nr = ra.nrows();
    let (ca, cb) = (ra.ncols(), rb.ncols());
    let (a, b, d, hn) = (ra.as_slice(), rb.as_slice(), arr.as_slice(), h.nrows());
    let hs = h.as_mut_slice();
    for i in 0..nr {
        let di = w * d[i * (nr + 1)];
        if di == 0.0 {
            continue;
        }
        let mut na = 0;
        for j in 0..ca {
            if a[j * nr + i] != 0.0 {
                ia[na] = j;
                na += 1;
            }
        }
        let cols_b: &[usize] = if same {
            &ia[..na]
        } else {
            let mut nb = 0;
            for k in 0..cb {
                if b[k * nr + i] != 0.0 {
                    ib[nb] = k;
                    nb += 1;
                }
            }
            &ib[..nb]
        };
        for &k in cols_b {
            let s = di * b[k * nr + i];
            let col = &mut hs[k * hn..(k + 1) * hn];
            for &j in &ia[..na] {
                col[j] += s * a[j * nr + i];
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The structured products equal the dense ones: the leading-block Hessian and gradient, and
    /// the row-by-row Hessian (up to the order of the sums).
    #[test]
    fn structured_products_equal_the_dense_ones() {
        let (n, k) = (10, 6);
        let mut r = DMatrix::identity(n, n);
        for c in 0..k {
            for i in 0..k {
                r[(i, c)] = ((i * 7 + c * 3) as f64 * 0.41).sin();
            }
        }
        let arr = DMatrix::from_diagonal(&DVector::from_fn(n, |i, _| if i == 2 { 0.0 } else { 0.5 + i as f64 }));
        let a = DVector::from_fn(n, |i, _| (i as f64 * 0.3).cos());
        let dense_h = r.transpose() * &arr * &r * 2.0;
        let dense_g = r.transpose() * &a * 2.0;
        let mut h = DMatrix::zeros(n, n);
        add_hessian_identity_but(&mut h, 2.0, k, &r, &arr);
        assert!((&h - &dense_h).amax() < 1e-14);
        let mut g = DVector::zeros(n);
        add_gradient(&mut g, 2.0, JacobianBlock::IdentityBut(k), &r, &a);
        assert!((&g - &dense_g).amax() < 1e-14);
        let (mut h2, mut ia, mut ib) = (DMatrix::zeros(n, n), vec![0; n], vec![0; n]);
        add_hessian_rows_diagonal(&mut h2, 2.0, &r, &r, &arr, &mut ia, &mut ib, true);
        assert!((&h2 - &dense_h).amax() < 1e-14);
    }
}
