//! `gemm`'s register tiles with 8-lane AVX-512 columns, for CPUs that have AVX-512F.
//!
//! Every entry of `C` is formed as in the 4-lane tiles of `gemm.rs` — the accumulator starts at
//! zero, takes `b[p, j]·a[i, p] + acc` for `p = 0, 1, …, k−1` as one FMA each, then meets `C₀` by
//! the same addition, subtraction or FMA — and the same entries are computed (the column groups of
//! `lower` products start on the same rows), so the results equal the 4-lane tiles' bit for bit;
//! only the number of rows per instruction doubles.

use super::gemm::InitAt;
use std::sync::OnceLock;

/// True when the CPU has AVX-512F (and the AVX2 + FMA set of the 4-lane kernels).
pub(super) fn avx512_available() -> bool {
    static AVX512: OnceLock<bool> = OnceLock::new();
    *AVX512.get_or_init(|| {
        #[cfg(target_arch = "x86_64")]
        {
            super::fma_available() && std::arch::is_x86_feature_detected!("avx512f")
        }
        #[cfg(not(target_arch = "x86_64"))]
        {
            false
        }
    })
}

#[cfg(target_arch = "x86_64")]
mod x86 {
    use super::InitAt;
    use std::arch::x86_64::*;

    /// Vector `v` of an 8V-row tile column at `p` (masked by `tail` for the last of a `MASKED`
    /// tile).
    #[inline(always)]
    unsafe fn load<const V: usize, const MASKED: bool>(p: *const f64, v: usize, tail: __mmask8) -> __m512d {
        if MASKED && v == V - 1 {
            _mm512_maskz_loadu_pd(tail, p)
        } else {
            _mm512_loadu_pd(p)
        }
    }

    /// An `8V × NC` tile: `C[0..8V, 0..NC] = init + α·A[0..8V, 0..k]·B[0..k, 0..NC]` (pointers at
    /// the tile's entries, as in `gemm.rs`'s `gemm_tile`).
    ///
    /// # Safety
    /// As `gemm_tile`: every addressed entry in bounds (the lanes of `tail` only, in the last 8 rows
    /// of a `MASKED` tile); the CPU has AVX-512F.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    unsafe fn tile<const V: usize, const NC: usize, const MASKED: bool>(
        c: *mut f64,
        ldc: usize,
        init: InitAt,
        a: *const f64,
        lda: usize,
        b: *const f64,
        ldb: usize,
        k: usize,
        alpha: f64,
        tail: __mmask8,
    ) {
        let mut acc = [[_mm512_setzero_pd(); V]; NC];
        let mut ap = a;
        for p in 0..k {
            let mut av = [_mm512_setzero_pd(); V];
            for v in 0..V {
                av[v] = load::<V, MASKED>(ap.add(8 * v), v, tail);
            }
            for q in 0..NC {
                let s = _mm512_set1_pd(*b.add(q * ldb + p));
                for v in 0..V {
                    acc[q][v] = _mm512_fmadd_pd(s, av[v], acc[q][v]);
                }
            }
            ap = ap.wrapping_add(lda);
        }
        let al = _mm512_set1_pd(alpha);
        for q in 0..NC {
            let out = c.add(q * ldc);
            for v in 0..V {
                let base = match init {
                    InitAt::Acc => load::<V, MASKED>(out.add(8 * v), v, tail),
                    InitAt::Zero => _mm512_setzero_pd(),
                    InitAt::From(c0, ld0) => load::<V, MASKED>(c0.add(q * ld0 + 8 * v), v, tail),
                };
                let r = match init {
                    InitAt::Zero if alpha == 1.0 => acc[q][v],
                    _ if alpha == 1.0 => _mm512_add_pd(acc[q][v], base),
                    _ if alpha == -1.0 => _mm512_sub_pd(base, acc[q][v]),
                    _ => _mm512_fmadd_pd(al, acc[q][v], base),
                };
                if MASKED && v == V - 1 {
                    _mm512_mask_storeu_pd(out.add(8 * v), tail, r);
                } else {
                    _mm512_storeu_pd(out.add(8 * v), r);
                }
            }
        }
    }

    /// Columns `j..j + NC` over rows `r0..m`: 24-row tiles, then the edge in one 8-, 16- or
    /// 24-row tile whose last 8 rows are masked when they pass `m`.
    ///
    /// # Safety
    /// As [`tile`] for rows `r0..m` of columns `j..j + NC`.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    unsafe fn cols<const NC: usize>(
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
        let mut i = r0;
        while i + 24 <= m {
            tile::<3, NC, false>(c.add(j * ldc + i), ldc, at(i), a.add(i), lda, bj, ldb, k, alpha, 0xff);
            i += 24;
        }
        let rem = m - i;
        let (ci, ai) = (c.add(j * ldc + i), a.add(i));
        // the first `r mod 8` lanes (`r` is not a multiple of 8 in the masked arms)
        let tail = |r: usize| ((1u32 << (r % 8)) - 1) as __mmask8;
        match rem {
            0 => {}
            8 => tile::<1, NC, false>(ci, ldc, at(i), ai, lda, bj, ldb, k, alpha, 0xff),
            16 => tile::<2, NC, false>(ci, ldc, at(i), ai, lda, bj, ldb, k, alpha, 0xff),
            1..=7 => tile::<1, NC, true>(ci, ldc, at(i), ai, lda, bj, ldb, k, alpha, tail(rem)),
            9..=15 => tile::<2, NC, true>(ci, ldc, at(i), ai, lda, bj, ldb, k, alpha, tail(rem)),
            _ => tile::<3, NC, true>(ci, ldc, at(i), ai, lda, bj, ldb, k, alpha, tail(rem)),
        }
    }

    /// `gemm` with 8-lane tiles over groups of 4 columns: a `lower` product's group from column
    /// `j` starts at row `4⌊j/4⌋` as in the 4-lane version (which groups 4 columns there too), so
    /// the same entries are computed.
    ///
    /// # Safety
    /// The extents were checked by `gemm`; the CPU has AVX-512F.
    #[target_feature(enable = "avx512f,avx2,fma")]
    #[allow(clippy::too_many_arguments)]
    pub(in crate::kernels) unsafe fn gemm(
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
        let mut j = 0;
        while j < n {
            let r0 = if lower { (j.min(m) / 4) * 4 } else { 0 };
            match (n - j).min(4) {
                1 => cols::<1>(c, ldc, init, a, lda, b, ldb, m, k, j, r0, alpha),
                2 => cols::<2>(c, ldc, init, a, lda, b, ldb, m, k, j, r0, alpha),
                3 => cols::<3>(c, ldc, init, a, lda, b, ldb, m, k, j, r0, alpha),
                _ => cols::<4>(c, ldc, init, a, lda, b, ldb, m, k, j, r0, alpha),
            }
            j += 4;
        }
    }
}

#[cfg(target_arch = "x86_64")]
pub(super) use x86::gemm;
