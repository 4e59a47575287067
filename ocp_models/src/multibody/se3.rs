//! Rigid transforms SE(3), with their action on points, motions and forces.
//!
//! Convention (Pinocchio's `aMb`): a transform `X = (R, t)` maps coordinates in frame `b` to frame `a`,
//! `p_a = R·p_b + t`. Spatial vectors are stored linear part first (see [`super::motion`]).

use nalgebra::{Matrix3, Rotation3, UnitQuaternion, Vector3};

use super::motion::{Force, Motion};

/// Skew-symmetric matrix `[x]×` such that `[x]×·y = x × y`.
#[inline]
pub fn skew(x: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -x.z, x.y, x.z, 0.0, -x.x, -x.y, x.x, 0.0)
}

/// Rotation exponential `exp([ω]×)` (Rodrigues' formula `I + sinθ/θ [ω]× + (1−cosθ)/θ² [ω]×²`,
/// with Taylor expansions near θ = 0).
pub fn exp3(w: &Vector3<f64>) -> Matrix3<f64> {
    let t2 = w.norm_squared();
    let t = t2.sqrt();
    let (a, b) = if t < 1e-4 {
        (1.0 - t2 / 6.0 + t2 * t2 / 120.0, 0.5 - t2 / 24.0 + t2 * t2 / 720.0)
    } else {
        (t.sin() / t, (1.0 - t.cos()) / t2)
    };
    let k = skew(w);
    Matrix3::identity() + k * a + k * k * b
}

/// Rotation logarithm: the vector ω with `exp3(ω) = R` and |ω| ≤ π.
///
/// `θ = atan2(‖a‖, (tr R − 1)/2)` with `a = vee(R − Rᵀ)/2 = sinθ·axis`, `ω = θ/sinθ · a` (accurate for
/// small angles, unlike an `acos` of the trace); near θ = π it falls back to nalgebra's axis extraction.
pub fn log3(r: &Matrix3<f64>) -> Vector3<f64> {
    let a = Vector3::new(r[(2, 1)] - r[(1, 2)], r[(0, 2)] - r[(2, 0)], r[(1, 0)] - r[(0, 1)]) * 0.5;
    let s = a.norm();
    let c = 0.5 * (r.trace() - 1.0);
    if c < -0.9 {
        return Rotation3::from_matrix_unchecked(*r).scaled_axis();
    }
    let t = s.atan2(c);
    let k = if s < 1e-8 { 1.0 + t * t / 6.0 } else { t / s };
    a * k
}

/// A rigid transform `aMb = (R, t)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Se3 {
    /// Rotation `R` (columns: axes of `b` expressed in `a`).
    pub rotation: Matrix3<f64>,
    /// Translation `t`: origin of `b` expressed in `a`.
    pub translation: Vector3<f64>,
}

impl Default for Se3 {
    fn default() -> Self {
        Self::identity()
    }
}

impl Se3 {
    /// The identity transform.
    pub fn identity() -> Self {
        Self { rotation: Matrix3::identity(), translation: Vector3::zeros() }
    }

    /// Builds from a rotation matrix and a translation.
    pub fn new(rotation: Matrix3<f64>, translation: Vector3<f64>) -> Self {
        Self { rotation, translation }
    }

    /// A pure translation.
    pub fn from_translation(translation: Vector3<f64>) -> Self {
        Self { rotation: Matrix3::identity(), translation }
    }

    /// Builds from a unit quaternion and a translation.
    pub fn from_quaternion(q: &UnitQuaternion<f64>, translation: Vector3<f64>) -> Self {
        Self { rotation: *q.to_rotation_matrix().matrix(), translation }
    }

    /// Composition `aMc = aMb · bMc`: `(R₁R₂, R₁t₂ + t₁)`.
    #[inline]
    pub fn compose(&self, other: &Se3) -> Se3 {
        Se3 {
            rotation: self.rotation * other.rotation,
            translation: self.rotation * other.translation + self.translation,
        }
    }

    /// Inverse `bMa = (Rᵀ, −Rᵀt)`.
    #[inline]
    pub fn inverse(&self) -> Se3 {
        let rt = self.rotation.transpose();
        Se3 { rotation: rt, translation: -(rt * self.translation) }
    }

    /// `aMb⁻¹ · aMc = bMc`, without forming the inverse explicitly.
    #[inline]
    pub fn inv_compose(&self, other: &Se3) -> Se3 {
        let rt = self.rotation.transpose();
        Se3 { rotation: rt * other.rotation, translation: rt * (other.translation - self.translation) }
    }

    /// Point map `p_a = R·p_b + t`.
    #[inline]
    pub fn act_point(&self, p: &Vector3<f64>) -> Vector3<f64> {
        self.rotation * p + self.translation
    }

    /// Inverse point map `p_b = Rᵀ(p_a − t)`.
    #[inline]
    pub fn act_inv_point(&self, p: &Vector3<f64>) -> Vector3<f64> {
        self.rotation.tr_mul(&(p - self.translation))
    }

    /// Motion transform `ᵃX_b·m`: `ω_a = Rω`, `v_a = Rv + t × Rω`.
    #[inline]
    pub fn act_motion(&self, m: &Motion) -> Motion {
        let w = self.rotation * m.angular;
        Motion { linear: self.rotation * m.linear + self.translation.cross(&w), angular: w }
    }

    /// Inverse motion transform: `ω_b = Rᵀω`, `v_b = Rᵀ(v − t × ω)`.
    #[inline]
    pub fn act_inv_motion(&self, m: &Motion) -> Motion {
        Motion {
            linear: self.rotation.tr_mul(&(m.linear - self.translation.cross(&m.angular))),
            angular: self.rotation.tr_mul(&m.angular),
        }
    }

    /// Force transform `ᵃX*_b·f`: `f_a = Rf`, `n_a = Rn + t × Rf`.
    #[inline]
    pub fn act_force(&self, f: &Force) -> Force {
        let lin = self.rotation * f.linear;
        Force { linear: lin, angular: self.rotation * f.angular + self.translation.cross(&lin) }
    }

    /// Inverse force transform: `f_b = Rᵀf`, `n_b = Rᵀ(n − t × f)`.
    #[inline]
    pub fn act_inv_force(&self, f: &Force) -> Force {
        Force {
            linear: self.rotation.tr_mul(&f.linear),
            angular: self.rotation.tr_mul(&(f.angular - self.translation.cross(&f.linear))),
        }
    }

    /// SE(3) exponential of a body twist `ξ = (v, ω)`: the displacement reached after moving with
    /// constant body twist ξ for unit time, `(exp3(ω), V(ω)·v)` with
    /// `V = I + (1−cosθ)/θ² [ω]× + (θ−sinθ)/θ³ [ω]×²`.
    pub fn exp(xi: &Motion) -> Se3 {
        let w = &xi.angular;
        let t2 = w.norm_squared();
        let t = t2.sqrt();
        let (b, c) = if t < 1e-4 {
            (0.5 - t2 / 24.0 + t2 * t2 / 720.0, 1.0 / 6.0 - t2 / 120.0 + t2 * t2 / 5040.0)
        } else {
            ((1.0 - t.cos()) / t2, (t - t.sin()) / (t2 * t))
        };
        let k = skew(w);
        let k2 = k * k;
        let v = Matrix3::identity() + k * b + k2 * c;
        Se3 { rotation: exp3(w), translation: v * xi.linear }
    }
}
