//! Forward dynamics and mechanical energy.

use nalgebra::DVector;

use super::crba::crba;
use super::data::Data;
use super::error::{check_vec, Result};
use super::kinematics::{forward_kinematics, forward_kinematics_vel};
use super::model::Model;
use super::rnea::nonlinear_effects;
use ocp_core::cholesky::{factor_in_place, solve_in_place};
use ocp_core::simd::Plain;

/// Forward dynamics `v̇ = M(q)⁻¹ (τ − h(q, v))` by CRBA, RNEA and a dense Cholesky factorisation.
///
/// `tau` is the full generalised force (length nv; its first six entries are a base wrench in base
/// axes, zero for an unactuated floating base). Result in `data.ddq`.
pub fn forward_dynamics<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    v: &[f64],
    tau: &[f64],
) -> Result<&'a DVector<f64>> {
    check_vec("tau", tau, model.nv)?;
    crba(model, data, q)?;
    nonlinear_effects(model, data, q, v)?;
    data.chol.copy_from(&data.mass_matrix);
    factor_in_place::<Plain>(data.chol.as_mut_slice(), model.nv)?;
    for k in 0..model.nv {
        data.ddq[k] = tau[k] - data.nle[k];
    }
    solve_in_place(data.chol.as_slice(), model.nv, data.ddq.as_mut_slice());
    Ok(&data.ddq)
}

/// Kinetic energy `T = ½ vᵀ M(q) v = Σ_i ½ v_iᵀ I_i v_i` (body twists from the forward pass).
pub fn kinetic_energy(model: &Model, data: &mut Data, q: &[f64], v: &[f64]) -> Result<f64> {
    forward_kinematics_vel(model, data, q, v)?;
    Ok(model.bodies.iter().zip(&data.v).map(|(b, vi)| b.inertia.kinetic_energy(vi)).sum())
}

/// Gravitational potential energy `V = −Σ_i m_i gᵀ c_i` (world CoMs, zero at the world origin).
pub fn potential_energy(model: &Model, data: &mut Data, q: &[f64]) -> Result<f64> {
    forward_kinematics(model, data, q)?;
    Ok(model
        .bodies
        .iter()
        .zip(&data.o_m_i)
        .map(|(b, m)| -b.inertia.mass * model.gravity.dot(&m.act_point(&b.inertia.com)))
        .sum())
}
