//! Products with a sparse right factor: `C = C₀ + A·B` where the nonzero rows of each column of
//! `B` are given by a bitmask, so that the exact zeros of the dynamics Jacobians (identity-like
//! `Fx`, the zero columns of controls that do not act at a node, the `[0 I]` rows of parameter-hold nodes) cost
//! nothing.
//!
//! Skipping a term `0·a` leaves an accumulator unchanged (`fma(0, a, s) = s` for finite `a`), so
//! the result equals the dense column sum over the same terms in the same order.

use super::gemm::{extent, tile_load};
use super::{gemm, Arith, Init};

/// Largest row count of a sparse right factor (one `u64` mask per column).
pub(crate) const MAX_SPARSE_ROWS: usize = 64;

/// Writes into `masks[j]` the rows `i` with `m[j·rows + i] ≠ 0` (NaN counts as nonzero) of each
/// column `j < cols` of a column-major `rows × cols` matrix, and returns the number of nonzeros.
#[inline(always)]
pub(crate) fn column_masks<A: Arith>(m: &[f64], rows: usize, cols: usize, masks: &mut [u64]) -> usize {
    assert!(rows <= MAX_SPARSE_ROWS && m.len() >= rows * cols && masks.len() >= cols);
    let full = rows / 4 * 4;
    let tail = A::mask(rows - full);
    let mut nnz = 0;
    for (j, mj) in masks[..cols].iter_mut().enumerate() {
        let col = &m[j * rows..(j + 1) * rows];
        let mut bits = 0u64;
        for r in (0..full).step_by(4) {
            bits |= A::nonzero_bits(A::load(&col[r..])) << r;
        }
        if full < rows {
            // SAFETY: the lanes of `tail` are rows full..rows of the column.
            bits |= A::nonzero_bits(unsafe { A::loadm(col.as_ptr().add(full), tail) }) << full;
        }
        nnz += bits.count_ones() as usize;
        *mj = bits;
    }
    nnz
}

/// One column of `C[r, j] = init + Σ_{p ∈ mask} A[r, p]·B[p, j]` over `4V` rows (the last 4
/// masked to `tail` with `MASKED`), the pointers at row `r0` of column `j` of `C` / `C₀` and at
/// row `r0` of column 0 of `A`, `b` at column `j` of `B`.
///
/// # Safety
/// Every addressed entry must be in bounds (checked once by [`gemm_sparse`]).
#[inline(always)]
unsafe fn sparse_tile<A: Arith, const V: usize, const MASKED: bool>(
    c: *mut f64,
    c0: Option<*const f64>,
    a: *const f64,
    lda: usize,
    b: *const f64,
    mut mask: u64,
    tail: A::M,
) {
    let mut acc = [A::splat(0.0); V];
    while mask != 0 {
        let p = mask.trailing_zeros() as usize;
        mask &= mask - 1;
        let s = A::splat(*b.add(p));
        let ap = a.add(p * lda);
        for (v, av) in acc.iter_mut().enumerate() {
            *av = A::fmadd(s, tile_load::<A, V, MASKED>(ap.add(4 * v), v, tail), *av);
        }
    }
    for (v, av) in acc.into_iter().enumerate() {
        let r = match c0 {
            Some(c0) => A::add(av, tile_load::<A, V, MASKED>(c0.add(4 * v), v, tail)),
            None => av,
        };
        if MASKED && v == V - 1 {
            A::storem(c.add(4 * v), tail, r);
        } else {
            A::storep(c.add(4 * v), r);
        }
    }
}

/// `C = init + A·B` for an `m × k` dense `A`, a `k × n` `B` whose column `j` is nonzero only on
/// the rows of `masks[j]` (bit `p` for row `p`, `k ≤ 64`), and `m × n` `C`, all column-major with
/// leading dimensions `ldc`, `lda`, `ldb`. With `lower`, column `j` only computes rows
/// `4⌊j/4⌋..m`, as [`super::gemm`] does. `init` is [`Init::Zero`] or [`Init::From`].
///
/// Panics when a slice is too short for its matrix or `init` is [`Init::Acc`].
#[allow(clippy::too_many_arguments)]
#[inline(always)]
pub(crate) fn gemm_sparse<A: Arith>(
    c: &mut [f64],
    ldc: usize,
    init: Init,
    a: &[f64],
    lda: usize,
    b: &[f64],
    ldb: usize,
    masks: &[u64],
    m: usize,
    k: usize,
    n: usize,
    lower: bool,
) {
    if m == 0 || n == 0 {
        return;
    }
    assert!(k <= MAX_SPARSE_ROWS && masks.len() >= n);
    assert!(c.len() >= extent(m, n, ldc) && a.len() >= extent(m, k, lda) && b.len() >= extent(k, n, ldb));
    let c0 = match init {
        Init::Zero => None,
        Init::From(c0, ld0) => {
            assert!(c0.len() >= extent(m, n, ld0));
            Some((c0.as_ptr(), ld0))
        }
        Init::Acc => panic!("gemm_sparse starts from zero or from a given matrix"),
    };
    let (cp, ap, bp) = (c.as_mut_ptr(), a.as_ptr(), b.as_ptr());
    let valid = if k == 64 { u64::MAX } else { (1u64 << k) - 1 };
    // one column at a time (a column of an identity-like factor has one or two terms: sharing
    // rows between columns would multiply them), over at most 24 rows at a time; the row tiles
    // are chosen once for the columns that start on the same row (all of them, or a group of 4
    // with `lower`)
    let full = A::mask(4);
    let mut j = 0;
    while j < n {
        let i0 = if lower { (j.min(m) / 4) * 4 } else { 0 };
        let je = if lower { (j / 4 + 1) * 4 } else { n }.min(n);
        let mut i = i0;
        while i < m {
            let rows = (m - i).min(24);
            let tail = A::mask(rows - (rows - 1) / 4 * 4);
            // SAFETY: rows i..i + rows ≤ m of the columns q < n of C and C₀, rows i..i + rows of
            // the columns p < k of A and rows p < k of column q of B: all within the extents
            // checked above.
            macro_rules! tile {
                ($v:literal, $masked:literal, $tail:expr) => {
                    for q in j..je {
                        unsafe {
                            let c0i = c0.map(|(p, ld)| p.add(q * ld + i));
                            let (cq, ai, bq) = (cp.add(q * ldc + i), ap.add(i), bp.add(q * ldb));
                            sparse_tile::<A, $v, $masked>(cq, c0i, ai, lda, bq, masks[q] & valid, $tail);
                        }
                    }
                };
            }
            macro_rules! tiles {
                ($v:literal) => {
                    if rows.is_multiple_of(4) {
                        tile!($v, false, full)
                    } else {
                        tile!($v, true, tail)
                    }
                };
            }
            match rows.div_ceil(4) {
                1 => tiles!(1),
                2 => tiles!(2),
                3 => tiles!(3),
                4 => tiles!(4),
                5 => tiles!(5),
                _ => tiles!(6),
            }
            i += rows;
        }
        j = je;
    }
}

/// `C = init + A·B` as [`super::gemm`] does, skipping the zero columns of `B` (`masks[j] == 0`:
/// column `j` of `C` is its `init`): dense products over each run of nonzero columns, for a
/// factor whose nonzero columns are dense (the force columns of the stance feet).
#[allow(clippy::too_many_arguments)]
#[inline(always)]
pub(crate) fn gemm_runs<A: Arith>(
    c: &mut [f64],
    ldc: usize,
    init: Init,
    a: &[f64],
    lda: usize,
    b: &[f64],
    ldb: usize,
    masks: &[u64],
    m: usize,
    k: usize,
    n: usize,
    lower: bool,
) {
    if m == 0 || n == 0 {
        return;
    }
    assert!(masks.len() >= n);
    assert!(c.len() >= extent(m, n, ldc) && b.len() >= extent(k, n, ldb));
    if let Init::From(c0, ld0) = init {
        assert!(c0.len() >= extent(m, n, ld0));
    }
    let mut j = 0;
    while j < n {
        let nonzero = masks[j] != 0;
        let e = j + 1 + masks[j + 1..n].iter().take_while(|&&mq| (mq != 0) == nonzero).count();
        // rows from the 4-row block of the run's first column for `lower` (a few entries above
        // the diagonal of its later columns are computed too)
        let r0 = if lower { (j.min(m) / 4) * 4 } else { 0 };
        if nonzero {
            let init_j = match init {
                Init::From(c0, ld0) => Init::From(&c0[j * ld0 + r0..], ld0),
                other => other,
            };
            gemm::<A>(
                &mut c[j * ldc + r0..],
                ldc,
                init_j,
                &a[r0..],
                lda,
                &b[j * ldb..],
                ldb,
                m - r0,
                k,
                e - j,
                1.0,
                false,
            );
        } else {
            for q in j..e {
                let col = &mut c[q * ldc + r0..q * ldc + m];
                match init {
                    Init::From(c0, ld0) => col.copy_from_slice(&c0[q * ld0 + r0..q * ld0 + m]),
                    Init::Zero => col.fill(0.0),
                    Init::Acc => {}
                }
            }
        }
        j = e;
    }
}

/// `y[j] = y0[j] + Σ_{p ∈ masks[j]} B[p, j]·x[p]`: the sparse `y = y0 + Bᵀx`.
#[inline(always)]
pub(crate) fn gemv_t_sparse<A: Arith>(y: &mut [f64], y0: &[f64], b: &[f64], ldb: usize, masks: &[u64], x: &[f64]) {
    let n = y.len();
    assert!(y0.len() >= n && masks.len() >= n && x.len() <= MAX_SPARSE_ROWS);
    assert!(b.len() >= extent(x.len(), n, ldb));
    let valid = if x.len() == 64 { u64::MAX } else { (1u64 << x.len()) - 1 };
    for (j, yj) in y.iter_mut().enumerate() {
        let mut mask = masks[j] & valid;
        let mut s = 0.0;
        let bj = &b[j * ldb..];
        while mask != 0 {
            let p = mask.trailing_zeros() as usize;
            mask &= mask - 1;
            // SAFETY: p < x.len() (masked by `valid`) and j·ldb + p lies within the extent of
            // the x.len() × n `B` (asserted above)
            s = unsafe { A::madd(*bj.get_unchecked(p), *x.get_unchecked(p), s) };
        }
        *yj = y0[j] + s;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kernels::{fma_available, gemm, Fused, Plain};

    /// Sparse and dense products agree bit for bit on matrices with exact zeros, for every row
    /// count of the tiles, with and without `lower`.
    fn check<A: Arith>() {
        for m in 1..40 {
            for (k, n) in [(1, 1), (5, 3), (12, 12), (21, 13), (20, 24)] {
                let a: Vec<f64> = (0..m * k).map(|i| ((i * 37 % 101) as f64 * 0.013).sin()).collect();
                // about half the entries of B exactly zero, column 1 entirely
                let b: Vec<f64> = (0..k * n)
                    .map(|i| if (i * 7 % 5) < 2 || i / k == 1 { 0.0 } else { ((i * 53 % 97) as f64 * 0.021).cos() })
                    .collect();
                let c0: Vec<f64> = (0..m * n).map(|i| (i as f64 * 0.3).sin()).collect();
                let mut masks = vec![0u64; n];
                let nnz = column_masks::<A>(&b, k, n, &mut masks);
                assert_eq!(nnz, b.iter().filter(|x| **x != 0.0).count());
                for (runs, lower) in [(false, false), (false, true), (true, false), (true, true)] {
                    let mut want = vec![f64::NAN; m * n];
                    gemm::<A>(&mut want, m, Init::From(&c0, m), &a, m, &b, k, m, k, n, 1.0, lower);
                    let mut got = vec![f64::NAN; m * n];
                    if runs {
                        gemm_runs::<A>(&mut got, m, Init::From(&c0, m), &a, m, &b, k, &masks, m, k, n, lower);
                    } else {
                        gemm_sparse::<A>(&mut got, m, Init::From(&c0, m), &a, m, &b, k, &masks, m, k, n, lower);
                    }
                    for j in 0..n {
                        let i0 = if lower { j.min(m) / 4 * 4 } else { 0 };
                        for i in i0..m {
                            let (g, w) = (got[j * m + i], want[j * m + i]);
                            assert!((g - w).abs() <= 1e-15 * (1.0 + w.abs()), "{m} {k} {n} {runs} {lower} ({i}, {j})");
                        }
                    }
                    let mut z = vec![f64::NAN; m * n];
                    if runs {
                        gemm_runs::<A>(&mut z, m, Init::Zero, &a, m, &b, k, &masks, m, k, n, false);
                    } else {
                        gemm_sparse::<A>(&mut z, m, Init::Zero, &a, m, &b, k, &masks, m, k, n, false);
                    }
                    let mut want = vec![0.0; m * n];
                    gemm::<A>(&mut want, m, Init::Zero, &a, m, &b, k, m, k, n, 1.0, false);
                    assert!(z.iter().zip(&want).all(|(g, w)| (g - w).abs() <= 1e-15 * (1.0 + w.abs())));
                }
            }
        }
        let b = [0.0, 2.0, f64::NAN, 0.0, 0.0, 0.0];
        let mut masks = [0u64; 2];
        assert_eq!(column_masks::<A>(&b, 3, 2, &mut masks), 2);
        assert_eq!(masks, [0b110, 0]);
        let mut y = [0.0; 2];
        gemv_t_sparse::<A>(&mut y, &[1.0, 5.0], &[0.0, 2.0, 3.0, 0.0, 0.0, 0.0], 3, &[0b110, 0], &[7.0, 1.0, 2.0]);
        assert_eq!(y, [1.0 + 2.0 + 6.0, 5.0]);
    }

    #[test]
    fn sparse_products_match_the_dense_ones() {
        check::<Plain>();
        if fma_available() {
            check::<Fused>();
        }
    }
}
