//! Configuration-space operations on `q` and `v` (layout in [`super::model`]): the root placement,
//! the neutral configuration, and `q ⊕ v·dt`.

use nalgebra::{Quaternion, UnitQuaternion, Vector3};

use super::error::{check_vec, MultibodyError, Result};
use super::model::Model;
use super::motion::Motion;
use super::se3::Se3;

/// Placement of the root body `oM_0` read from `q`: the base placement of a floating base (its
/// quaternion normalised), the root's fixed placement otherwise.
///
/// Errors: wrong size, non-finite entries, or a quaternion norm farther than 1e-3 from 1.
pub fn root_placement(model: &Model, q: &[f64]) -> Result<Se3> {
    check_vec("q", q, model.nq)?;
    if !model.has_floating_base() {
        return Ok(model.bodies[0].placement);
    }
    let quat = Quaternion::new(q[6], q[3], q[4], q[5]);
    let n = quat.norm();
    if (n - 1.0).abs() > 1e-3 {
        return Err(MultibodyError::BadQuaternion { norm: n });
    }
    let uq = UnitQuaternion::new_unchecked(quat / n);
    Ok(Se3::from_quaternion(&uq, Vector3::new(q[0], q[1], q[2])))
}

/// The neutral configuration: base at the origin with the identity orientation, zero joint coordinates.
pub fn neutral(model: &Model) -> Vec<f64> {
    let mut q = vec![0.0; model.nq];
    if model.has_floating_base() {
        q[6] = 1.0;
    }
    q
}

/// `q ⊕ v·dt` on the configuration manifold, written into `out` (length nq):
/// a floating base moves by the SE(3) exponential of its body twist, `oM_B ← oM_B · exp(dt·(v_B, ω_B))`
/// (exact for a constant body twist; the quaternion is renormalised), the joints by `q_j + dt·q̇_j`.
pub fn integrate(model: &Model, q: &[f64], v: &[f64], dt: f64, out: &mut [f64]) -> Result<()> {
    let m = root_placement(model, q)?;
    check_vec("v", v, model.nv)?;
    if out.len() != model.nq {
        return Err(MultibodyError::WrongSize { what: "out", expected: model.nq, got: out.len() });
    }
    if !dt.is_finite() {
        return Err(MultibodyError::NonFinite { what: "dt", index: 0 });
    }
    if model.has_floating_base() {
        let xi = Motion::new(Vector3::new(v[0], v[1], v[2]) * dt, Vector3::new(v[3], v[4], v[5]) * dt);
        let step = Se3::exp(&xi);
        let p1 = m.act_point(&step.translation);
        let quat = UnitQuaternion::new_normalize(Quaternion::new(q[6], q[3], q[4], q[5]));
        let quat1 = UnitQuaternion::new_normalize((quat * UnitQuaternion::from_scaled_axis(xi.angular)).into_inner());
        out[0] = p1.x;
        out[1] = p1.y;
        out[2] = p1.z;
        out[3] = quat1.i;
        out[4] = quat1.j;
        out[5] = quat1.k;
        out[6] = quat1.w;
    }
    for body in &model.bodies[1..] {
        out[body.idx_q] = q[body.idx_q] + dt * v[body.idx_v];
    }
    Ok(())
}

/// Writes a base placement into `q[0..7]` (quaternion `x, y, z, w` with `w ≥ 0`).
pub fn write_base(m: &Se3, q: &mut [f64]) {
    let rot = nalgebra::Rotation3::from_matrix_unchecked(m.rotation);
    let mut uq = UnitQuaternion::from_rotation_matrix(&rot);
    if uq.w < 0.0 {
        uq = UnitQuaternion::new_unchecked(-uq.into_inner());
    }
    q[0] = m.translation.x;
    q[1] = m.translation.y;
    q[2] = m.translation.z;
    q[3] = uq.i;
    q[4] = uq.j;
    q[5] = uq.k;
    q[6] = uq.w;
}
