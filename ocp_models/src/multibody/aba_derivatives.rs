//! Analytic derivatives of forward dynamics (Carpentier & Mansard, RSS 2018; Pinocchio's
//! `computeABADerivatives`).
//!
//! Differentiating `RNEA(q, v, FD(q, v, τ)) = τ` gives, with `v̇ = FD(q, v, τ)` from ABA,
//! `∂v̇/∂q = −M⁻¹ ∂τ/∂q|_(q, v, v̇)`, `∂v̇/∂v = −M⁻¹ ∂τ/∂v|_(q, v, v̇)` and `∂v̇/∂τ = M⁻¹`, with
//! `M⁻¹` from the ABA factors ([`super::minverse`]) and the RNEA derivatives of
//! [`super::rnea_derivatives`] (`∂/∂q` along the tangent space).

use nalgebra::DMatrix;

use super::aba::aba;
use super::data::Data;
use super::error::Result;
use super::minverse::minverse_from_factors;
use super::model::Model;
use super::rnea_derivatives::backward_pass;
use super::world::world_motion_pass;

/// Computes `v̇ = FD(q, v, τ)` into `data.ddq`, `∂v̇/∂q` into `data.ddq_dq`, `∂v̇/∂v` into
/// `data.ddq_dv` and `∂v̇/∂τ = M⁻¹` into `data.minv`. Also leaves `∂τ/∂q`, `∂τ/∂v` at
/// `(q, v, v̇)` in `data.dtau_dq`, `data.dtau_dv` and `RNEA(q, v, v̇)` (= τ to round-off) in
/// `data.tau`; `data.mass_matrix` is not written.
pub fn aba_derivatives(model: &Model, data: &mut Data, q: &[f64], v: &[f64], tau: &[f64]) -> Result<()> {
    aba(model, data, q, v, tau)?;
    minverse_from_factors(model, data)?;
    // Borrow v̇ out of `data` for the world pass (an empty vector does not allocate).
    let ddq = std::mem::take(&mut data.ddq);
    world_motion_pass(model, data, v, Some(ddq.as_slice()), true);
    data.ddq = ddq;
    backward_pass(model, data, false);
    neg_mul(&data.minv, &data.dtau_dq, &mut data.ddq_dq);
    neg_mul(&data.minv, &data.dtau_dv, &mut data.ddq_dv);
    Ok(())
}

/// `out = −A·B` for square column-major matrices of one size `n`, by 4 × 4 blocks of `out` held in
/// registers (`out_rc = −Σ_k A_rk B_kc`). For `n ≥ 4` the last block row and column start at
/// `n − 4` (overlapping the previous ones, which recomputes a few entries identically); smaller
/// matrices take the plain triple loop. Every entry is the same sequence of separate multiplies and
/// adds on either path, so the AVX build (4 lanes) gives the same bits as the baseline (2 lanes).
#[inline(always)]
fn neg_mul_kernel(a: &DMatrix<f64>, b: &DMatrix<f64>, out: &mut DMatrix<f64>) {
    let n = a.nrows();
    let (a, b, o) = (a.as_slice(), b.as_slice(), out.as_mut_slice());
    if n < 4 {
        for c in 0..n {
            for r in 0..n {
                o[c * n + r] = -(0..n).map(|k| a[k * n + r] * b[c * n + k]).sum::<f64>();
            }
        }
        return;
    }
    let starts = || (0..n).step_by(4).map(move |s| s.min(n - 4));
    for c in starts() {
        let bc: [&[f64]; 4] = std::array::from_fn(|j| &b[(c + j) * n..(c + j + 1) * n]);
        for r in starts() {
            let mut acc = [[0.0f64; 4]; 4];
            let cols = a.chunks_exact(n).zip(bc[0]).zip(bc[1]).zip(bc[2]).zip(bc[3]);
            for ((((ak, &b0), &b1), &b2), &b3) in cols {
                let ak = &ak[r..r + 4];
                for (accj, bkc) in acc.iter_mut().zip([b0, b1, b2, b3]) {
                    for t in 0..4 {
                        accj[t] += ak[t] * bkc;
                    }
                }
            }
            for (j, accj) in acc.iter().enumerate() {
                for t in 0..4 {
                    o[(c + j) * n + r + t] = -accj[t];
                }
            }
        }
    }
}

/// `out = −A·B` (see [`neg_mul_kernel`]), compiled for AVX when the CPU has it.
fn neg_mul(a: &DMatrix<f64>, b: &DMatrix<f64>, out: &mut DMatrix<f64>) {
    #[cfg(target_arch = "x86_64")]
    {
        if std::arch::is_x86_feature_detected!("avx") {
            // SAFETY: AVX is available (checked just above).
            unsafe { neg_mul_avx(a, b, out) };
            return;
        }
    }
    neg_mul_kernel(a, b, out);
}

/// [`neg_mul_kernel`] with the 4 × 4 block in four AVX registers (one per column of the block):
/// per `k`, `acc_j += A[r..r+4, k] · B_k,c+j` by a separate multiply and add, as the baseline.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx")]
unsafe fn neg_mul_avx(a: &DMatrix<f64>, b: &DMatrix<f64>, out: &mut DMatrix<f64>) {
    use std::arch::x86_64::{_mm256_add_pd, _mm256_loadu_pd, _mm256_mul_pd, _mm256_set1_pd, _mm256_setzero_pd};
    use std::arch::x86_64::{_mm256_storeu_pd, _mm256_xor_pd};
    let n = a.nrows();
    if n < 4 {
        return neg_mul_kernel(a, b, out);
    }
    let (a, b, o) = (a.as_slice(), b.as_slice(), out.as_mut_slice());
    let starts = || (0..n).step_by(4).map(move |s| s.min(n - 4));
    for c in starts() {
        let bc: [&[f64]; 4] = std::array::from_fn(|j| &b[(c + j) * n..(c + j + 1) * n]);
        for r in starts() {
            let mut acc = [_mm256_setzero_pd(); 4];
            let cols = a.chunks_exact(n).zip(bc[0]).zip(bc[1]).zip(bc[2]).zip(bc[3]);
            for ((((ak, &b0), &b1), &b2), &b3) in cols {
                let ak = &ak[r..r + 4];
                // SAFETY: `ak` has 4 readable entries.
                let av = unsafe { _mm256_loadu_pd(ak.as_ptr()) };
                for (accj, bkc) in acc.iter_mut().zip([b0, b1, b2, b3]) {
                    *accj = _mm256_add_pd(*accj, _mm256_mul_pd(av, _mm256_set1_pd(bkc)));
                }
            }
            for (j, accj) in acc.iter().enumerate() {
                let dst = &mut o[(c + j) * n + r..(c + j) * n + r + 4];
                // SAFETY: `dst` has 4 writable entries.
                unsafe { _mm256_storeu_pd(dst.as_mut_ptr(), _mm256_xor_pd(*accj, _mm256_set1_pd(-0.0))) };
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn product_paths_agree_bit_for_bit() {
        for n in [1, 3, 4, 7, 18, 30] {
            let a = DMatrix::from_fn(n, n, |r, c| ((r * 7 + c * 3) as f64 * 0.37).sin());
            let b = DMatrix::from_fn(n, n, |r, c| ((r * 5 + c * 11) as f64 * 0.23).cos());
            let (mut o1, mut o2) = (DMatrix::zeros(n, n), DMatrix::zeros(n, n));
            neg_mul(&a, &b, &mut o1);
            neg_mul_kernel(&a, &b, &mut o2);
            assert!(o1.iter().zip(o2.iter()).all(|(x, y)| x.to_bits() == y.to_bits()));
            assert!((o1 + &a * &b).amax() < 1e-13);
        }
    }
}
