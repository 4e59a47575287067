//! Inverse of the joint-space mass matrix by the ABA recursions (Pinocchio's `computeMinverse`):
//! forward dynamics with `v = 0`, no gravity and `τ = e_c` for every column `c` at once, so
//! `M⁻¹ e_c = ABA(q, 0, e_c)`.
//!
//! Backward, per one-DoF joint `i` with coordinate `k` (world frame, one 6 × nv block per body):
//! `u_i = e_kᵀ − oS_iᵀ P_i`, `P_i ← P_i + U_i D_i⁻¹ u_i`, `P_λ += P_i` (`P` is the articulated bias
//! force of every column). Root: a free-flyer has `A_0 = (I^A_0)⁻¹(oX*_0 [I₆ 0] − P_0)` and rows
//! `M⁻¹[0..6] = ⁰X_o A_0`; a fixed root `A_0 = 0`. Forward: `M⁻¹[k] = D_i⁻¹(u_i − U_iᵀ A_λ)`,
//! `A_i = A_λ + oS_i M⁻¹[k]`. O(nb·nv) operations on 6-vectors.

use nalgebra::{DMatrix, Vector6};

use super::aba::{articulated_pass, init_inertias, root_cholesky};
use super::data::Data;
use super::error::Result;
use super::kinematics::forward_kinematics;
use super::model::Model;
use super::motion::{Force, Motion};
use super::world::world_subspaces;

/// Computes `M(q)⁻¹` into `data.minv` (full, symmetric to round-off) and returns it; also leaves the
/// placements of [`forward_kinematics`], `data.o_s` and the ABA factors `data.aba_ia`, `aba_u`,
/// `aba_dinv`.
pub fn minverse<'a>(model: &Model, data: &'a mut Data, q: &[f64]) -> Result<&'a DMatrix<f64>> {
    forward_kinematics(model, data, q)?;
    world_subspaces(model, data);
    init_inertias(model, data);
    articulated_pass(model, data, None);
    minverse_from_factors(model, data)?;
    Ok(&data.minv)
}

#[inline]
fn load(w: &[f64]) -> Vector6<f64> {
    Vector6::from_column_slice(&w[..6])
}

#[inline]
fn store(w: &mut [f64], x: &Vector6<f64>) {
    w[..6].copy_from_slice(x.as_slice());
}

/// The column passes, from the ABA factors (`o_s`, `aba_ia` after the articulated pass, `aba_u`,
/// `aba_dinv`) of the current `q`.
pub(crate) fn minverse_from_factors(model: &Model, data: &mut Data) -> Result<()> {
    let nv = model.nv;
    let nb = model.bodies.len();
    let blk = 6 * nv;
    let w = &mut data.minv_work;
    let minv = &mut data.minv;
    w.fill(0.0);
    for i in (1..nb).rev() {
        let body = &model.bodies[i];
        let k = body.idx_v;
        let s = data.o_s[k].to_vector6();
        let u = data.aba_u[i];
        let dinv = data.aba_dinv[i];
        let (head, tail) = w.split_at_mut(i * blk);
        let wi = &mut tail[..blk];
        for c in 0..nv {
            let col = &mut wi[6 * c..6 * c + 6];
            let mut x = load(col);
            let uc = if c == k { 1.0 } else { 0.0 } - s.dot(&x);
            minv[(k, c)] = uc;
            x += u * (uc * dinv);
            store(col, &x);
        }
        let p = body.parent.unwrap_or(0);
        for (d, x) in head[p * blk..(p + 1) * blk].iter_mut().zip(wi.iter()) {
            *d += x;
        }
    }
    if model.has_floating_base() {
        let om = data.o_m_i[0];
        let chol = root_cholesky(&data.aba_ia[0])?;
        for c in 0..nv {
            let col = &mut w[6 * c..6 * c + 6];
            let mut rhs = -load(col);
            if c < 6 {
                let mut e = Vector6::zeros();
                e[c] = 1.0;
                rhs += om.act_force(&Force::from_vector6(&e)).to_vector6();
            }
            let a0 = chol.solve(&rhs);
            store(col, &a0);
            let row = om.act_inv_motion(&Motion::from_vector6(&a0)).to_vector6();
            for r in 0..6 {
                minv[(r, c)] = row[r];
            }
        }
    } else {
        w[..blk].fill(0.0);
    }
    for i in 1..nb {
        let body = &model.bodies[i];
        let k = body.idx_v;
        let s = data.o_s[k].to_vector6();
        let u = data.aba_u[i];
        let dinv = data.aba_dinv[i];
        let p = body.parent.unwrap_or(0);
        let (head, tail) = w.split_at_mut(i * blk);
        let wp = &head[p * blk..(p + 1) * blk];
        let wi = &mut tail[..blk];
        for c in 0..nv {
            let a = load(&wp[6 * c..]);
            let qdd = (minv[(k, c)] - u.dot(&a)) * dinv;
            minv[(k, c)] = qdd;
            store(&mut wi[6 * c..], &(a + s * qdd));
        }
    }
    Ok(())
}
