//! Articulated-body algorithm: forward dynamics `v̇ = M(q)⁻¹(τ − h(q, v))` in O(n) (Featherstone,
//! RBDA Table 7.1), in world coordinates as Pinocchio's `aba` (no transforms between bodies).
//!
//! Pass 1 (root to leaves): `oS_i = oX_i S_i`, `ov_i = ov_λ + oS_i q̇_i`, `c_i = ov_i × oS_i q̇_i`,
//! `I^A_i = oI_i`, `p^A_i = ov_i ×* oI_i ov_i`.
//! Pass 2 (leaves to root), one-DoF joints: `U_i = I^A_i oS_i`, `D_i = oS_iᵀ U_i`,
//! `u_i = τ_i − oS_iᵀ p^A_i`, `I^a = I^A_i − U_i D_i⁻¹ U_iᵀ`, `p^a = p^A_i + I^a c_i + U_i D_i⁻¹ u_i`,
//! then `I^A_λ += I^a`, `p^A_λ += p^a`.
//! Root: a free-flyer has `oa_0 = (I^A_0)⁻¹(oX*_0 τ_0 − p^A_0)` and `v̇_0 = ⁰X_o(oa_0 + (g, 0))`; a
//! fixed root has `oa_0 = −(g, 0)` (gravity enters as a root acceleration offset).
//! Pass 3 (root to leaves): `a' = oa_λ + c_i`, `q̈_i = D_i⁻¹(u_i − U_iᵀ a')`, `oa_i = a' + oS_i q̈_i`.

use nalgebra::{Cholesky, DVector, Matrix6};

use super::data::Data;
use super::error::{check_vec, MultibodyError, Result};
use super::kinematics::forward_pass;
use super::model::Model;
use super::motion::{Force, Motion};
use super::spatial_matrix::{dot6, inertia_matrix_in};
use super::world::{root_motion, world_acceleration, world_subspaces};

/// Forward dynamics by ABA; `v̇` written into `data.ddq` and returned.
///
/// `tau` is the full generalised force (length nv; with a floating base its first six entries are a
/// base wrench in base axes). Also leaves the placements of [`super::forward_kinematics`] (bodies
/// and frames), `data.o_s`, the world twists `data.ov`, the world accelerations `data.oa` (gravity
/// offset included) and the `data.aba_*` factors. Agrees with [`super::forward_dynamics`] (CRBA +
/// Cholesky) to round-off.
pub fn aba<'a>(model: &Model, data: &'a mut Data, q: &[f64], v: &[f64], tau: &[f64]) -> Result<&'a DVector<f64>> {
    check_vec("tau", tau, model.nv)?;
    forward_pass(model, data, q, None, None, Motion::zero())?;
    check_vec("v", v, model.nv)?;
    world_subspaces(model, data);
    velocity_pass(model, data, v);
    articulated_pass(model, data, Some(tau));
    acceleration_pass(model, data, tau)?;
    Ok(&data.ddq)
}

/// Pass 1: world twists, `c_i`, and `I^A_i = oI_i`, `p^A_i = ov_i ×* oI_i ov_i`.
fn velocity_pass(model: &Model, data: &mut Data, v: &[f64]) {
    data.ov[0] = root_motion(model, data, v);
    data.aba_c[0] = Motion::zero();
    for i in 1..model.bodies.len() {
        let body = &model.bodies[i];
        let p = body.parent.unwrap_or(0);
        let sq = data.o_s[body.idx_v] * v[body.idx_v];
        data.ov[i] = data.ov[p] + sq;
        data.aba_c[i] = data.ov[p].cross_motion(&sq);
    }
    for i in 0..model.bodies.len() {
        let y = inertia_matrix_in(&model.bodies[i].inertia, &data.o_m_i[i]);
        let ov = data.ov[i];
        let h = Force::from_vector6(&(y * ov.to_vector6()));
        data.aba_ia[i] = y;
        data.aba_pa[i] = ov.cross_force(&h);
    }
}

/// World inertias `I^A_i = oI_i` only (no velocity), for M⁻¹.
pub(crate) fn init_inertias(model: &Model, data: &mut Data) {
    for i in 0..model.bodies.len() {
        data.aba_ia[i] = inertia_matrix_in(&model.bodies[i].inertia, &data.o_m_i[i]);
    }
}

/// Pass 2 over the one-DoF joints: `U_i`, `D_i⁻¹` and the articulated inertias; with `tau`, also
/// `u_i` and the bias forces `p^A`.
pub(crate) fn articulated_pass(model: &Model, data: &mut Data, tau: Option<&[f64]>) {
    for i in (1..model.bodies.len()).rev() {
        let body = &model.bodies[i];
        let p = body.parent.unwrap_or(0);
        let s = data.o_s[body.idx_v].to_vector6();
        let ia = data.aba_ia[i];
        let u = ia * s;
        let dinv = 1.0 / s.dot(&u);
        let ia_a: Matrix6<f64> = ia - u * (u.transpose() * dinv);
        data.aba_u[i] = u;
        data.aba_dinv[i] = dinv;
        data.aba_ia[p] += ia_a;
        if let Some(tau) = tau {
            let pa = data.aba_pa[i].to_vector6();
            let uu = tau[body.idx_v] - s.dot(&pa);
            data.aba_uu[i] = uu;
            let pa_a = pa + ia_a * data.aba_c[i].to_vector6() + u * (uu * dinv);
            data.aba_pa[p] += Force::from_vector6(&pa_a);
        }
    }
}

/// Root acceleration and pass 3, into `data.oa` and `data.ddq`.
fn acceleration_pass(model: &Model, data: &mut Data, tau: &[f64]) -> Result<()> {
    let offset = world_acceleration(model, true);
    if model.has_floating_base() {
        let om = data.o_m_i[0];
        let wrench = om.act_force(&Force::new(
            nalgebra::Vector3::new(tau[0], tau[1], tau[2]),
            nalgebra::Vector3::new(tau[3], tau[4], tau[5]),
        ));
        let chol = root_cholesky(&data.aba_ia[0])?;
        let oa0 = Motion::from_vector6(&chol.solve(&(wrench - data.aba_pa[0]).to_vector6()));
        data.oa[0] = oa0;
        let a0 = om.act_inv_motion(&(oa0 - offset)).to_vector6();
        for k in 0..6 {
            data.ddq[k] = a0[k];
        }
    } else {
        data.oa[0] = offset;
    }
    for i in 1..model.bodies.len() {
        let body = &model.bodies[i];
        let p = body.parent.unwrap_or(0);
        let k = body.idx_v;
        let a = data.oa[p] + data.aba_c[i];
        let qdd = (data.aba_uu[i] - dot6(&data.aba_u[i], &a)) * data.aba_dinv[i];
        data.ddq[k] = qdd;
        data.oa[i] = a + data.o_s[k] * qdd;
    }
    Ok(())
}

/// Cholesky factor of the root's articulated inertia (6×6, on the stack).
pub(crate) fn root_cholesky(ia: &Matrix6<f64>) -> Result<Cholesky<f64, nalgebra::U6>> {
    Cholesky::new(*ia).ok_or(MultibodyError::NotPositiveDefinite { row: 0, pivot: ia[(0, 0)] })
}
