//! Inverse of the joint-space mass matrix by the ABA recursions (Pinocchio's `computeMinverse`):
//! forward dynamics with `v = 0`, no gravity and `τ = e_c` for every column `c` at once, so
//! `M⁻¹ e_c = ABA(q, 0, e_c)`.
//!
//! Backward, per one-DoF joint `i` with coordinate `k` (world frame, one 6 × nv block per body):
//! `u_i = e_kᵀ − oS_iᵀ P_i`, `P_i ← P_i + U_i D_i⁻¹ u_i`, `P_λ += P_i` (`P` is the articulated bias
//! force of every column). Root: a free-flyer has `A_0 = (I^A_0)⁻¹(oX*_0 [I₆ 0] − P_0)` and rows
//! `M⁻¹[0..6] = ⁰X_o A_0`; a fixed root `A_0 = 0`. Forward: `M⁻¹[k] = D_i⁻¹(u_i − U_iᵀ A_λ)`,
//! `A_i = A_λ + oS_i M⁻¹[k]`, for the columns `c ≥ k` only (a child's coordinates follow its
//! parent's, so it reads only columns its parent has computed); the lower triangle is copied from
//! the upper one. O(nb·nv) operations on 6-vectors.

use nalgebra::{DMatrix, Vector6};

use super::aba::{articulated_pass, init_inertias, root_cholesky};
use super::data::Data;
use super::error::Result;
use super::kinematics::forward_pass;
use super::model::Model;
use super::motion::{Force, Motion};
use super::world::world_subspaces;

/// Computes `M(q)⁻¹` into `data.minv` (full, symmetric) and returns it; also leaves the
/// placements of [`super::forward_kinematics`], `data.o_s` and the ABA factors `data.aba_ia`,
/// `aba_u`, `aba_dinv`.
pub fn minverse<'a>(model: &Model, data: &'a mut Data, q: &[f64]) -> Result<&'a DMatrix<f64>> {
    forward_pass(model, data, q, None, None, Motion::zero())?;
    world_subspaces(model, data);
    init_inertias(model, data);
    articulated_pass(model, data, None);
    minverse_from_factors(model, data)?;
    Ok(&data.minv)
}

/// The column passes, from the ABA factors (`o_s`, `aba_ia` after the articulated pass, `aba_u`,
/// `aba_dinv`) of the current `q`. The backward pass visits only the columns of each subtree (the
/// others stay zero).
pub(crate) fn minverse_from_factors(model: &Model, data: &mut Data) -> Result<()> {
    let nv = model.nv;
    let nb = model.bodies.len();
    let minv = &mut data.minv;
    let w = &mut data.minv_work;
    minv.as_mut_slice().fill(0.0);
    for i in 0..nb {
        for &c in &data.subtree_v[data.subtree_v_start[i]..data.subtree_v_start[i + 1]] {
            w[i * nv + c] = Vector6::zeros();
        }
    }
    for i in (1..nb).rev() {
        let body = &model.bodies[i];
        let (k, p) = (body.idx_v, body.parent.unwrap_or(0));
        let s = data.o_s[k].to_vector6();
        let ud = data.aba_u[i] * data.aba_dinv[i];
        for &c in &data.subtree_v[data.subtree_v_start[i]..data.subtree_v_start[i + 1]] {
            let mut x = w[i * nv + c];
            let uc = if c == k { 1.0 } else { 0.0 } - s.dot(&x);
            minv[(k, c)] = uc;
            x += ud * uc;
            w[i * nv + c] = x;
            w[p * nv + c] += x;
        }
    }
    if model.has_floating_base() {
        let om = data.o_m_i[0];
        let chol = root_cholesky(&data.aba_ia[0])?;
        for c in 0..nv {
            let mut rhs = -w[c];
            if c < 6 {
                let mut e = Vector6::zeros();
                e[c] = 1.0;
                rhs += om.act_force(&Force::from_vector6(&e)).to_vector6();
            }
            let a0 = chol.solve(&rhs);
            w[c] = a0;
            let row = om.act_inv_motion(&Motion::from_vector6(&a0)).to_vector6();
            for r in 0..6 {
                minv[(r, c)] = row[r];
            }
        }
    } else {
        w[..nv].fill(Vector6::zeros());
    }
    for i in 1..nb {
        let body = &model.bodies[i];
        let (k, p) = (body.idx_v, body.parent.unwrap_or(0));
        let s = data.o_s[k].to_vector6();
        let (u, dinv) = (data.aba_u[i], data.aba_dinv[i]);
        for c in k..nv {
            let a = w[p * nv + c];
            let qdd = (minv[(k, c)] - u.dot(&a)) * dinv;
            minv[(k, c)] = qdd;
            w[i * nv + c] = a + s * qdd;
        }
    }
    for c in 0..nv {
        for r in c + 1..nv {
            minv[(r, c)] = minv[(c, r)];
        }
    }
    Ok(())
}
