//! The centroidal state and the base motion seen by the controllers, from a simulator's (or an
//! estimator's) configuration and velocity.

use super::error::LoopError;
use crate::robot::{center_of_mass, Data, Model};
use nalgebra::{Rotation3, UnitQuaternion, Vector3};

/// The centroidal state `[p, rpy, v, ω]` in the local frame L (origin at the base xy, rotated by
/// the base yaw) and the yaw rotation, from the simulator's configuration and velocity.
pub fn centroidal_state(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    v: &[f64],
) -> Result<([f64; 12], Rotation3<f64>), LoopError> {
    let rot = UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(q[6], q[3], q[4], q[5]));
    let (roll, pitch, yaw) = rot.euler_angles();
    let rz = Rotation3::from_axis_angle(&Vector3::z_axis(), yaw);
    let com = center_of_mass(model, data, q).map_err(LoopError::from_display)?;
    let p = rz.inverse() * Vector3::new(com[0] - q[0], com[1] - q[1], com[2]);
    let lin = rz.inverse() * (rot * Vector3::new(v[0], v[1], v[2]));
    let ang = rz.inverse() * (rot * Vector3::new(v[3], v[4], v[5]));
    Ok(([p[0], p[1], p[2], roll, pitch, 0.0, lin[0], lin[1], lin[2], ang[0], ang[1], ang[2]], rz))
}

/// Base orientation `[roll, pitch, yaw]` and base velocity `[vx, vy, ωz]` of `(q, v)`: the
/// horizontal velocity in the heading frame (yaw only) and the world yaw rate — the frame the
/// velocity commands are given in.
pub fn base_motion(q: &[f64], v: &[f64]) -> ([f64; 3], [f64; 3]) {
    let rot = UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(q[6], q[3], q[4], q[5]));
    let (roll, pitch, yaw) = rot.euler_angles();
    let heading = Rotation3::from_axis_angle(&Vector3::z_axis(), yaw);
    let lin = heading.inverse() * (rot * Vector3::new(v[0], v[1], v[2]));
    let wz = (rot * Vector3::new(v[3], v[4], v[5]))[2];
    ([roll, pitch, yaw], [lin[0], lin[1], wz])
}
