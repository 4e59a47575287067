//! Composite-rigid-body algorithm for the joint-space mass matrix (Featherstone, RBDA Table 6.2), in
//! world coordinates as Pinocchio's `crba`: no transform between bodies.
//!
//! With `oY_i = oX*_i I_i ⁱX_o` the inertia of body `i` in world coordinates and `oS_k` the world
//! subspace column of velocity coordinate `k` ([`super::world`]):
//! - composite inertias, leaves to root, as plain sums: `oY^c_i = oY_i + Σ_{children j} oY^c_j`;
//! - for the coordinate `k` of a body `i ≠ 0` (every such body has one): `F_k = oY^c_i oS_k`,
//!   `M_kk = oS_kᵀ F_k`, and `M_lk = M_kl = oS_lᵀ F_k` for every coordinate `l` of a strict ancestor
//!   of `i` — one 6-vector dot product per (ancestor, descendant) pair of coordinates;
//! - a free-flyer root's rows are `oS_bᵀ F_k = ⁰X*_o F_k` (`F_k` in base axes about the base
//!   origin), and its own block is `⁰X*_o oY^c_0 oX_0` (the composite inertia of the whole tree in
//!   base axes, linear first);
//! - entries of two bodies on different branches are zero.
//!
//! `oY^c_i = [[m E, −[h]×], [[h]×, Ī]]` (mass `m`, first moment `h = m c`, rotational inertia `Ī`
//! about the world origin, all of the subtree), so `F = (m v − h × ω, h × v + Ī ω)` for
//! `oS = (v, ω)`.

use nalgebra::{DMatrix, Matrix6, Vector3};

use super::data::Data;
use super::error::Result;
use super::kinematics::forward_kinematics;
use super::model::Model;
use super::motion::{Force, Motion};
use super::spatial_matrix::inertia_matrix_in;
use super::world::world_subspaces;

/// Computes the mass matrix `M(q)` into `data.mass_matrix` (full, symmetric) and returns it; also
/// leaves the placements of [`forward_kinematics`] (bodies and frames), the world subspace columns
/// `data.o_s` and the world composite inertias `oY^c_i` of the subtrees in `data.o_ycrb`.
pub fn crba<'a>(model: &Model, data: &'a mut Data, q: &[f64]) -> Result<&'a DMatrix<f64>> {
    forward_kinematics(model, data, q)?;
    world_subspaces(model, data);
    let nb = model.bodies.len();
    let nv = model.nv;
    let root_nv = model.bodies[0].joint.nv();
    for i in 0..nb {
        data.o_ycrb[i] = inertia_matrix_in(&model.bodies[i].inertia, &data.o_m_i[i]);
    }
    let m = data.mass_matrix.as_mut_slice();
    m.fill(0.0);
    let root = data.o_m_i[0];
    let o_s = &data.o_s[..];
    for i in (1..nb).rev() {
        let body = &model.bodies[i];
        let k = body.idx_v;
        let f = composite_mul(&data.o_ycrb[i], &o_s[k]);
        let fp = Paired::new(&f);
        m[k * nv + k] = pairing(&o_s[k], &fp);
        let ancestors = &data.ancestor_v[data.ancestor_v_start[i]..data.ancestor_v_start[i + 1]];
        // The root's coordinates come first (bodies in order); a free-flyer's are paired below.
        debug_assert!(ancestors.iter().take(root_nv).copied().eq(0..root_nv));
        for &l in &ancestors[root_nv..] {
            let val = pairing(&o_s[l], &fp);
            m[k * nv + l] = val;
            m[l * nv + k] = val;
        }
        if root_nv == 6 {
            let fb = root.act_inv_force(&f).to_vector6();
            for l in 0..6 {
                m[k * nv + l] = fb[l];
                m[l * nv + k] = fb[l];
            }
        }
        let p = body.parent.unwrap_or(0);
        let (head, tail) = data.o_ycrb.split_at_mut(i);
        head[p] += &tail[0];
    }
    if root_nv == 6 {
        for k in 0..6 {
            let fb = root.act_inv_force(&composite_mul(&data.o_ycrb[0], &o_s[k])).to_vector6();
            for l in 0..=k {
                m[k * nv + l] = fb[l];
                m[l * nv + k] = fb[l];
            }
        }
    }
    Ok(&data.mass_matrix)
}

/// `Y·s` for a world inertia `Y = [[m E, −[h]×], [[h]×, Ī]]` (a sum of [`inertia_matrix_in`]s):
/// `(m v − h × ω, h × v + Ī ω)`, with `m`, `h` and `Ī` read from the matrix.
#[inline(always)]
fn composite_mul(y: &Matrix6<f64>, s: &Motion) -> Force {
    let m = y[(0, 0)];
    let h = Vector3::new(y[(5, 1)], y[(3, 2)], y[(4, 0)]);
    let ibar = y.fixed_view::<3, 3>(3, 3);
    let (v, w) = (&s.linear, &s.angular);
    Force::new(v * m - h.cross(w), h.cross(v) + ibar * w)
}

/// A force, with its components in the pairs `(f_x, f_y)`, `(f_z, n_x)`, `(n_y, n_z)` of
/// [`pairing`] on x86-64.
#[derive(Clone, Copy)]
struct Paired {
    #[cfg(not(target_arch = "x86_64"))]
    f: Force,
    #[cfg(target_arch = "x86_64")]
    lanes: [std::arch::x86_64::__m128d; 3],
}

impl Paired {
    #[inline(always)]
    fn new(f: &Force) -> Self {
        #[cfg(target_arch = "x86_64")]
        {
            use std::arch::x86_64::_mm_set_pd;
            let (l, a) = (&f.linear, &f.angular);
            // SAFETY: SSE2 is part of the x86-64 baseline.
            let lanes = unsafe { [_mm_set_pd(l.y, l.x), _mm_set_pd(a.x, l.z), _mm_set_pd(a.z, a.y)] };
            Paired { lanes }
        }
        #[cfg(not(target_arch = "x86_64"))]
        Paired { f: *f }
    }
}

/// `sᵀf` in two lanes over the components `0..6` of `(v, ω)·(f, n)`: `(p₀ + p₂) + p₄` and
/// `(p₁ + p₃) + p₅` (`p_r = s_r f_r`), then their sum; on x86-64 the lanes are the halves of SSE2
/// registers, elsewhere [`pairing_scalar`] does the same operations in the same order.
#[inline(always)]
fn pairing(s: &Motion, f: &Paired) -> f64 {
    #[cfg(target_arch = "x86_64")]
    {
        use std::arch::x86_64::{_mm_add_pd, _mm_cvtsd_f64, _mm_mul_pd, _mm_set_pd, _mm_unpackhi_pd};
        let (l, a) = (&s.linear, &s.angular);
        // SAFETY: SSE2 is part of the x86-64 baseline.
        unsafe {
            let p01 = _mm_mul_pd(_mm_set_pd(l.y, l.x), f.lanes[0]);
            let p23 = _mm_mul_pd(_mm_set_pd(a.x, l.z), f.lanes[1]);
            let p45 = _mm_mul_pd(_mm_set_pd(a.z, a.y), f.lanes[2]);
            let acc = _mm_add_pd(_mm_add_pd(p01, p23), p45);
            _mm_cvtsd_f64(acc) + _mm_cvtsd_f64(_mm_unpackhi_pd(acc, acc))
        }
    }
    #[cfg(not(target_arch = "x86_64"))]
    pairing_scalar(s, &f.f)
}

/// [`pairing`] without vector registers.
#[cfg_attr(all(target_arch = "x86_64", not(test)), allow(dead_code))]
#[inline(always)]
fn pairing_scalar(s: &Motion, f: &Force) -> f64 {
    let (l, a, fl, fa) = (&s.linear, &s.angular, &f.linear, &f.angular);
    let even = (l.x * fl.x + l.z * fl.z) + a.y * fa.y;
    let odd = (l.y * fl.y + a.x * fa.x) + a.z * fa.z;
    even + odd
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pairing_paths_agree_bit_for_bit() {
        for t in 0..200 {
            let x = |k: usize| ((t * 13 + k * 7) as f64 * 0.61).sin() * 10f64.powi((k % 5) as i32 - 2);
            let s = Motion::new(Vector3::new(x(0), x(1), x(2)), Vector3::new(x(3), x(4), x(5)));
            let f = Force::new(Vector3::new(x(6), x(7), x(8)), Vector3::new(x(9), x(10), x(11)));
            let (a, b) = (pairing(&s, &Paired::new(&f)), pairing_scalar(&s, &f));
            assert_eq!(a.to_bits(), b.to_bits());
            let scale = s.linear.abs().dot(&f.linear.abs()) + s.angular.abs().dot(&f.angular.abs());
            assert!((a - s.dot(&f)).abs() <= 1e-15 * scale);
        }
    }
}
