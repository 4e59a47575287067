//! Analytic derivatives of forward dynamics (Carpentier & Mansard, RSS 2018; Pinocchio's
//! `computeABADerivatives`).
//!
//! Differentiating `RNEA(q, v, FD(q, v, τ)) = τ` gives, with `v̇ = FD(q, v, τ)` from ABA,
//! `∂v̇/∂q = −M⁻¹ ∂τ/∂q|_(q, v, v̇)`, `∂v̇/∂v = −M⁻¹ ∂τ/∂v|_(q, v, v̇)` and `∂v̇/∂τ = M⁻¹`, with
//! `M⁻¹` from the ABA factors ([`super::minverse`]) and the RNEA derivatives of
//! [`super::rnea_derivatives`] (`∂/∂q` along the tangent space).

use ocp_core::simd::{axpy, Plain};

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

/// `out = −A·B` for square column-major matrices of one size, column by column
/// (`out_c = −Σ_k A_k B_kc`, skipping zero `B_kc`).
fn neg_mul(a: &DMatrix<f64>, b: &DMatrix<f64>, out: &mut DMatrix<f64>) {
    let n = a.nrows();
    let (a, b) = (a.as_slice(), b.as_slice());
    for (c, oc) in out.as_mut_slice().chunks_exact_mut(n).enumerate() {
        oc.fill(0.0);
        for k in 0..n {
            let bkc = b[c * n + k];
            if bkc != 0.0 {
                axpy::<Plain>(oc, -bkc, &a[k * n..(k + 1) * n]);
            }
        }
    }
}
