//! Register-blocked `LDLᵀ` factorisation of small padded `C × C` blocks (`Quu`) and the panel
//! solves of the gains `[K k]ᵀ = [Qxu; Quᵀ]·Quu⁻¹` on top of it.
//!
//! No square roots and no scaling on the serial chains: a pivot costs one division, one
//! multiplication and one FMA of latency (the `LLᵀ` of before also waited for a square root and
//! went through scalar stack arrays, ~940 cycles for `C = 12` here).

use super::{for_each_const, load4, Arith};

/// In-place `A = L̃·D·L̃ᵀ` of the lower triangle of an `n × n` matrix with `n` a multiple of 4
/// (left-looking over 4-column blocks, 4 × 4 register tiles). On exit the strict lower triangle
/// holds the unit lower factor `L̃`, the diagonal holds `1/D` and the strict upper triangle the
/// scaled transpose `U = D·L̃ᵀ` (read on input only where already written: the input's upper
/// triangle is scratch). Returns false on a non-positive, subnormal or non-finite pivot (the
/// pivots are those of the Cholesky factorisation, squared).
#[inline(always)]
#[allow(clippy::reversed_empty_ranges)] // `Q + 1..4` and `0..Q` at the constant ends
pub(crate) fn ldl4<A: Arith>(l: &mut [f64], n: usize) -> bool {
    debug_assert_eq!(n & 3, 0);
    let l = &mut l[..n * n];
    // pivot checks, evaluated once at the end (a bad pivot only makes later entries NaN):
    // `d ≥ MIN_POSITIVE` fails for d ≤ 0, subnormal d and NaN, `0·d` is NaN for d = ±∞
    let (mut positive, mut inf) = (true, 0.0f64);
    for j0 in (0..n).step_by(4) {
        // T = A[J, J] − Σ_{c < j0} L̃[J, c]·U[c, J]
        let mut t = load4::<A>(l, j0 * n + j0, n);
        update::<A>(&mut t, l, n, j0, j0);
        // the diagonal block in registers: after pivot q, t[q] holds the unscaled column
        // D[q]·L̃[·, q] (rows q + 1.. below the diagonal, U[q, ·] transposed)
        let mut lt = [A::splat(0.0); 4];
        let mut inv = [0.0; 4];
        for_each_const!(Q in [0 1 2 3] {
            let d = A::lane(t[Q], Q);
            positive &= d >= f64::MIN_POSITIVE;
            inf += 0.0 * d;
            inv[Q] = 1.0 / d;
            lt[Q] = A::mul(t[Q], A::splat(inv[Q]));
            for q2 in Q + 1..4 {
                t[q2] = A::fnmadd(lt[Q], A::splat_lane(t[Q], q2), t[q2]);
            }
        });
        // column q of the block: U[r, q] = lane q of t[r] above the diagonal (the transpose of
        // the unscaled columns), 1/D[q] on it, L̃ below
        let ut = A::transpose4(t);
        for_each_const!(Q in [0 1 2 3] {
            let below = (0b1110 << Q) & 0b1111;
            let col = A::blend(A::blend(ut[Q], lt[Q], below), A::splat(inv[Q]), 1 << Q);
            A::store(&mut l[(j0 + Q) * n + j0..], col);
        });
        for i0 in (j0 + 4..n).step_by(4) {
            let mut t = load4::<A>(l, j0 * n + i0, n);
            update::<A>(&mut t, l, n, i0, j0);
            // unscaled columns D[q]·L̃[I, j0 + q] = T[:, q] − Σ_{q' < q} L̃[I, q']·U[q', q]
            let mut lt = [A::splat(0.0); 4];
            for_each_const!(Q in [0 1 2 3] {
                for q1 in 0..Q {
                    t[Q] = A::fnmadd(lt[q1], A::splat(l[(j0 + Q) * n + j0 + q1]), t[Q]);
                }
                lt[Q] = A::mul(t[Q], A::splat(inv[Q]));
                A::store(&mut l[(j0 + Q) * n + i0..], lt[Q]);
            });
            // U[J, I] = (D·L̃[I, J]ᵀ): the transposed unscaled tile above the diagonal
            for (r, ur) in A::transpose4(t).into_iter().enumerate() {
                A::store(&mut l[(i0 + r) * n + j0..], ur);
            }
        }
    }
    positive && inf == 0.0
}

/// `t[q] −= Σ_{c < j0} L̃[I, c]·U[c, j0 + q]` for the rows `I = i0..i0 + 4` (oldest columns
/// first: they are ready early, only the last block's terms wait).
#[inline(always)]
fn update<A: Arith>(t: &mut [A::R; 4], l: &[f64], n: usize, i0: usize, j0: usize) {
    for cc in 0..j0 {
        let lc = A::load(&l[cc * n + i0..]);
        for q in 0..4 {
            t[q] = A::fnmadd(A::splat(l[(j0 + q) * n + cc]), lc, t[q]);
        }
    }
}

/// Solves `R·(L̃·D·L̃ᵀ) = B` for `P` 4-row panels held in registers: `y[p][i]` holds rows of
/// column `i` of panel `p` of `B` on entry and of `R` on exit; `l` is the [`ldl4`] factor of a
/// `C × C` block (only its lower triangle and diagonal are read). `C ≤ 24`.
#[inline(always)]
#[allow(clippy::reversed_empty_ranges)] // `0..J` with the constant `J = 0`
pub(crate) fn solve_panels<A: Arith, const C: usize, const P: usize>(y: &mut [[A::R; C]; P], l: &[f64]) {
    const { assert!(C <= 24) };
    let l = &l[..C * C];
    // Z·L̃ᵀ = B, right-looking: once z_i is final, remove L̃[k, i]·z_i from the later columns,
    // then scale by 1/D[i] (off the serial chain)
    for_each_const!(I in [0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23] {
        if I < C {
            for k in I + 1..C {
                let s = A::splat(l[I * C + k]);
                for yp in y.iter_mut() {
                    yp[k] = A::fnmadd(s, yp[I], yp[k]);
                }
            }
            let s = A::splat(l[I * C + I]);
            for yp in y.iter_mut() {
                yp[I] = A::mul(yp[I], s);
            }
        }
    });
    // R·L̃ = Z·D⁻¹ from the last column: remove L̃[j, k]·r_j from the earlier columns
    for_each_const!(J in [23 22 21 20 19 18 17 16 15 14 13 12 11 10 9 8 7 6 5 4 3 2 1 0] {
        if J < C {
            for k in 0..J {
                let s = A::splat(l[k * C + J]);
                for yp in y.iter_mut() {
                    yp[k] = A::fnmadd(s, yp[J], yp[k]);
                }
            }
        }
    });
}

/// Solves `r·(L̃·D·L̃ᵀ) = b` for one row `y` (`b` on entry, `r` on exit) on scalars; `l` as in
/// [`solve_panels`].
#[inline(always)]
pub(crate) fn solve_scalar<A: Arith, const C: usize>(y: &mut [f64; C], l: &[f64]) {
    let l = &l[..C * C];
    for i in 0..C {
        for k in i + 1..C {
            y[k] = A::madd(-l[i * C + k], y[i], y[k]);
        }
        y[i] *= l[i * C + i];
    }
    for j in (0..C).rev() {
        for k in 0..j {
            y[k] = A::madd(-l[k * C + j], y[j], y[k]);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kernels::{fma_available, Plain};
    use nalgebra::DMatrix;

    fn check<A: Arith>() {
        // padded LDLᵀ and the register panel solve
        let g = DMatrix::from_fn(12, 12, |i, j| ((i * 12 + j) as f64 * 0.37).sin());
        let mut spd = &g * g.transpose() + DMatrix::identity(12, 12);
        for i in 9..12 {
            for j in 0..12 {
                spd[(i, j)] = if i == j { 1.0 } else { 0.0 };
                spd[(j, i)] = spd[(i, j)];
            }
        }
        // junk in the strict upper triangle must stay unread
        let mut l = spd.clone();
        for j in 1..12 {
            for i in 0..j {
                l[(i, j)] = f64::NAN;
            }
        }
        assert!(ldl4::<A>(l.as_mut_slice(), 12));
        let unit = DMatrix::from_fn(12, 12, |i, j| match i.cmp(&j) {
            std::cmp::Ordering::Greater => l[(i, j)],
            std::cmp::Ordering::Equal => 1.0,
            std::cmp::Ordering::Less => 0.0,
        });
        let d = DMatrix::from_diagonal(&l.diagonal().map(|x| 1.0 / x));
        assert!((&unit * &d * unit.transpose() - &spd).amax() < 1e-12);
        for j in 1..12 {
            for i in 0..j {
                assert!((l[(i, j)] - d[(i, i)] * unit[(j, i)]).abs() < 1e-12);
            }
        }
        let bm = DMatrix::from_fn(8, 12, |i, j| if j < 9 { (i + j) as f64 } else { 0.0 });
        let mut y = [[A::splat(0.0); 12]; 2];
        for (p, yp) in y.iter_mut().enumerate() {
            for (j, yj) in yp.iter_mut().enumerate() {
                *yj = A::load(&bm.as_slice()[j * 8 + 4 * p..]);
            }
        }
        solve_panels::<A, 12, 2>(&mut y, l.as_slice());
        let mut r = DMatrix::zeros(8, 12);
        for (p, yp) in y.iter().enumerate() {
            for (j, yj) in yp.iter().enumerate() {
                A::store(&mut r.as_mut_slice()[j * 8 + 4 * p..], *yj);
            }
        }
        assert!((r * &spd - &bm).amax() < 1e-11);
        let mut row = [0.0; 12];
        for (j, rj) in row.iter_mut().enumerate() {
            *rj = bm[(5, j)];
        }
        solve_scalar::<A, 12>(&mut row, l.as_slice());
        let row = DMatrix::from_row_slice(1, 12, &row);
        assert!((row * &spd - bm.rows(5, 1)).amax() < 1e-11);
        let mut not_pd = -DMatrix::<f64>::identity(4, 4);
        assert!(!ldl4::<A>(not_pd.as_mut_slice(), 4));
        for bad in [f64::INFINITY, f64::NAN, 0.0, 1e-310] {
            let mut m = DMatrix::<f64>::identity(8, 8);
            m[(5, 5)] = bad;
            assert!(!ldl4::<A>(m.as_mut_slice(), 8), "{bad}");
        }
    }

    #[test]
    fn ldl_and_panel_solve_match_nalgebra() {
        check::<Plain>();
        if fma_available() {
            check::<crate::kernels::Fused>();
        }
    }
}
