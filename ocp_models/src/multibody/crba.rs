//! Composite-rigid-body algorithm for the joint-space mass matrix (Featherstone, RBDA Table 6.2).
//!
//! Backward pass `I^c_λ(i) += λX*_i I^c_i ⁱX_λ` (composite inertias in body frames), then for every
//! joint `i`: `F = I^c_i S_i`, `M_ii = S_iᵀF`, and walking up the ancestors `j`: `F ← λX*_j F`,
//! `M_ji = M_ijᵀ = S_jᵀF`. A free-flyer's block is `M[0..6, 0..6] = I^c_0` (base axes, linear first).

use nalgebra::DMatrix;

use super::data::Data;
use super::error::Result;
use super::kinematics::{forward_kinematics, joint_motion};
use super::model::{JointType, Model};

/// Computes the mass matrix `M(q)` into `data.mass_matrix` (full, symmetric) and returns it; also
/// leaves the composite inertias in `data.ic` and the placements of [`forward_kinematics`].
pub fn crba<'a>(model: &Model, data: &'a mut Data, q: &[f64]) -> Result<&'a DMatrix<f64>> {
    forward_kinematics(model, data, q)?;
    let nb = model.bodies.len();
    for i in 0..nb {
        data.ic[i] = model.bodies[i].inertia;
    }
    for i in (1..nb).rev() {
        if let Some(p) = model.bodies[i].parent {
            let moved = data.ic[i].transformed(&data.li_m_i[i]);
            data.ic[p] = data.ic[p].add(&moved);
        }
    }
    let m = &mut data.mass_matrix;
    m.as_mut_slice().fill(0.0);
    for i in (1..nb).rev() {
        let iv = model.bodies[i].idx_v;
        let mut f = data.ic[i].mul_motion(&joint_motion(model, i));
        m[(iv, iv)] = joint_motion(model, i).dot(&f);
        let mut j = i;
        while let Some(p) = model.bodies[j].parent {
            f = data.li_m_i[j].act_force(&f);
            j = p;
            let body = &model.bodies[j];
            match body.joint {
                JointType::Revolute { .. } | JointType::Prismatic { .. } => {
                    let val = joint_motion(model, j).dot(&f);
                    m[(body.idx_v, iv)] = val;
                    m[(iv, body.idx_v)] = val;
                }
                JointType::FreeFlyer => {
                    let fv = f.to_vector6();
                    for k in 0..6 {
                        m[(body.idx_v + k, iv)] = fv[k];
                        m[(iv, body.idx_v + k)] = fv[k];
                    }
                }
                JointType::Fixed => {}
            }
        }
    }
    if model.has_floating_base() {
        let i0 = data.ic[0].to_matrix();
        for r in 0..6 {
            for c in 0..6 {
                m[(r, c)] = i0[(r, c)];
            }
        }
    }
    Ok(&data.mass_matrix)
}
