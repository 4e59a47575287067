//! Derivatives of frame velocities and accelerations (Pinocchio's
//! `computeForwardKinematicsDerivatives`, `getFrameVelocityDerivatives`,
//! `getFrameAccelerationDerivatives`), along the tangent space of `q`.
//!
//! The derivative of a frame *placement* along `q ⊕ δ` is its Jacobian ([`super::frame_jacobian_into`]).
//! For a frame on body `i` and a velocity coordinate `k` of an ancestor (or of `i`), with the world
//! columns of [`super::world`] (`oS_k`, `dVdq_k`, `dAdq_k`, `dAdv_k`):
//! `∂ov_i/∂q_k = oS_k × ov_i + dVdq_k`, `∂ov_i/∂q̇_k = oS_k`,
//! `∂oa_i/∂q_k = oS_k × oa_i + dAdq_k + dVdq_k × ov_i`, `∂oa_i/∂q̇_k = oS_k × ov_i + dAdv_k`,
//! `∂oa_i/∂q̈_k = oS_k`. Expressed in the frame (`LOCAL`), `x_f = ᶠX_o ox` and `∂ᶠX_o/∂q_k =
//! −ᶠX_o [oS_k ×]`, so `∂v_f/∂q_k = ᶠX_o dVdq_k` and `∂a_f/∂q_k = ᶠX_o (dAdq_k + dVdq_k × ov_i)`.
//! In `LOCAL_WORLD_ALIGNED` axes `x = (ox_v + ox_ω × p, ox_ω)` at the frame origin `p`, whose
//! derivative is `∂p/∂q_k = oS_k,v + oS_k,ω × p`. Coordinates of other branches give zero columns.

use nalgebra::DMatrix;

use super::data::Data;
use super::error::{MultibodyError, Result};
use super::kinematics::{forward_pass, ReferenceFrame};
use super::model::Model;
use super::motion::Motion;
use super::world::{world_motion_pass, world_subspaces};

/// Runs [`super::forward_kinematics_acc`] (placements, body twists `data.v`, accelerations `data.a`,
/// gravity excluded) and fills the world columns `data.o_s`, `dv_dq_cols`, `da_dq_cols`,
/// `da_dv_cols` and the world twists and accelerations `data.ov`, `data.oa` that the frame
/// derivatives read.
pub fn kinematics_derivatives(model: &Model, data: &mut Data, q: &[f64], v: &[f64], a: &[f64]) -> Result<()> {
    forward_pass(model, data, q, Some(v), Some(a), Motion::zero())?;
    world_subspaces(model, data);
    world_motion_pass(model, data, v, Some(a), false);
    Ok(())
}

/// Spatial acceleration of a frame, `(a, α)` of its origin in the requested axes (needs
/// [`super::forward_kinematics_acc`]): `ᶠX_i a_i`, rotated to world axes for `LocalWorldAligned`.
/// Its linear part is the spatial, not the classical, acceleration (see
/// [`super::frame_classical_acceleration`]).
pub fn frame_acceleration(model: &Model, data: &Data, frame: usize, rf: ReferenceFrame) -> Result<Motion> {
    model.check_frame(frame)?;
    let f = &model.frames[frame];
    let local = f.placement.act_inv_motion(&data.a[f.body]);
    Ok(match rf {
        ReferenceFrame::Local => local,
        ReferenceFrame::LocalWorldAligned => {
            let r = &data.o_m_f[frame].rotation;
            Motion::new(r * local.linear, r * local.angular)
        }
    })
}

/// Derivatives of one frame quantity along one coordinate, in the requested axes.
#[derive(Clone, Copy, Default)]
struct Column {
    v_dq: Motion,
    v_dv: Motion,
    a_dq: Motion,
    a_dv: Motion,
}

/// Values and columns of the frame on body `b` at world origin `p`: `(v_f, a_f)` in `rf` axes and,
/// per coordinate `k`, the derivative columns.
struct FrameView {
    rf: ReferenceFrame,
    /// World → frame transform, for `Local`.
    inv: super::se3::Se3,
    p: nalgebra::Vector3<f64>,
    ov: Motion,
    oa: Motion,
}

impl FrameView {
    fn new(model: &Model, data: &Data, frame: usize, rf: ReferenceFrame) -> Self {
        let of = data.o_m_f[frame];
        let b = model.frames[frame].body;
        FrameView { rf, inv: of.inverse(), p: of.translation, ov: data.ov[b], oa: data.oa[b] }
    }

    /// A world spatial vector (at the world origin) in the requested axes at the frame origin.
    fn express(&self, x: &Motion) -> Motion {
        match self.rf {
            ReferenceFrame::Local => self.inv.act_motion(x),
            ReferenceFrame::LocalWorldAligned => Motion::new(x.linear + x.angular.cross(&self.p), x.angular),
        }
    }

    fn values(&self) -> (Motion, Motion) {
        (self.express(&self.ov), self.express(&self.oa))
    }

    fn column(&self, data: &Data, k: usize) -> Column {
        let s = data.o_s[k];
        let (dvdq, dadq, dadv) = (data.dv_dq_cols[k], data.da_dq_cols[k], data.da_dv_cols[k]);
        let a_dv = self.express(&(s.cross_motion(&self.ov) + dadv));
        match self.rf {
            ReferenceFrame::Local => Column {
                v_dq: self.express(&dvdq),
                v_dv: self.express(&s),
                a_dq: self.express(&(dadq + dvdq.cross_motion(&self.ov))),
                a_dv,
            },
            ReferenceFrame::LocalWorldAligned => {
                let dp = s.linear + s.angular.cross(&self.p);
                let dv = s.cross_motion(&self.ov) + dvdq;
                let da = s.cross_motion(&self.oa) + dadq + dvdq.cross_motion(&self.ov);
                let mut v_dq = self.express(&dv);
                v_dq.linear += self.ov.angular.cross(&dp);
                let mut a_dq = self.express(&da);
                a_dq.linear += self.oa.angular.cross(&dp);
                Column { v_dq, v_dv: self.express(&s), a_dq, a_dv }
            }
        }
    }
}

fn check_out(model: &Model, outs: &mut [&mut DMatrix<f64>]) -> Result<()> {
    for out in outs.iter_mut() {
        if out.nrows() != 6 || out.ncols() != model.nv {
            return Err(MultibodyError::WrongSize {
                what: "derivative (6 x nv)",
                expected: 6 * model.nv,
                got: out.len(),
            });
        }
        out.as_mut_slice().fill(0.0);
    }
    Ok(())
}

fn write(out: &mut DMatrix<f64>, col: usize, m: &Motion) {
    for r in 0..3 {
        out[(r, col)] = m.linear[r];
        out[(r + 3, col)] = m.angular[r];
    }
}

/// Calls `f(k)` for every velocity coordinate of the frame's body and of its ancestors.
fn for_each_coordinate(model: &Model, frame: usize, mut f: impl FnMut(usize)) {
    let mut b = Some(model.frames[frame].body);
    while let Some(i) = b {
        let body = &model.bodies[i];
        (body.idx_v..body.idx_v + body.joint.nv()).for_each(&mut f);
        b = body.parent;
    }
}

/// `∂v_f/∂q` and `∂v_f/∂v` (= the frame Jacobian) of the frame twist [`super::frame_velocity`], each
/// 6 × nv, from [`kinematics_derivatives`].
pub fn frame_velocity_derivatives(
    model: &Model,
    data: &Data,
    frame: usize,
    rf: ReferenceFrame,
    dv_dq: &mut DMatrix<f64>,
    dv_dv: &mut DMatrix<f64>,
) -> Result<()> {
    model.check_frame(frame)?;
    check_out(model, &mut [&mut *dv_dq, &mut *dv_dv])?;
    let view = FrameView::new(model, data, frame, rf);
    for_each_coordinate(model, frame, |k| {
        let c = view.column(data, k);
        write(dv_dq, k, &c.v_dq);
        write(dv_dv, k, &c.v_dv);
    });
    Ok(())
}

/// Derivatives of the frame twist and of its spatial acceleration [`frame_acceleration`]:
/// `∂v_f/∂q`, `∂a_f/∂q`, `∂a_f/∂v` and `∂a_f/∂v̇` (= the frame Jacobian), each 6 × nv, from
/// [`kinematics_derivatives`].
pub fn frame_acceleration_derivatives(
    model: &Model,
    data: &Data,
    frame: usize,
    rf: ReferenceFrame,
    dv_dq: &mut DMatrix<f64>,
    da_dq: &mut DMatrix<f64>,
    da_dv: &mut DMatrix<f64>,
    da_da: &mut DMatrix<f64>,
) -> Result<()> {
    model.check_frame(frame)?;
    check_out(model, &mut [&mut *dv_dq, &mut *da_dq, &mut *da_dv, &mut *da_da])?;
    let view = FrameView::new(model, data, frame, rf);
    for_each_coordinate(model, frame, |k| {
        let c = view.column(data, k);
        write(dv_dq, k, &c.v_dq);
        write(da_dq, k, &c.a_dq);
        write(da_dv, k, &c.a_dv);
        write(da_da, k, &c.v_dv);
    });
    Ok(())
}

/// Derivatives of the classical frame acceleration [`super::frame_classical_acceleration`],
/// `(a + ω × v, α)` in the requested axes: `∂/∂q`, `∂/∂v` and `∂/∂v̇`, each 6 × nv, from
/// [`kinematics_derivatives`]. Linear rows: `∂a + ∂ω × v + ω × ∂v`; angular rows as the spatial
/// acceleration's. At `v̇ = 0` these are the derivatives of the drift `J̇v`.
pub fn frame_classical_acceleration_derivatives(
    model: &Model,
    data: &Data,
    frame: usize,
    rf: ReferenceFrame,
    da_dq: &mut DMatrix<f64>,
    da_dv: &mut DMatrix<f64>,
    da_da: &mut DMatrix<f64>,
) -> Result<()> {
    model.check_frame(frame)?;
    check_out(model, &mut [&mut *da_dq, &mut *da_dv, &mut *da_da])?;
    let view = FrameView::new(model, data, frame, rf);
    let (vf, _) = view.values();
    let classical = |dv: &Motion, da: &Motion| {
        Motion::new(da.linear + dv.angular.cross(&vf.linear) + vf.angular.cross(&dv.linear), da.angular)
    };
    for_each_coordinate(model, frame, |k| {
        let c = view.column(data, k);
        write(da_dq, k, &classical(&c.v_dq, &c.a_dq));
        write(da_dv, k, &classical(&c.v_dv, &c.a_dv));
        write(da_da, k, &c.v_dv);
    });
    Ok(())
}
