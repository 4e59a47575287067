//! Analytic derivatives of inverse dynamics, `∂τ/∂q`, `∂τ/∂v` and `∂τ/∂v̇ = M`, by the recursive
//! method of Carpentier & Mansard (RSS 2018; Pinocchio's `computeRNEADerivatives`), in world
//! coordinates.
//!
//! `∂/∂q` is along the tangent space: `q ⊕ δ` moves a free-flyer by `oM_B exp(δ)` (as
//! [`super::integrate`]) and a one-DoF joint by `q_k + δ_k`. Moving coordinate `k` of body `b`
//! (parent `λ`) turns the subtree of `b` rigidly about `oS_k`, so that for every body `i ⪰ b`
//! `∂oS_i = oS_k × oS_i`, `∂oI_i = oS_k ×* oI_i − oI_i oS_k×`, `∂ov_i = oS_k × ov_i + dVdq_k` and
//! `∂oa_i = oS_k × oa_i + dAdq_k + dVdq_k × ov_i` (columns of [`super::world`]). With
//! `of_i = oI_i oa_i + ov_i ×* oI_i ov_i`, this gives `∂of_i = oS_k ×* of_i + oI_i dAdq_k + B_i dVdq_k`,
//! `B_i = crf(ov_i) oI_i − oI_i crm(ov_i) + force_cross(oI_i ov_i)`. Summed over subtrees into
//! `oY_b = Σ oI_i`, `dY_b = Σ B_i`, `oF_b = Σ of_i`, and with `τ_l = oS_lᵀ oF_l`:
//! - rows `l ⪯ b` (ancestors, and `b` itself for a one-DoF joint):
//!   `∂τ_l/∂q_k = oS_lᵀ (oY_b dAdq_k + dY_b dVdq_k + oS_k ×* oF_b)` (the last term is zero for `l = k`);
//! - rows `l` of body `b` and of its descendants, columns `k` of their ancestors' coordinates:
//!   `∂τ_l/∂q_k = oS_lᵀ (oY dAdq_k + dY dVdq_k)` with `oY`, `dY` of `l`'s body (here the rotation of
//!   `oS_l` cancels the `×*` term), which also covers a free-flyer's own 6 × 6 block.
//!
//! For the velocities `∂ov_i/∂q̇_k = oS_k`, `∂oa_i/∂q̇_k = oS_k × ov_i + dAdv_k`, hence
//! `∂τ_l/∂q̇_k = oS_lᵀ (oY dAdv_k + dY oS_k)` with the subtree sums of the deeper of `l`'s and `k`'s
//! bodies; and `∂τ_l/∂q̈_k = oS_lᵀ oY oS_k = M_lk`.

use super::data::Data;
use super::error::{check_vec, Result};
use super::kinematics::forward_pass;
use super::model::Model;
use super::motion::Motion;
use super::spatial_matrix::{dot6, inertia_matrix_in, inertia_variation, mul_motion, tr_mul_motion};
use super::world::{world_motion_pass, world_subspaces};

/// Computes `∂τ/∂q` into `data.dtau_dq`, `∂τ/∂v` into `data.dtau_dv` and `∂τ/∂v̇ = M(q)` into
/// `data.mass_matrix` (full, symmetric), at `(q, v, v̇ = a)`; also writes `τ = RNEA(q, v, a)` into
/// `data.tau` and leaves the placements of [`super::forward_kinematics`] and the world quantities
/// `data.o_s`, `ov`, `oa`, `o_f`.
///
/// With a floating base, the base columns of `∂τ/∂q` depend on gravity only (moving the whole robot
/// leaves its body-frame velocities and accelerations unchanged).
pub fn rnea_derivatives(model: &Model, data: &mut Data, q: &[f64], v: &[f64], a: &[f64]) -> Result<()> {
    forward_pass(model, data, q, None, None, Motion::zero())?;
    check_vec("v", v, model.nv)?;
    check_vec("a", a, model.nv)?;
    world_subspaces(model, data);
    world_motion_pass(model, data, v, Some(a), true);
    backward_pass(model, data, true);
    Ok(())
}

/// Body forces, subtree sums and the three derivative matrices, from the world quantities of
/// [`world_motion_pass`] (with gravity). `with_mass` also writes `data.mass_matrix`.
pub(crate) fn backward_pass(model: &Model, data: &mut Data, with_mass: bool) {
    let nb = model.bodies.len();
    for i in 0..nb {
        let y = inertia_matrix_in(&model.bodies[i].inertia, &data.o_m_i[i]);
        let ov = data.ov[i];
        data.o_f[i] = mul_motion(&y, &data.oa[i]) + ov.cross_force(&mul_motion(&y, &ov));
        data.do_ycrb[i] = inertia_variation(&ov, &y);
        data.o_ycrb[i] = y;
    }
    data.dtau_dq.as_mut_slice().fill(0.0);
    data.dtau_dv.as_mut_slice().fill(0.0);
    if with_mass {
        data.mass_matrix.as_mut_slice().fill(0.0);
    }
    for i in (0..nb).rev() {
        let body = &model.bodies[i];
        let dofs = body.idx_v..body.idx_v + body.joint.nv();
        for j in dofs.clone() {
            body_column(model, data, i, j, with_mass);
        }
        if let Some(p) = body.parent {
            let (head, tail) = data.o_ycrb.split_at_mut(i);
            head[p] += &tail[0];
            let (head, tail) = data.do_ycrb.split_at_mut(i);
            head[p] += &tail[0];
            let f = data.o_f[i];
            data.o_f[p] += f;
        }
    }
}

/// Entries of coordinate `j` of body `i` (subtree sums complete): column `j` on the rows of `i` and
/// of its ancestors, and row `j` on the columns of the ancestors (column-major, `(r, c)` at
/// `c·nv + r`).
fn body_column(model: &Model, data: &mut Data, i: usize, j: usize, with_mass: bool) {
    let nv = model.nv;
    let body = &model.bodies[i];
    let (y, dy, f) = (&data.o_ycrb[i], &data.do_ycrb[i], data.o_f[i]);
    let s = data.o_s[j];
    data.tau[j] = s.dot(&f);
    let (dvdq, dadq, dadv) = (data.dv_dq_cols[j], data.da_dq_cols[j], data.da_dv_cols[j]);
    let fq = mul_motion(y, &dadq) + mul_motion(dy, &dvdq);
    let fv = mul_motion(y, &dadv) + mul_motion(dy, &s);
    let fa = mul_motion(y, &s);
    let fq_up = fq + s.cross_force(&f);
    let (ys, dyts) = (fa.to_vector6(), tr_mul_motion(dy, &s));
    let dq = data.dtau_dq.as_mut_slice();
    let dv = data.dtau_dv.as_mut_slice();
    let mm = data.mass_matrix.as_mut_slice();
    for l in body.idx_v..body.idx_v + body.joint.nv() {
        let sl = &data.o_s[l];
        dq[j * nv + l] = sl.dot(&fq);
        dv[j * nv + l] = sl.dot(&fv);
        if with_mass {
            mm[j * nv + l] = sl.dot(&fa);
        }
    }
    for &l in &data.ancestor_v[data.ancestor_v_start[i]..data.ancestor_v_start[i + 1]] {
        let sl = &data.o_s[l];
        dq[j * nv + l] = sl.dot(&fq_up);
        dv[j * nv + l] = sl.dot(&fv);
        dq[l * nv + j] = dot6(&ys, &data.da_dq_cols[l]) + dot6(&dyts, &data.dv_dq_cols[l]);
        dv[l * nv + j] = dot6(&ys, &data.da_dv_cols[l]) + dot6(&dyts, sl);
        if with_mass {
            let m = sl.dot(&fa);
            mm[j * nv + l] = m;
            mm[l * nv + j] = m;
        }
    }
}
