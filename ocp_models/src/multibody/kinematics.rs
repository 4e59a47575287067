//! Forward kinematics: body and frame placements, twists and spatial accelerations; frame velocities
//! and classical accelerations (including the drift `J̇·v`).
//!
//! Recursion (Featherstone, RBDA §3.3, in body coordinates), for body `i` with parent `λ(i)`:
//! `oM_i = oM_λ · λM_i(q_i)`, `v_i = ⁱX_λ v_λ + S_i q̇_i`, `a_i = ⁱX_λ a_λ + S_i q̈_i + v_i × S_i q̇_i`,
//! where `ⁱX_λ` is the inverse motion action of `λM_i`. For a floating root, `S = I₆`, so `v_0 = v[0..6]`
//! and `a_0 = v̇[0..6]` (body-frame quantities); a fixed root has `v_0 = a_0 = 0`.

use nalgebra::{Matrix3, Vector3};

use super::configuration::root_placement;
use super::data::Data;
use super::error::{check_vec, Result};
use super::model::{JointType, Model};
use super::motion::Motion;
use super::se3::Se3;

/// Frame in which a frame velocity, acceleration or Jacobian is expressed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ReferenceFrame {
    /// The frame's own axes, at its origin (Pinocchio `LOCAL`).
    Local,
    /// World axes, at the frame origin (Pinocchio `LOCAL_WORLD_ALIGNED`).
    LocalWorldAligned,
}

/// Rotation by `θ` about the unit axis `a`: `cosθ·I + sinθ·[a]× + (1 − cosθ)·a aᵀ` (Rodrigues).
#[inline]
pub(crate) fn axis_rotation(a: &Vector3<f64>, theta: f64) -> Matrix3<f64> {
    let (s, c) = theta.sin_cos();
    let t = 1.0 - c;
    Matrix3::new(
        c + t * a.x * a.x,
        t * a.x * a.y - s * a.z,
        t * a.x * a.z + s * a.y,
        t * a.x * a.y + s * a.z,
        c + t * a.y * a.y,
        t * a.y * a.z - s * a.x,
        t * a.x * a.z - s * a.y,
        t * a.y * a.z + s * a.x,
        c + t * a.z * a.z,
    )
}

/// The parent → body transform `λM_i(q_i)` and the joint motion `S_i q̇_i`.
#[inline]
pub(crate) fn joint_transform(model: &Model, i: usize, q: &[f64]) -> Se3 {
    let body = &model.bodies[i];
    match body.joint {
        JointType::Revolute { axis } => {
            let r = axis_rotation(&axis, q[body.idx_q]);
            Se3::new(body.placement.rotation * r, body.placement.translation)
        }
        JointType::Prismatic { axis } => Se3::new(
            body.placement.rotation,
            body.placement.translation + body.placement.rotation * (axis * q[body.idx_q]),
        ),
        JointType::FreeFlyer | JointType::Fixed => body.placement,
    }
}

/// Motion subspace of a one-DoF joint as a unit motion: `S_i = (0, axis)` (revolute),
/// `(axis, 0)` (prismatic); zero for the root.
#[inline]
pub(crate) fn joint_motion(model: &Model, i: usize) -> Motion {
    match model.bodies[i].joint {
        JointType::Revolute { axis } => Motion::new(Vector3::zeros(), axis),
        JointType::Prismatic { axis } => Motion::new(axis, Vector3::zeros()),
        JointType::FreeFlyer | JointType::Fixed => Motion::zero(),
    }
}

/// Calls `f(k, s)` for each velocity coordinate `k` of body `i` with its unit motion `s` mapped to
/// the world (`oX_i e_k` for a free-flyer's six, `oX_i S_i` for a one-DoF joint; nothing for a
/// fixed root), from the placements in `data.o_m_i`.
#[inline]
pub(crate) fn for_each_world_unit_motion(model: &Model, data: &Data, i: usize, mut f: impl FnMut(usize, Motion)) {
    let body = &model.bodies[i];
    let om = &data.o_m_i[i];
    match body.joint {
        JointType::FreeFlyer => {
            for k in 0..6 {
                let mut e = Motion::zero();
                if k < 3 {
                    e.linear[k] = 1.0;
                } else {
                    e.angular[k - 3] = 1.0;
                }
                f(body.idx_v + k, om.act_motion(&e));
            }
        }
        JointType::Revolute { .. } | JointType::Prismatic { .. } => {
            f(body.idx_v, om.act_motion(&joint_motion(model, i)))
        }
        JointType::Fixed => {}
    }
}

/// Shared forward pass. `root_acc` is the base spatial acceleration offset (e.g. `−g` for RNEA).
pub(crate) fn forward_pass(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    v: Option<&[f64]>,
    a: Option<&[f64]>,
    root_acc: Motion,
) -> Result<()> {
    let base = root_placement(model, q)?;
    if let Some(v) = v {
        check_vec("v", v, model.nv)?;
    }
    if let Some(a) = a {
        check_vec("a", a, model.nv)?;
    }
    data.o_m_i[0] = base;
    data.li_m_i[0] = base;
    for i in 1..model.bodies.len() {
        let p = model.bodies[i].parent.unwrap_or(0);
        let li = joint_transform(model, i, q);
        data.li_m_i[i] = li;
        data.o_m_i[i] = data.o_m_i[p].compose(&li);
    }
    for (k, f) in model.frames.iter().enumerate() {
        data.o_m_f[k] = data.o_m_i[f.body].compose(&f.placement);
    }
    if let Some(v) = v {
        motion_pass(model, data, v, a, root_acc);
    }
    Ok(())
}

/// Velocity/acceleration recursion using the placements already in `data.li_m_i` (sizes checked by
/// the caller).
pub(crate) fn motion_pass(model: &Model, data: &mut Data, v: &[f64], a: Option<&[f64]>, root_acc: Motion) {
    let floating = model.has_floating_base();
    data.v[0] = if floating {
        Motion::new(Vector3::new(v[0], v[1], v[2]), Vector3::new(v[3], v[4], v[5]))
    } else {
        Motion::zero()
    };
    let a0 = match a {
        Some(a) if floating => Motion::new(Vector3::new(a[0], a[1], a[2]), Vector3::new(a[3], a[4], a[5])),
        _ => Motion::zero(),
    };
    data.a[0] = a0 + root_acc;
    for i in 1..model.bodies.len() {
        let body = &model.bodies[i];
        let p = body.parent.unwrap_or(0);
        let li = &data.li_m_i[i];
        let s = joint_motion(model, i);
        let sq = s * v[body.idx_v];
        let vi = li.act_inv_motion(&data.v[p]) + sq;
        let mut ai = li.act_inv_motion(&data.a[p]) + vi.cross_motion(&sq);
        if let Some(a) = a {
            ai += s * a[body.idx_v];
        }
        data.v[i] = vi;
        data.a[i] = ai;
    }
}

/// Placements of all bodies (`data.o_m_i`, `data.li_m_i`) and frames (`data.o_m_f`).
pub fn forward_kinematics(model: &Model, data: &mut Data, q: &[f64]) -> Result<()> {
    forward_pass(model, data, q, None, None, Motion::zero())
}

/// Placements plus body twists `data.v` and spatial accelerations `data.a` (gravity not included).
/// With `a = 0` the accelerations are the velocity-product (drift) terms.
pub fn forward_kinematics_acc(model: &Model, data: &mut Data, q: &[f64], v: &[f64], a: &[f64]) -> Result<()> {
    forward_pass(model, data, q, Some(v), Some(a), Motion::zero())
}

/// Placements plus body twists `data.v` (accelerations set to the drift terms, as with `a = 0`).
pub fn forward_kinematics_vel(model: &Model, data: &mut Data, q: &[f64], v: &[f64]) -> Result<()> {
    forward_pass(model, data, q, Some(v), None, Motion::zero())
}

/// World placement of frame `frame` (valid after any forward-kinematics call).
pub fn frame_placement(model: &Model, data: &Data, frame: usize) -> Result<Se3> {
    model.check_frame(frame)?;
    Ok(data.o_m_f[frame])
}

/// Twist of a frame, `(v, ω)` of its origin, in the requested axes (needs [`forward_kinematics_vel`]).
pub fn frame_velocity(model: &Model, data: &Data, frame: usize, rf: ReferenceFrame) -> Result<Motion> {
    model.check_frame(frame)?;
    let f = &model.frames[frame];
    let local = f.placement.act_inv_motion(&data.v[f.body]);
    Ok(match rf {
        ReferenceFrame::Local => local,
        ReferenceFrame::LocalWorldAligned => {
            let r = &data.o_m_f[frame].rotation;
            Motion::new(r * local.linear, r * local.angular)
        }
    })
}

/// Classical acceleration of a frame: linear part `d²p/dt²` of its origin and angular part `ω̇`, in the
/// requested axes (needs [`forward_kinematics_acc`]). From the spatial acceleration `a_f = (a, α)`
/// and twist `(v, ω)` in frame axes: `p̈ = a + ω × v`. Called after `forward_kinematics_acc(q, v, 0)`
/// it returns the acceleration bias `J̇·v` of the frame.
pub fn frame_classical_acceleration(model: &Model, data: &Data, frame: usize, rf: ReferenceFrame) -> Result<Motion> {
    model.check_frame(frame)?;
    let f = &model.frames[frame];
    let vl = f.placement.act_inv_motion(&data.v[f.body]);
    let al = f.placement.act_inv_motion(&data.a[f.body]);
    let local = Motion::new(al.linear + vl.angular.cross(&vl.linear), al.angular);
    Ok(match rf {
        ReferenceFrame::Local => local,
        ReferenceFrame::LocalWorldAligned => {
            let r = &data.o_m_f[frame].rotation;
            Motion::new(r * local.linear, r * local.angular)
        }
    })
}

/// Acceleration bias `J̇(q, v)·v` of a frame (classical: linear part is the acceleration of the frame
/// origin when `v̇ = 0`), in the requested axes. Runs `forward_kinematics_acc(q, v, 0)` internally.
pub fn frame_acceleration_bias(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    v: &[f64],
    frame: usize,
    rf: ReferenceFrame,
) -> Result<Motion> {
    forward_kinematics_vel(model, data, q, v)?;
    frame_classical_acceleration(model, data, frame, rf)
}
