//! World-frame recursions shared by CRBA, ABA, M⁻¹ and the analytic derivatives (Pinocchio's `ov`,
//! `oa`, `J` and the `dVdq`, `dAdq`, `dAdv` columns of Carpentier & Mansard, RSS 2018).
//!
//! In world coordinates a body's spatial quantities add up along the path from the root, with no
//! transform between bodies: for body `i` with parent `λ` and velocity coordinate `k`,
//! `oS_k = oX_i S_i`, `ov_i = ov_λ + oS_k q̇_k`, `oa_i = oa_λ + oS_k q̈_k + ov_i × oS_k q̇_k`.
//! For a free-flyer `oS_{0..6} = oX_0` (the base-frame unit twists mapped to the world), and the
//! world itself has `ov = 0`, `oa = −(g, 0)` when gravity is an acceleration offset.

use nalgebra::Vector3;

use super::data::Data;
use super::kinematics::joint_motion;
use super::model::{JointType, Model};
use super::motion::Motion;

/// The world acceleration offset: `−(g, 0)` with gravity, zero without.
#[inline]
pub(crate) fn world_acceleration(model: &Model, gravity: bool) -> Motion {
    if gravity {
        Motion::new(-model.gravity, Vector3::zeros())
    } else {
        Motion::zero()
    }
}

/// Writes `data.o_s` (one world motion per velocity coordinate) from the placements `data.o_m_i`.
pub(crate) fn world_subspaces(model: &Model, data: &mut Data) {
    for (i, body) in model.bodies.iter().enumerate() {
        let om = &data.o_m_i[i];
        match body.joint {
            JointType::FreeFlyer => {
                for k in 0..3 {
                    let col = om.rotation.column(k).into_owned();
                    data.o_s[body.idx_v + k] = Motion::new(col, Vector3::zeros());
                    data.o_s[body.idx_v + 3 + k] = Motion::new(om.translation.cross(&col), col);
                }
            }
            JointType::Revolute { .. } | JointType::Prismatic { .. } => {
                data.o_s[body.idx_v] = om.act_motion(&joint_motion(model, i));
            }
            JointType::Fixed => {}
        }
    }
}

/// Twist `Σ_k oS_k x_k` of the root's velocity coordinates (zero for a fixed root).
#[inline]
pub(crate) fn root_motion(model: &Model, data: &Data, x: &[f64]) -> Motion {
    let mut m = Motion::zero();
    if model.has_floating_base() {
        for k in 0..6 {
            m += data.o_s[k] * x[k];
        }
    }
    m
}

/// World twists `data.ov`, accelerations `data.oa` (offset by [`world_acceleration`]) and the
/// per-coordinate columns, for velocity coordinate `k` of body `i` with parent `λ` (the world for
/// the root: `ov_λ = 0`, `oa_λ` the offset):
/// `dVdq_k = ov_λ × oS_k`, `dAdq_k = oa_λ × oS_k + ov_λ × dVdq_k`, `dAdv_k = dVdq_k + ov_i × oS_k`.
/// Needs `data.o_s` ([`world_subspaces`]); `a = None` means `q̈ = 0`.
pub(crate) fn world_motion_pass(model: &Model, data: &mut Data, v: &[f64], a: Option<&[f64]>, gravity: bool) {
    let offset = world_acceleration(model, gravity);
    let mut ov0 = Motion::zero();
    let mut oa0 = offset;
    if model.has_floating_base() {
        ov0 = root_motion(model, data, v);
        if let Some(a) = a {
            oa0 += root_motion(model, data, a);
        }
        for k in 0..6 {
            let s = data.o_s[k];
            data.dv_dq_cols[k] = Motion::zero();
            data.da_dq_cols[k] = offset.cross_motion(&s);
            data.da_dv_cols[k] = ov0.cross_motion(&s);
        }
    }
    data.ov[0] = ov0;
    data.oa[0] = oa0;
    for i in 1..model.bodies.len() {
        let body = &model.bodies[i];
        let p = body.parent.unwrap_or(0);
        let k = body.idx_v;
        let s = data.o_s[k];
        let (w, alpha) = (data.ov[p], data.oa[p]);
        let dvdq = w.cross_motion(&s);
        // ov_i × oS_k q̇_k = (ov_λ + oS_k q̇_k) × oS_k q̇_k = dVdq_k q̇_k.
        let mut oa = alpha + dvdq * v[k];
        if let Some(a) = a {
            oa += s * a[k];
        }
        data.ov[i] = w + s * v[k];
        data.oa[i] = oa;
        data.dv_dq_cols[k] = dvdq;
        data.da_dq_cols[k] = alpha.cross_motion(&s) + w.cross_motion(&dvdq);
        data.da_dv_cols[k] = dvdq + dvdq;
    }
}
