//! Centre of mass, its Jacobian, and centroidal momentum (Orin & Goswami).
//!
//! The centroidal momentum `h_G = (p, L_G)` is the total linear momentum and the angular momentum
//! about the CoM `G`, both in world axes: `h_o = Σ_i oX*_i I_i v_i` (about the world origin), then
//! `L_G = L_o − G × p`. The centroidal momentum matrix `A_G(q)` (6 × nv) satisfies `h_G = A_G·v`;
//! its column for joint `j` is `I^c_j,o · S_j,o` shifted to `G`, with `I^c_j,o` the world-frame
//! composite inertia of the subtree of `j`.

use nalgebra::{DMatrix, Vector3};

use super::crba::crba;
use super::data::Data;
use super::error::{MultibodyError, Result};
use super::kinematics::{for_each_world_unit_motion, forward_kinematics, forward_kinematics_vel};
use super::model::Model;
use super::motion::{Force, Motion};
use super::spatial_matrix::mul_motion;

/// Subtree masses and CoMs (`data.subtree_mass`, `data.subtree_com`, `data.com`) from the placements
/// of the last forward-kinematics call.
pub(crate) fn subtree_coms(model: &Model, data: &mut Data) {
    let nb = model.bodies.len();
    for i in 0..nb {
        let b = &model.bodies[i].inertia;
        data.subtree_mass[i] = b.mass;
        data.subtree_com[i] = data.o_m_i[i].act_point(&b.com) * b.mass;
    }
    for i in (1..nb).rev() {
        if let Some(p) = model.bodies[i].parent {
            data.subtree_mass[p] += data.subtree_mass[i];
            let c = data.subtree_com[i];
            data.subtree_com[p] += c;
        }
    }
    for i in 0..nb {
        let m = data.subtree_mass[i];
        if m > 0.0 {
            data.subtree_com[i] /= m;
        } else {
            data.subtree_com[i] = data.o_m_i[i].translation;
        }
    }
    data.com = data.subtree_com[0];
}

/// Centre of mass `c = Σ m_i c_i / Σ m_i` (world); also fills `data.subtree_mass`, `data.subtree_com`.
pub fn center_of_mass(model: &Model, data: &mut Data, q: &[f64]) -> Result<Vector3<f64>> {
    forward_kinematics(model, data, q)?;
    subtree_coms(model, data);
    Ok(data.com)
}

fn for_each_unit_motion(model: &Model, data: &Data, mut f: impl FnMut(usize, Motion, usize)) {
    for i in 0..model.bodies.len() {
        for_each_world_unit_motion(model, data, i, |col, s| f(col, s, i));
    }
}

/// CoM Jacobian `J_c` (3 × nv, world axes, `ċ = J_c v`) into `out`: column of joint `j` is
/// `(m_sub(j)/m)·(v_o + ω × c_sub(j))` with `(v_o, ω) = S_j` in world coordinates.
pub fn com_jacobian_into(model: &Model, data: &mut Data, q: &[f64], out: &mut DMatrix<f64>) -> Result<()> {
    if out.nrows() != 3 || out.ncols() != model.nv {
        return Err(MultibodyError::WrongSize {
            what: "com jacobian (3 x nv)",
            expected: 3 * model.nv,
            got: out.len(),
        });
    }
    center_of_mass(model, data, q)?;
    com_jacobian_at_placements(model, data, out);
    Ok(())
}

/// The CoM Jacobian of [`com_jacobian_into`] from the subtree CoMs already in `data` (after
/// [`subtree_coms`]); `out` is 3 × nv (checked by the caller).
pub(crate) fn com_jacobian_at_placements(model: &Model, data: &Data, out: &mut DMatrix<f64>) {
    let mtot = data.subtree_mass[0];
    for_each_unit_motion(model, data, |col, s, i| {
        let c = data.subtree_com[i];
        let lin = (s.linear + s.angular.cross(&c)) * (data.subtree_mass[i] / mtot);
        for r in 0..3 {
            out[(r, col)] = lin[r];
        }
    });
}

/// Centroidal momentum `h_G = (p, L_G)` in world axes about the CoM (see module docs).
pub fn centroidal_momentum(model: &Model, data: &mut Data, q: &[f64], v: &[f64]) -> Result<Force> {
    forward_kinematics_vel(model, data, q, v)?;
    subtree_coms(model, data);
    let mut h = Force::zero();
    for (i, b) in model.bodies.iter().enumerate() {
        h += data.o_m_i[i].act_force(&b.inertia.mul_motion(&data.v[i]));
    }
    Ok(Force::new(h.linear, h.angular - data.com.cross(&h.linear)))
}

/// Centroidal momentum matrix `A_G(q)` (6 × nv) into `out`, with `h_G = A_G v` (see module docs).
/// Runs [`crba`] for the world composite inertias `oY^c_i` (`data.o_ycrb`) and subspace columns
/// `oS_k` (`data.o_s`): the column of coordinate `k` of body `i` is `F = oY^c_i oS_k` (about the
/// world origin) with its moment moved to `G`, `(f, n − G × f)`.
pub fn centroidal_momentum_matrix_into(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    out: &mut DMatrix<f64>,
) -> Result<()> {
    if out.nrows() != 6 || out.ncols() != model.nv {
        return Err(MultibodyError::WrongSize {
            what: "centroidal matrix (6 x nv)",
            expected: 6 * model.nv,
            got: out.len(),
        });
    }
    crba(model, data, q)?;
    subtree_coms(model, data);
    let g = data.com;
    for (i, body) in model.bodies.iter().enumerate() {
        for k in body.idx_v..body.idx_v + body.joint.nv() {
            let f = mul_motion(&data.o_ycrb[i], &data.o_s[k]);
            let ang = f.angular - g.cross(&f.linear);
            for r in 0..3 {
                out[(r, k)] = f.linear[r];
                out[(r + 3, k)] = ang[r];
            }
        }
    }
    Ok(())
}
