//! AVX-512 copies of the dense `Q` products of a 12-state, 12-control node (the benchmark LQR),
//! bit-identical to the 4-lane kernels.
//!
//! With 24 = 3 × 8 rows, `Wᵀ = [Fx Fu]ᵀ·V'xx` and the control columns of
//! `Q = L + [Fx Fu]ᵀ·W` fill whole 8-lane registers, where the 4-lane kernels form `W = V'xx·[Fx
//! Fu]` on 12 rows: the `Q` products issue about 1 100 FMA instructions per node instead of
//! about 1 900. Every entry is the same sum as in [`super::gemm`]: `Wᵀ[i, j] = Σ_p Fᵀ[i, p]·V[p, j]`
//! takes the products `V[j, p]·F[p, i]` of `W[j, i]` in the same order (an FMA's product
//! commutes), and `Q[i, j] = (Σ_p W[p, j]·Fᵀ[i, p]) + L[i, j]` as there, so the lanes round
//! alike (test `the_avx512_q_products_equal_the_four_lane_ones_bit_for_bit` in `ddp/backward.rs`)
//! — provided `V'xx` is exactly symmetric, as the pass leaves it at every running node (at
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
