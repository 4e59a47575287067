//! Recursive Newton–Euler inverse dynamics (Featherstone, RBDA Table 5.1) and its special cases.
//!
//! Forward pass as in [`super::kinematics`] with the root acceleration offset by gravity,
//! `a_0 = v̇_B − ᴮX_o·(g, 0)` (so gravity needs no per-body force); then per body
//! `f_i = I_i a_i + v_i ×* I_i v_i`, and backward `τ_i = S_iᵀ f_i`, `f_λ(i) += λX*_i f_i`.
//! For a free-flyer `τ[0..6] = f_0`: the base wrench in base axes, about the base origin.
//! The result satisfies `τ = M(q)·v̇ + h(q, v)`, `h = C(q, v)·v + g(q)`.

use nalgebra::DVector;

use super::data::Data;
use super::error::{check_vec, Result};
use super::kinematics::{forward_pass, joint_motion, motion_pass};
use super::model::{JointType, Model};
use super::motion::Motion;

fn gravity_offset(model: &Model, data: &Data) -> Motion {
    // −g expressed in the root frame (the root placement is written first by forward_pass).
    Motion::new(-data.o_m_i[0].rotation.tr_mul(&model.gravity), nalgebra::Vector3::zeros())
}

fn rnea_impl(model: &Model, data: &mut Data, q: &[f64], v: &[f64], a: Option<&[f64]>, gravity: bool) -> Result<()> {
    forward_pass(model, data, q, None, None, Motion::zero())?;
    check_vec("v", v, model.nv)?;
    if let Some(a) = a {
        check_vec("a", a, model.nv)?;
    }
    let g = if gravity { gravity_offset(model, data) } else { Motion::zero() };
    motion_pass(model, data, v, a, g);
    backward_pass(model, data);
    Ok(())
}

/// RNEA backward pass from the body twists/accelerations in `data`, into `data.tau`.
fn backward_pass(model: &Model, data: &mut Data) {
    for i in 0..model.bodies.len() {
        let inertia = &model.bodies[i].inertia;
        let h = inertia.mul_motion(&data.v[i]);
        data.f[i] = inertia.mul_motion(&data.a[i]) + data.v[i].cross_force(&h);
    }
    for i in (0..model.bodies.len()).rev() {
        let body = &model.bodies[i];
        match body.joint {
            JointType::Revolute { .. } | JointType::Prismatic { .. } => {
                data.tau[body.idx_v] = joint_motion(model, i).dot(&data.f[i]);
                let fp = data.li_m_i[i].act_force(&data.f[i]);
                if let Some(p) = body.parent {
                    data.f[p] += fp;
                }
            }
            JointType::FreeFlyer => {
                let f = data.f[i].to_vector6();
                for k in 0..6 {
                    data.tau[body.idx_v + k] = f[k];
                }
            }
            JointType::Fixed => {}
        }
    }
}

/// Nonlinear effects `h(q, v)` into `data.nle`, reusing the placements of the last forward-kinematics
/// call (which must have been made at the same `q`). For simulators and controllers that evaluate
/// several quantities at one `q`; `v` must have length nv (checked) and be finite.
pub fn nonlinear_effects_same_q(model: &Model, data: &mut Data, v: &[f64]) {
    let g = gravity_offset(model, data);
    motion_pass(model, data, v, None, g);
    backward_pass(model, data);
    data.nle.copy_from(&data.tau);
}

/// Inverse dynamics `τ = RNEA(q, v, v̇) = M v̇ + C v + g`; written into `data.tau` and returned.
pub fn rnea<'a>(model: &Model, data: &'a mut Data, q: &[f64], v: &[f64], a: &[f64]) -> Result<&'a DVector<f64>> {
    rnea_impl(model, data, q, v, Some(a), true)?;
    Ok(&data.tau)
}

/// Nonlinear effects `h(q, v) = RNEA(q, v, 0)`; written into `data.nle` and returned.
pub fn nonlinear_effects<'a>(model: &Model, data: &'a mut Data, q: &[f64], v: &[f64]) -> Result<&'a DVector<f64>> {
    rnea_impl(model, data, q, v, None, true)?;
    data.nle.copy_from(&data.tau);
    Ok(&data.nle)
}

/// Generalised gravity `g(q) = RNEA(q, 0, 0)`; written into `data.tau` and returned.
pub fn generalized_gravity<'a>(model: &Model, data: &'a mut Data, q: &[f64]) -> Result<&'a DVector<f64>> {
    let zeros = [0.0; 64];
    if model.nv <= zeros.len() {
        rnea_impl(model, data, q, &zeros[..model.nv], None, true)?;
    } else {
        let z = vec![0.0; model.nv];
        rnea_impl(model, data, q, &z, None, true)?;
    }
    Ok(&data.tau)
}

/// Coriolis/centrifugal term `C(q, v)·v = RNEA(q, v, 0)` without gravity; written into `data.tau`.
pub fn coriolis_term<'a>(model: &Model, data: &'a mut Data, q: &[f64], v: &[f64]) -> Result<&'a DVector<f64>> {
    rnea_impl(model, data, q, v, None, false)?;
    Ok(&data.tau)
}
