//! Analytic inverse kinematics of a Solo-type 3-DoF leg (HAA about x, then HFE and KFE about y).
//!
//! Geometry (shoulder frame = HAA joint frame, rotated by `q₁` about x): the foot is at
//! `R_x(q₁)·(x, d, z)` from the HAA origin, where `d` is the constant lateral offset (sum of the y offsets
//! of HFE, KFE and foot) and `(x, z)` is the planar two-link position
//! `x = −l₁ sin q₂ − l₂ sin(q₂+q₃)`, `z = −l₁ cos q₂ − l₂ cos(q₂+q₃)`.
//! Inversion: `z = −√(p_y² + p_z² − d²)` (foot below the hip), `q₁ = atan2(p_z, p_y) − atan2(z, d)`,
//! `cos q₃ = (x² + z² − l₁² − l₂²)/(2 l₁ l₂)` with the knee sign chosen by [`KneeBend`], and
//! `q₂ = atan2(−x, −z) − atan2(l₂ sin q₃, l₁ + l₂ cos q₃)`.

use nalgebra::Vector3;

use super::solo12::{FOOT_ORIGIN, HAA_ORIGIN, HFE_ORIGIN, KFE_ORIGIN, SHANK_LENGTH, THIGH_LENGTH};
use super::{MultibodyError, Result};

/// Which of the two knee solutions to return.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum KneeBend {
    /// `q₃ < 0` (Solo front legs at the nominal pose).
    Negative,
    /// `q₃ > 0` (Solo hind legs at the nominal pose).
    Positive,
}

/// Geometry of one leg, expressed in the base frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LegGeometry {
    /// HAA joint origin in the base frame.
    pub hip: Vector3<f64>,
    /// Lateral offset `d` from the HAA axis to the foot, in the shoulder frame (signed).
    pub lateral: f64,
    /// Thigh length `l₁`.
    pub thigh: f64,
    /// Shank length `l₂`.
    pub shank: f64,
    /// Knee solution to pick.
    pub knee: KneeBend,
}

impl LegGeometry {
    /// Solo-12 leg `leg` (0..4 = FL, FR, HL, HR), with the nominal knee direction (front −, hind +).
    pub fn solo12(leg: usize) -> Result<Self> {
        if leg >= 4 {
            return Err(MultibodyError::IndexOutOfRange { index: leg, count: 4 });
        }
        let sx = if leg < 2 { 1.0 } else { -1.0 };
        let sy = if leg.is_multiple_of(2) { 1.0 } else { -1.0 };
        Ok(Self {
            hip: Vector3::new(HAA_ORIGIN[0] * sx, HAA_ORIGIN[1] * sy, HAA_ORIGIN[2]),
            lateral: sy * (HFE_ORIGIN[1] + KFE_ORIGIN[1] + FOOT_ORIGIN[1]),
            thigh: THIGH_LENGTH,
            shank: SHANK_LENGTH,
            knee: if leg < 2 { KneeBend::Negative } else { KneeBend::Positive },
        })
    }

    /// Forward kinematics: foot position in the base frame for joint angles `[q₁, q₂, q₃]`.
    pub fn foot_position(&self, q: &[f64; 3]) -> Vector3<f64> {
        let x = -self.thigh * q[1].sin() - self.shank * (q[1] + q[2]).sin();
        let z = -self.thigh * q[1].cos() - self.shank * (q[1] + q[2]).cos();
        let (s, c) = q[0].sin_cos();
        self.hip + Vector3::new(x, c * self.lateral - s * z, s * self.lateral + c * z)
    }

    /// Inverse kinematics: joint angles placing the foot at `foot` (base frame).
    ///
    /// Errors: non-finite target, target closer to the HAA axis than the lateral offset, or out of
    /// the thigh+shank annulus.
    pub fn inverse(&self, foot: &Vector3<f64>) -> Result<[f64; 3]> {
        if !foot.iter().all(|x| x.is_finite()) {
            return Err(MultibodyError::NonFinite { what: "foot target", index: 0 });
        }
        let p = foot - self.hip;
        let r2 = p.y * p.y + p.z * p.z - self.lateral * self.lateral;
        if r2 < 0.0 {
            return Err(MultibodyError::Unreachable(format!("target {p:?} is inside the lateral offset")));
        }
        let z = -r2.sqrt();
        let q1 = p.z.atan2(p.y) - z.atan2(self.lateral);
        let x = p.x;
        let (l1, l2) = (self.thigh, self.shank);
        let c3 = (x * x + z * z - l1 * l1 - l2 * l2) / (2.0 * l1 * l2);
        if !(-1.0 - 1e-12..=1.0 + 1e-12).contains(&c3) {
            return Err(MultibodyError::Unreachable(format!("target {p:?} is out of the leg's reach")));
        }
        let mut q3 = c3.clamp(-1.0, 1.0).acos();
        if self.knee == KneeBend::Negative {
            q3 = -q3;
        }
        let q2 = (-x).atan2(-z) - (l2 * q3.sin()).atan2(l1 + l2 * q3.cos());
        Ok([wrap(q1), wrap(q2), q3])
    }
}

fn wrap(a: f64) -> f64 {
    let t = std::f64::consts::TAU;
    let r = a.rem_euclid(t);
    if r > std::f64::consts::PI {
        r - t
    } else {
        r
    }
}
