//! 6×6 matrix forms of the spatial operators (linear part first), for the algorithms that carry
//! articulated or composite inertias as matrices: CRBA, ABA, M⁻¹ and the analytic derivatives.
//!
//! With `m = (v, ω)` a motion and `h = (f, n)` a force:
//! - `crf(m)`, the matrix of `h ↦ m ×* h`, is `[[ [ω]×, 0 ], [ [v]×, [ω]× ]]` (`= −crm(m)ᵀ`);
//! - `force_cross(h)`, the matrix of `m ↦ m ×* h`, is `[[ 0, −[f]× ], [ −[f]×, −[n]× ]]`.

use nalgebra::{Matrix3, Matrix6, Vector3, Vector6};

use super::inertia::SpatialInertia;
use super::motion::{Force, Motion};
use super::se3::{skew, Se3};

/// `[x]× · M` for a 3×3 `M`, column by column (`x × M_col`).
#[inline]
fn skew_mul(x: &Vector3<f64>, m: &Matrix3<f64>) -> Matrix3<f64> {
    let c0 = x.cross(&m.column(0).into_owned());
    let c1 = x.cross(&m.column(1).into_owned());
    let c2 = x.cross(&m.column(2).into_owned());
    Matrix3::from_columns(&[c0, c1, c2])
}

/// The 6×6 matrix of `I` expressed in frame `a`, given `aMb` (`X* I X⁻¹`):
/// `[[m E, −m[c]×], [m[c]×, R I_c Rᵀ + m(|c|² E − c cᵀ)]]` with `c = R c_b + t` (since
/// `−[c]×[c]× = |c|² E − c cᵀ`).
#[inline]
pub(crate) fn inertia_matrix_in(inertia: &SpatialInertia, x: &Se3) -> Matrix6<f64> {
    let m = inertia.mass;
    let c = x.act_point(&inertia.com);
    let mc = c * m;
    let ri = x.rotation * inertia.inertia;
    let rot = ri * x.rotation.transpose();
    let c2 = c.norm_squared();
    let mut out = Matrix6::zeros();
    for r in 0..3 {
        out[(r, r)] = m;
        for k in 0..3 {
            let d = if r == k { c2 } else { 0.0 };
            out[(r + 3, k + 3)] = rot[(r, k)] + m * (d - c[r] * c[k]);
        }
    }
    // m[c]× in the lower-left block, its transpose −m[c]× in the upper-right one.
    let s = [(3, 1, -mc.z), (3, 2, mc.y), (4, 0, mc.z), (4, 2, -mc.x), (5, 0, -mc.y), (5, 1, mc.x)];
    for (r, k, val) in s {
        out[(r, k)] = val;
        out[(k, r)] = val;
    }
    out
}

/// `crf(m)·Y` blockwise: `[[W Y₁₁, W Y₁₂], [V Y₁₁ + W Y₂₁, V Y₁₂ + W Y₂₂]]`, `W = [ω]×`, `V = [v]×`.
#[inline]
fn crf_mul(m: &Motion, y: &Matrix6<f64>) -> Matrix6<f64> {
    let y11: Matrix3<f64> = y.fixed_view::<3, 3>(0, 0).into_owned();
    let y12: Matrix3<f64> = y.fixed_view::<3, 3>(0, 3).into_owned();
    let y21: Matrix3<f64> = y.fixed_view::<3, 3>(3, 0).into_owned();
    let y22: Matrix3<f64> = y.fixed_view::<3, 3>(3, 3).into_owned();
    let mut out = Matrix6::zeros();
    out.fixed_view_mut::<3, 3>(0, 0).copy_from(&skew_mul(&m.angular, &y11));
    out.fixed_view_mut::<3, 3>(0, 3).copy_from(&skew_mul(&m.angular, &y12));
    out.fixed_view_mut::<3, 3>(3, 0).copy_from(&(skew_mul(&m.linear, &y11) + skew_mul(&m.angular, &y21)));
    out.fixed_view_mut::<3, 3>(3, 3).copy_from(&(skew_mul(&m.linear, &y12) + skew_mul(&m.angular, &y22)));
    out
}

/// Adds `force_cross(h)` (the matrix of `m ↦ m ×* h`) to `out`.
#[inline]
fn add_force_cross(h: &Force, out: &mut Matrix6<f64>) {
    let f = skew(&h.linear);
    let n = skew(&h.angular);
    let mut b = out.fixed_view_mut::<3, 3>(0, 3);
    b -= f;
    let mut b = out.fixed_view_mut::<3, 3>(3, 0);
    b -= f;
    let mut b = out.fixed_view_mut::<3, 3>(3, 3);
    b -= n;
}

/// Variation of the force `Y·a + v ×* Y·v` under a twist of `v` (Carpentier & Mansard's `Ẏ`-like
/// operator): `B(v, Y) = crf(v)·Y − Y·crm(v) + force_cross(Y·v)`, so that for a motion `δ`
/// `B·δ = v ×* Yδ + Y(δ × v) + δ ×* Yv`. `Y` symmetric gives `−Y·crm(v) = (crf(v)·Y)ᵀ`.
#[inline]
pub(crate) fn inertia_variation(v: &Motion, y: &Matrix6<f64>) -> Matrix6<f64> {
    let a = crf_mul(v, y);
    let mut out = a + a.transpose();
    let h = Force::from_vector6(&(y * v.to_vector6()));
    add_force_cross(&h, &mut out);
    out
}

/// `Y·m` as a force.
#[inline]
pub(crate) fn mul_motion(y: &Matrix6<f64>, m: &Motion) -> Force {
    Force::from_vector6(&(y * m.to_vector6()))
}

/// `Yᵀ·m` as a 6-vector (the row `mᵀY` of a non-symmetric operator, transposed).
#[inline]
pub(crate) fn tr_mul_motion(y: &Matrix6<f64>, m: &Motion) -> Vector6<f64> {
    y.tr_mul(&m.to_vector6())
}

/// Pairing of a 6-vector (force-like) with a motion, `xᵀm`.
#[inline]
pub(crate) fn dot6(x: &Vector6<f64>, m: &Motion) -> f64 {
    x[0] * m.linear.x
        + x[1] * m.linear.y
        + x[2] * m.linear.z
        + x[3] * m.angular.x
        + x[4] * m.angular.y
        + x[5] * m.angular.z
}
