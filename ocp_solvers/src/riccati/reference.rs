//! The reference Riccati step: one knot's backward and forward step written plainly with
//! nalgebra, no SIMD, no sparsity, no decoupling. It is the specification of the tuned step
//! ([`super::KnotKernels`]) and its oracle in the tests (`riccati/tests.rs`).
//!
//! Backward, for the knot's blocks and the next value function `(V'x, V'xx)`:
//!
//! ```text
//! Qx  = Lx  + Fxᵀ V'x            Qu  = Lu  + Fuᵀ V'x
//! Qxx = Lxx + Fxᵀ V'xx Fx        Qxu = Lxu + Fxᵀ V'xx Fu        Quu = Luu + Fuᵀ V'xx Fu
//! H   = Quu + shift·I = L Lᵀ     k   = H⁻¹ Qu                   K   = H⁻¹ Qux
//! Vx  = Qx − Qxu k               Vxx = Qxx − Qxu K + preg·I
//! ```
//!
//! (the solver's control update is `u = ū − α·k − K·δx`, so `k` and `K` carry the sign of a
//! gradient). Forward: `u = ū − α·k − K·δx`.

use ocp_core::{ActionData, DMatrix, DVector};

/// The result of one reference backward step.
#[derive(Debug, Clone)]
pub struct ReferenceStep {
    /// `K = H⁻¹ Qux` (`nu × ndx`).
    pub k: DMatrix<f64>,
    /// `k = H⁻¹ Qu`.
    pub kff: DVector<f64>,
    /// `Vx = Qx − Qxu k`.
    pub vx: DVector<f64>,
    /// `Vxx = Qxx − Qxu K + preg·I`.
    pub vxx: DMatrix<f64>,
    /// `Qu·k`.
    pub qu_k: f64,
    /// `[Qx; Qu]`.
    pub qv: DVector<f64>,
}

/// The backward step of the knot `d` (reading the lower triangles of `Lxx` and `Luu`, as the
/// tuned step does), or `None` when `Quu + shift·I` is not positive definite.
pub fn backward_step(
    d: &ActionData,
    vx1: &DVector<f64>,
    vxx1: &DMatrix<f64>,
    shift: f64,
    preg: f64,
) -> Option<ReferenceStep> {
    let (ndx, nu) = (d.l.ndx(), d.l.nu());
    let lower = |m: &DMatrix<f64>| {
        let l = m.lower_triangle();
        &l + l.transpose() - DMatrix::from_diagonal(&m.diagonal())
    };
    let (fx, fu) = (&d.fx, &d.fu);
    let qx = &d.l.lx + fx.tr_mul(vx1);
    let qu = &d.l.lu + fu.tr_mul(vx1);
    let qxx = lower(&d.l.lxx) + fx.tr_mul(&(vxx1 * fx));
    let qxu = &d.l.lxu + fx.tr_mul(&(vxx1 * fu));
    let quu = lower(&d.l.luu) + fu.tr_mul(&(vxx1 * fu));
    let h = quu + DMatrix::identity(nu, nu) * shift;
    let chol = h.cholesky()?;
    let kff = chol.solve(&qu);
    let k = chol.solve(&qxu.transpose());
    let vx = &qx - &qxu * &kff;
    let mut vxx = &qxx - &qxu * &k + DMatrix::identity(ndx, ndx) * preg;
    vxx = (&vxx + vxx.transpose()) * 0.5;
    let qu_k = qu.dot(&kff);
    let mut qv = DVector::zeros(ndx + nu);
    qv.rows_mut(0, ndx).copy_from(&qx);
    qv.rows_mut(ndx, nu).copy_from(&qu);
    Some(ReferenceStep { k, kff, vx, vxx, qu_k, qv })
}

/// The forward step `u = ū − α·k − K·δx`.
pub fn control(us: &DVector<f64>, kff: &DVector<f64>, k: &DMatrix<f64>, dx: &DVector<f64>, alpha: f64) -> DVector<f64> {
    us - kff * alpha - k * dx
}
