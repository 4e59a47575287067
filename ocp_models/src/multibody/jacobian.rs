//! Frame Jacobians `J(q)` (6 × nv) with `v_frame = J(q)·v`.
//!
//! Column `k` of an ancestor joint `j` is its unit motion `S_j` mapped to the world,
//! `s = oM_j · S_j = (v_o, ω)` (velocity of the point at the world origin), then shifted to the frame
//! origin `p`: `(v_o + ω × p, ω)` in world axes (`LocalWorldAligned`), rotated by `R_fᵀ` for `Local`.
//! For the free-flyer the six unit motions are the base-frame unit twists. Columns of joints that are
//! not ancestors of the frame are zero.

use nalgebra::{DMatrix, Vector3};

use super::data::Data;
use super::error::{MultibodyError, Result};
use super::kinematics::{for_each_world_unit_motion, ReferenceFrame};
use super::model::Model;
use super::motion::Motion;

/// Writes the Jacobian of frame `frame` into `out` (6 × nv, rows `[linear; angular]`), using the
/// placements of the last forward-kinematics call.
pub fn frame_jacobian_into(
    model: &Model,
    data: &Data,
    frame: usize,
    rf: ReferenceFrame,
    out: &mut DMatrix<f64>,
) -> Result<()> {
    model.check_frame(frame)?;
    if out.nrows() != 6 || out.ncols() != model.nv {
        return Err(MultibodyError::WrongSize { what: "jacobian (6 x nv)", expected: 6 * model.nv, got: out.len() });
    }
    out.as_mut_slice().fill(0.0);
    let of = &data.o_m_f[frame];
    let p = of.translation;
    let rt = of.rotation.transpose();
    let mut write = |col: usize, s: Motion| {
        let lin = s.linear + s.angular.cross(&p);
        let (lin, ang) = match rf {
            ReferenceFrame::LocalWorldAligned => (lin, s.angular),
            ReferenceFrame::Local => (rt * lin, rt * s.angular),
        };
        for r in 0..3 {
            out[(r, col)] = lin[r];
            out[(r + 3, col)] = ang[r];
        }
    };
    let mut b = model.frames[frame].body;
    loop {
        for_each_world_unit_motion(model, data, b, &mut write);
        match model.bodies[b].parent {
            Some(pb) => b = pb,
            None => break,
        }
    }
    Ok(())
}

/// Allocating convenience wrapper of [`frame_jacobian_into`].
pub fn frame_jacobian(model: &Model, data: &Data, frame: usize, rf: ReferenceFrame) -> Result<DMatrix<f64>> {
    let mut j = DMatrix::zeros(6, model.nv);
    frame_jacobian_into(model, data, frame, rf, &mut j)?;
    Ok(j)
}

/// Linear Jacobian (3 × nv, world axes) of a material point of frame `frame`'s body located at
/// `offset_world` from the frame origin (world axes): `J_p = J_lin − [offset]× J_ang`, from
/// `v_p = v_o + ω × offset`. `jac6` must hold the frame's `LocalWorldAligned` Jacobian.
/// Used for the rolling contact point of a spherical foot (`offset = −r·ẑ`).
pub fn shifted_point_jacobian(jac6: &DMatrix<f64>, offset_world: &Vector3<f64>, out: &mut DMatrix<f64>) -> Result<()> {
    if jac6.nrows() != 6 || out.nrows() != 3 || out.ncols() != jac6.ncols() {
        return Err(MultibodyError::WrongSize {
            what: "point jacobian (3 x nv)",
            expected: 3 * jac6.ncols(),
            got: out.len(),
        });
    }
    for c in 0..jac6.ncols() {
        let w = Vector3::new(jac6[(3, c)], jac6[(4, c)], jac6[(5, c)]);
        let d = w.cross(offset_world);
        for r in 0..3 {
            out[(r, c)] = jac6[(r, c)] + d[r];
        }
    }
    Ok(())
}
