//! The register-tiled `C = C₀ + α·A·B` of the Riccati pass, with masked edge tiles.

use super::Arith;

/// Where `gemm` starts the destination from.
#[derive(Clone, Copy)]
pub(crate) enum Init<'a> {
    /// `C += α·A·B`.
    Acc,
    /// `C = α·A·B`.
    Zero,
    /// `C = C₀ + α·A·B`, `C₀` column-major with the given leading dimension.
    From(&'a [f64], usize),
}

/// [`Init`] at one tile: the pointer is at the tile's entry `(i, j)` of `C₀`.
#[derive(Clone, Copy)]
pub(super) enum InitAt {
    Acc,
    Zero,
    From(*const f64, usize),
}

/// A `4V × NC` register tile: `C[0..4V, 0..NC] = init + α·A[0..4V, 0..k]·B[0..k, 0..NC]` with the
/// pointers at the tile's entries `(i, 0)` of `A`, `(0, j)` of `B` and `(i, j)` of `C`:
/// `4V·NC` independent accumulators, one load per 4 rows and one broadcast per column at each `p`.
/// With `MASKED`, only the lanes of `tail` of the last 4 rows are read and written (the matrix
/// edge).
///
/// # Safety
/// Every entry addressed (`a[p·lda + r]`, `b[q·ldb + p]`, `c[q·ldc + r]` and `C₀` likewise, for
/// `r < 4V` (the rows of `tail` in the last 4 with `MASKED`), `q < NC`, `p < k`) must be in bounds of its allocation (checked once by [`gemm`]).
#[inline(always)]
unsafe fn gemm_tile<A: Arith, const V: usize, const NC: usize, const MASKED: bool>(
    c: *mut f64,
    ldc: usize,
    init: InitAt,
    a: *const f64,
    lda: usize,
    b: *const f64,
    ldb: usize,
    k: usize,
    alpha: f64,
    tail: A::M,
) {
    let mut acc = [[A::splat(0.0); V]; NC];
    let mut ap = a;
    for p in 0..k {
        let mut av = [A::splat(0.0); V];
        for v in 0..V {
            av[v] = tile_load::<A, V, MASKED>(ap.add(4 * v), v, tail);
        }
        for q in 0..NC {
            let s = A::splat(*b.add(q * ldb + p));
            for v in 0..V {
                acc[q][v] = A::fmadd(s, av[v], acc[q][v]);
            }
        }
        ap = ap.wrapping_add(lda);
    }
    let al = A::splat(alpha);
    for q in 0..NC {
        let out = c.add(q * ldc);
        for v in 0..V {
            let base = match init {
                InitAt::Acc => tile_load::<A, V, MASKED>(out.add(4 * v), v, tail),
                InitAt::Zero => A::splat(0.0),
                InitAt::From(c0, ld0) => tile_load::<A, V, MASKED>(c0.add(q * ld0 + 4 * v), v, tail),
            };
            // α = ±1 (every product of the Riccati pass): an exact addition or subtraction,
            // off the FMA pipes; α·AB alone for `Zero`
            let r = match init {
                InitAt::Zero if alpha == 1.0 => acc[q][v],
                _ if alpha == 1.0 => A::add(acc[q][v], base),
                _ if alpha == -1.0 => A::sub(base, acc[q][v]),
                _ => A::fmadd(al, acc[q][v], base),
            };
            if MASKED && v == V - 1 {
                A::storem(out.add(4 * v), tail, r);
            } else {
                A::storep(out.add(4 * v), r);
            }
        }
    }
}

/// Vector `v` of a [`gemm_tile`] column: masked for the last one of a `MASKED` tile (no closure:
/// it would not inherit the target features of the caller).
///
/// # Safety
/// As [`Arith::loadp`] (or [`Arith::loadm`] for the masked vector).
#[inline(always)]
pub(super) unsafe fn tile_load<A: Arith, const V: usize, const MASKED: bool>(
    p: *const f64,
    v: usize,
    tail: A::M,
) -> A::R {
    if MASKED && v == V - 1 {
        A::loadm(p, tail)
    } else {
        A::loadp(p)
    }
}

/// Columns `j..j + NC` over rows `r0..m`: 12-row tiles, 8-row tiles, then the edge in one 12-,
/// 8- or 4-row tile whose last 4 rows are masked when they pass `m`.
///
/// # Safety
/// As [`gemm_tile`] for rows `r0..m` of columns `j..j + NC` (checked once by [`gemm`]).
#[inline(always)]
unsafe fn gemm_cols<A: Arith, const NC: usize>(
    c: *mut f64,
    ldc: usize,
    init: InitAt,
    a: *const f64,
    lda: usize,
    b: *const f64,
    ldb: usize,
    m: usize,
    k: usize,
    j: usize,
    r0: usize,
    alpha: f64,
) {
    let bj = b.add(j * ldb);
    let at = |i: usize| match init {
        InitAt::From(c0, ld0) => InitAt::From(c0.wrapping_add(j * ld0 + i), ld0),
        other => other,
    };
    let full = A::mask(4);
    let mut i = r0;
    while i + 12 <= m {
        gemm_tile::<A, 3, NC, false>(c.add(j * ldc + i), ldc, at(i), a.add(i), lda, bj, ldb, k, alpha, full);
        i += 12;
    }
    let mut rem = m - i;
    if rem > 8 {
        let tail = A::mask(rem - 8);
        gemm_tile::<A, 3, NC, true>(c.add(j * ldc + i), ldc, at(i), a.add(i), lda, bj, ldb, k, alpha, tail);
        return;
    }
    while rem >= 8 {
        gemm_tile::<A, 2, NC, false>(c.add(j * ldc + i), ldc, at(i), a.add(i), lda, bj, ldb, k, alpha, full);
        i += 8;
        rem -= 8;
    }
    let (ci, ai) = (c.add(j * ldc + i), a.add(i));
    match rem {
        0 => {}
        4 => gemm_tile::<A, 1, NC, false>(ci, ldc, at(i), ai, lda, bj, ldb, k, alpha, full),
        1..=3 => gemm_tile::<A, 1, NC, true>(ci, ldc, at(i), ai, lda, bj, ldb, k, alpha, A::mask(rem)),
        _ => gemm_tile::<A, 2, NC, true>(ci, ldc, at(i), ai, lda, bj, ldb, k, alpha, A::mask(rem - 4)),
    }
}

/// Fewest rows of `C` for which `gemm` runs the 8-lane tiles of `gemm_avx512.rs` on a CPU with
/// AVX-512F.
const AVX512_MIN_ROWS: usize = 16;

/// Most rows of `C` for which `gemm` runs [`gemm_scalar`].
const SCALAR_MAX_ROWS: usize = 3;

/// `gemm` entry by entry with scalar `A::madd`, for at most one register of rows: each entry
/// takes the operations of a tile's lane in their order (`acc ← b[p, j]·a[i, p] + acc` from zero,
/// then the same combination with `C₀`), and the same entries are computed (a `lower` product's
/// column `j` from row `4⌊min(4⌊j/4⌋, m)/4⌋`), so the results are the tiles' bit for bit; below 4
/// rows a masked tile's loads, stores and loop control cost more than the arithmetic (the sweep's
/// unicycle, 3 states and 2 controls: 0.85× the iteration time of the masked tiles).
///
/// # Safety
/// As [`gemm_tile`] for rows `0..m` of columns `0..n` (checked once by [`gemm`]).
#[inline(always)]
#[allow(clippy::too_many_arguments)]
unsafe fn gemm_scalar<A: Arith>(
    c: *mut f64,
    ldc: usize,
    init: InitAt,
    a: *const f64,
    lda: usize,
    b: *const f64,
    ldb: usize,
    m: usize,
    k: usize,
    n: usize,
    alpha: f64,
    lower: bool,
) {
    for j in 0..n {
        let r0 = if lower { ((j / 4 * 4).min(m) / 4) * 4 } else { 0 };
        let bj = b.add(j * ldb);
        for i in r0..m {
            let mut acc = 0.0;
            for p in 0..k {
                acc = A::madd(*bj.add(p), *a.add(p * lda + i), acc);
            }
            let out = c.add(j * ldc + i);
            let base = match init {
                InitAt::Acc => *out,
                InitAt::Zero => 0.0,
                InitAt::From(c0, ld0) => *c0.add(j * ld0 + i),
            };
            *out = match init {
                InitAt::Zero if alpha == 1.0 => acc,
                _ if alpha == 1.0 => acc + base,
                _ if alpha == -1.0 => base - acc,
                _ => A::madd(alpha, acc, base),
            };
        }
    }
}

/// Smallest slice length holding column-major `rows × cols` entries with leading dimension `ld`.
#[inline(always)]
pub(super) fn extent(rows: usize, cols: usize, ld: usize) -> usize {
    if rows == 0 || cols == 0 {
        0
    } else {
        (cols - 1) * ld + rows
    }
}

/// `C = init + α·A·B` for an `m × k` matrix `A`, `k × n` `B` and `m × n` `C`, all column-major
/// with leading dimensions `lda`, `ldb`, `ldc` (the slices start at entry `(0, 0)`); with
/// `lower`, a column group starting at column `j` only computes rows `4⌊j/4⌋..m` (the lower
/// triangle and a few entries above it, so blocks start on 4-row boundaries). The groups depend
/// on `m` only, so two `lower` products with the same `m` compute the same entries.
///
/// Panics when a slice is too short for its matrix (one check here; the tiles then address
/// entries without further checks).
#[inline(always)]
pub(crate) fn gemm<A: Arith>(
    c: &mut [f64],
    ldc: usize,
    init: Init,
    a: &[f64],
    lda: usize,
    b: &[f64],
    ldb: usize,
    m: usize,
    k: usize,
    n: usize,
    alpha: f64,
    lower: bool,
) {
    assert!(c.len() >= extent(m, n, ldc));
    if m == 0 || n == 0 {
        return;
    }
    assert!(a.len() >= extent(m, k, lda) && b.len() >= extent(k, n, ldb));
    let init = match init {
        Init::Acc => InitAt::Acc,
        Init::Zero => InitAt::Zero,
        Init::From(c0, ld0) => {
            assert!(c0.len() >= extent(m, n, ld0));
            InitAt::From(c0.as_ptr(), ld0)
        }
    };
    let (cp, ap, bp) = (c.as_mut_ptr(), a.as_ptr(), b.as_ptr());
    if m <= SCALAR_MAX_ROWS {
        // SAFETY: the extents were checked above.
        unsafe { gemm_scalar::<A>(cp, ldc, init, ap, lda, bp, ldb, m, k, n, alpha, lower) };
        return;
    }
    #[cfg(target_arch = "x86_64")]
    if A::HARDWARE && m >= AVX512_MIN_ROWS && super::gemm_avx512::avx512_available() {
        // SAFETY: the extents were checked above and the CPU has AVX-512F; the 8-lane tiles
        // compute the entries of the 4-lane ones with the same operations (`gemm_avx512.rs`).
        unsafe { super::gemm_avx512::gemm(cp, ldc, init, ap, lda, bp, ldb, m, k, n, alpha, lower) };
        return;
    }
    // 12 × 3 tiles (9 accumulators, 3 loads and 3 broadcasts per 9 FMAs) from 12 rows on; 4-column
    // groups below 12 rows and for `lower` products (the groups start on the diagonal: 24 instead
    // of 27 register columns of a 12 × 12 triangle), whose 12-row tiles hold 12 accumulators, 3
    // loads and the broadcast: all 16 registers (LQR iteration 40.7 → 39.0 µs against 8 × 4 +
    // 4 × 4 tiles at exactly 12 rows; the lower products gained most)
    let nc = if m >= 12 && !lower { 3 } else { 4 };
    let mut j = 0;
    while j < n {
        let r0 = if lower { (j.min(m) / 4) * 4 } else { 0 };
        // SAFETY: the tiles address rows r0..m < m of columns j..j + nc ≤ n of C (and C₀), rows
        // r0..m of columns 0..k of A and rows 0..k of columns j..j + nc of B, all within the
        // extents checked above.
        unsafe {
            match (n - j).min(nc) {
                1 => gemm_cols::<A, 1>(cp, ldc, init, ap, lda, bp, ldb, m, k, j, r0, alpha),
                2 => gemm_cols::<A, 2>(cp, ldc, init, ap, lda, bp, ldb, m, k, j, r0, alpha),
                3 => gemm_cols::<A, 3>(cp, ldc, init, ap, lda, bp, ldb, m, k, j, r0, alpha),
                _ => gemm_cols::<A, 4>(cp, ldc, init, ap, lda, bp, ldb, m, k, j, r0, alpha),
            }
        }
        j += nc;
    }
}

/// `C += α·A·B` for contiguous column-major `A` (`m × k`), `B` (`k × n`), `C` (`m × n`).
#[inline(always)]
#[cfg(test)]
pub(crate) fn gemm_nn<A: Arith>(
    c: &mut [f64],
    a: &[f64],
    b: &[f64],
    m: usize,
    k: usize,
    n: usize,
    alpha: f64,
    lower: bool,
) {
    gemm::<A>(c, m, Init::Acc, a, m, b, k, m, k, n, alpha, lower);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kernels::{fma_available, Fused, Plain};

    /// The scalar dot-product form of `C = C₀ + α·A·B` (the same operations in the same order as
    /// every lane of a tile).
    fn reference<A: Arith>(c0: &[f64], a: &[f64], b: &[f64], m: usize, k: usize, n: usize, alpha: f64) -> Vec<f64> {
        let mut c = vec![0.0; m * n];
        for j in 0..n {
            for i in 0..m {
                let acc = (0..k).fold(0.0, |acc, p| A::madd(b[j * k + p], a[p * m + i], acc));
                c[j * m + i] = A::madd(alpha, acc, c0[j * m + i]);
            }
        }
        c
    }

    /// Every row count of the tiles and masked edges, bit for bit against [`reference`] (the
    /// lower triangle only for `lower` products). Up to 3 rows this is the scalar path; on a CPU
    /// with AVX-512F, `Fused` runs the 8-lane tiles from 16 rows on (up to two 24-row tiles and
    /// every edge here).
    fn check_gemm_edges<A: Arith>() {
        for m in (1..30).chain([40, 47, 48, 49, 55, 57, 64]) {
            for (k, n) in [(1, 1), (5, 3), (21, 21), (12, 7), (20, 13)] {
                let a: Vec<f64> = (0..m * k).map(|i| ((i * 37 % 101) as f64 * 0.013).sin()).collect();
                let b: Vec<f64> = (0..k * n).map(|i| ((i * 53 % 97) as f64 * 0.021).cos()).collect();
                let c0: Vec<f64> = (0..m * n).map(|i| (i as f64 * 0.3).sin()).collect();
                let mut c = vec![f64::NAN; m * n];
                gemm::<A>(&mut c, m, Init::From(&c0, m), &a, m, &b, k, m, k, n, -1.0, false);
                assert_eq!(c, reference::<A>(&c0, &a, &b, m, k, n, -1.0), "{m} {k} {n}");
                let mut c = c0.clone();
                gemm::<A>(&mut c, m, Init::Acc, &a, m, &b, k, m, k, n, 1.0, true);
                let want = reference::<A>(&c0, &a, &b, m, k, n, 1.0);
                for j in 0..n {
                    for i in j..m {
                        assert_eq!(c[j * m + i].to_bits(), want[j * m + i].to_bits(), "lower {m} {k} {n} ({i}, {j})");
                    }
                }
                let mut c = vec![f64::NAN; m * n];
                gemm::<A>(&mut c, m, Init::Zero, &a, m, &b, k, m, k, n, 1.0, false);
                assert_eq!(c, reference::<A>(&vec![0.0; m * n], &a, &b, m, k, n, 1.0), "zero {m} {k} {n}");
            }
        }
    }

    #[test]
    fn gemm_edges_match_the_scalar_form_bit_for_bit() {
        check_gemm_edges::<Plain>();
        if fma_available() {
            check_gemm_edges::<Fused>();
        }
    }
}
