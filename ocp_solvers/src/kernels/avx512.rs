//! AVX-512 copies of the dense `Q` products of a 12-state, 12-control node (the benchmark LQR),
//! bit-identical to the 4-lane kernels.
//!
//! With 24 = 3 × 8 rows, `Wᵀ = [Fx Fu]ᵀ·V'xx` and the control columns of
//! `Q = L + [Fx Fu]ᵀ·W` fill whole 8-lane registers, where the 4-lane kernels form `W = V'xx·[Fx
//! Fu]` on 12 rows: the `Q` products issue about 1 100 FMA instructions per node instead of
//! about 1 900. Every entry is the same sum as in [`super::gemm`]: `Wᵀ[i, j] = Σ_p Fᵀ[i, p]·V[p, j]`
//! takes the products `V[j, p]·F[p, i]` of `W[j, i]` in the same order (an FMA's product
//! commutes), and `Q[i, j] = (Σ_p W[p, j]·Fᵀ[i, p]) + L[i, j]` as there, so the lanes round
//! alike — provided `V'xx` is exactly symmetric, as the pass leaves it at every running node (at
//! the last one it is the terminal model's `Lxx`: an `Lxx` asymmetric by round-off gives `Vᵀ`
//! instead of `V` there, equally valid, not the same bits). x86-64 only.

use std::arch::x86_64::*;
use std::sync::OnceLock;

/// States and controls of the node shape these kernels serve.
const N: usize = 12;
/// Rows of `[Fx Fu]ᵀ`, `Wᵀ` and `Q`.
const NZ: usize = 2 * N;

/// True when the CPU has AVX-512F (with AVX2 and FMA) and the environment variable
/// `OCP_NO_AVX512` is unset (it selects the 4-lane kernels, which give the same results bit for
/// bit, for A/B timing); tested once.
pub(crate) fn avx512_available() -> bool {
    static AVX512: OnceLock<bool> = OnceLock::new();
    *AVX512.get_or_init(|| {
        std::env::var_os("OCP_NO_AVX512").is_none()
            && super::fma_available()
            && std::arch::is_x86_feature_detected!("avx512f")
    })
}

/// `Wᵀ = Fᵀ·V` (`24 × 12`, into `wt`), then `Q[:, 12..24] = [Lxu; Luu] + Fᵀ·Wu` (all 24 rows)
/// and the lower part of `Qxx = Lxx + Fxᵀ·Wx` (rows `8⌊j/8⌋..12` of column `j`) into the
/// `24 × 24` `q`, for `ft = [Fx Fu]ᵀ` (`24 × 12`) and `V'xx = v` (`12 × 12`, symmetric), all
/// column-major. Writes every entry the 4-lane products write, and a few more above the
/// diagonals.
///
/// # Safety
/// [`avx512_available`] must be true.
///
/// # Panics
/// When a slice is shorter than its matrix.
#[target_feature(enable = "avx512f,avx2,fma")]
#[inline(never)]
#[allow(clippy::too_many_arguments)]
pub(crate) unsafe fn q_products_12(
    q: &mut [f64],
    wt: &mut [f64],
    ft: &[f64],
    v: &[f64],
    lxx: &[f64],
    lxu: &[f64],
    luu: &[f64],
) {
    assert!(q.len() >= NZ * NZ && wt.len() >= NZ * N && ft.len() >= NZ * N && v.len() >= N * N);
    assert!(lxx.len() >= N * N && lxu.len() >= N * N && luu.len() >= N * N);
    let (ftp, vp) = (ft.as_ptr(), v.as_ptr());
    // SAFETY (every block): the pointers address entries of the matrices whose lengths were
    // checked above (rows < 24 of columns < 12 of `ft`, `wt`; rows < 12 of columns < 12 of `v`,
    // `lxx`, `lxu`, `luu`; rows < 24 of columns < 24 of `q`).
    unsafe {
        // Wᵀ, six columns at a time (18 accumulators)
        let wtp = wt.as_mut_ptr();
        for j0 in [0, 6] {
            let mut acc = [[_mm512_setzero_pd(); 3]; 6];
            for p in 0..N {
                let a = [0, 1, 2].map(|r| _mm512_loadu_pd(ftp.add(p * NZ + 8 * r)));
                for (c, accc) in acc.iter_mut().enumerate() {
                    let s = _mm512_set1_pd(*vp.add((j0 + c) * N + p));
                    for r in 0..3 {
                        accc[r] = _mm512_fmadd_pd(s, a[r], accc[r]);
                    }
                }
            }
            for (c, accc) in acc.iter().enumerate() {
                for (r, accr) in accc.iter().enumerate() {
                    _mm512_storeu_pd(wtp.add((j0 + c) * NZ + 8 * r), *accr);
                }
            }
        }
        let (wtp, qp) = (wt.as_ptr(), q.as_mut_ptr());
        // control columns, all 24 rows: W[p, 12 + j] = Wᵀ[12 + j, p]
        for j0 in [0, 6] {
            let mut acc = [[_mm512_setzero_pd(); 3]; 6];
            for p in 0..N {
                let a = [0, 1, 2].map(|r| _mm512_loadu_pd(ftp.add(p * NZ + 8 * r)));
                for (c, accc) in acc.iter_mut().enumerate() {
                    let s = _mm512_set1_pd(*wtp.add(p * NZ + N + j0 + c));
                    for r in 0..3 {
                        accc[r] = _mm512_fmadd_pd(s, a[r], accc[r]);
                    }
                }
            }
            for (c, accc) in acc.iter().enumerate() {
                let j = j0 + c;
                // rows 0..12 from Lxu, 12..24 from Luu (the middle register straddles them)
                let (x, u) = (lxu.as_ptr().add(j * N), luu.as_ptr().add(j * N));
                let mid =
                    _mm512_insertf64x4::<1>(_mm512_castpd256_pd512(_mm256_loadu_pd(x.add(8))), _mm256_loadu_pd(u));
                let base = [_mm512_loadu_pd(x), mid, _mm512_loadu_pd(u.add(4))];
                for r in 0..3 {
                    _mm512_storeu_pd(qp.add((N + j) * NZ + 8 * r), _mm512_add_pd(accc[r], base[r]));
                }
            }
        }
        // Qxx, columns 0..8 over rows 0..12 (one 8-lane and one 4-lane register each)
        let mut lo = [_mm512_setzero_pd(); 8];
        let mut hi = [_mm256_setzero_pd(); 8];
        for p in 0..N {
            let a0 = _mm512_loadu_pd(ftp.add(p * NZ));
            let a1 = _mm256_loadu_pd(ftp.add(p * NZ + 8));
            for c in 0..8 {
                let w = *wtp.add(p * NZ + c);
                lo[c] = _mm512_fmadd_pd(_mm512_set1_pd(w), a0, lo[c]);
                hi[c] = _mm256_fmadd_pd(_mm256_set1_pd(w), a1, hi[c]);
            }
        }
        for c in 0..8 {
            let l = lxx.as_ptr().add(c * N);
            _mm512_storeu_pd(qp.add(c * NZ), _mm512_add_pd(lo[c], _mm512_loadu_pd(l)));
            _mm256_storeu_pd(qp.add(c * NZ + 8), _mm256_add_pd(hi[c], _mm256_loadu_pd(l.add(8))));
        }
        // Qxx, columns 8..12 over rows 8..12
        let mut acc = [_mm256_setzero_pd(); 4];
        for p in 0..N {
            let a = _mm256_loadu_pd(ftp.add(p * NZ + 8));
            for (c, accc) in acc.iter_mut().enumerate() {
                *accc = _mm256_fmadd_pd(_mm256_set1_pd(*wtp.add(p * NZ + 8 + c)), a, *accc);
            }
        }
        for (c, accc) in acc.iter().enumerate() {
            let j = 8 + c;
            _mm256_storeu_pd(qp.add(j * NZ + 8), _mm256_add_pd(*accc, _mm256_loadu_pd(lxx.as_ptr().add(j * N + 8))));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kernels::{gemm, transpose, Fused, Init};

    #[target_feature(enable = "avx2,fma")]
    unsafe fn four_lane(q: &mut [f64], w: &mut [f64], ft: &[f64], fx: &[f64], fu: &[f64], v: &[f64], l: [&[f64]; 3]) {
        let [lxx, lxu, luu] = l;
        let (wx, wu) = w.split_at_mut(N * N);
        gemm::<Fused>(wu, N, Init::Zero, v, N, fu, N, N, N, N, 1.0, false);
        gemm::<Fused>(&mut q[N * NZ..], NZ, Init::From(lxu, N), ft, NZ, wu, N, N, N, N, 1.0, false);
        gemm::<Fused>(&mut q[N * NZ + N..], NZ, Init::From(luu, N), &ft[N..], NZ, wu, N, N, N, N, 1.0, true);
        gemm::<Fused>(wx, N, Init::Zero, v, N, fx, N, N, N, N, 1.0, false);
        gemm::<Fused>(q, NZ, Init::From(lxx, N), ft, NZ, wx, N, N, N, N, 1.0, true);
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
        let mut ft = vec![0.0; NZ * N];
        // SAFETY: AVX2 and FMA are available (implied by avx512_available)
        unsafe {
            #[target_feature(enable = "avx2,fma")]
            unsafe fn t(ft: &mut [f64], fx: &[f64], fu: &[f64]) {
                transpose::<Fused>(ft, NZ, fx, N, N, N);
                transpose::<Fused>(&mut ft[N..], NZ, fu, N, N, N);
            }
            t(&mut ft, &fx, &fu);
        }
        let (mut q4, mut w4) = (vec![f64::NAN; NZ * NZ], vec![0.0; N * NZ]);
        let (mut q8, mut wt) = (vec![f64::NAN; NZ * NZ], vec![0.0; NZ * N]);
        // SAFETY: checked above
        unsafe {
            four_lane(&mut q4, &mut w4, &ft, &fx, &fu, &v, [&lxx, &lxu, &luu]);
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
