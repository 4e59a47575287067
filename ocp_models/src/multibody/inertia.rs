//! Rigid-body spatial inertia in compact form (mass, centre of mass, rotational inertia about the CoM).

use nalgebra::{Matrix3, Matrix6, Vector3};

use super::error::{MultibodyError, Result};
use super::motion::{Force, Motion};
use super::se3::{skew, Se3};

/// Spatial inertia of a rigid body expressed in some frame `b`.
///
/// As a 6×6 matrix (linear part first) it is
/// `I = [[m·E, −m[c]×], [m[c]×, I_c − m[c]×[c]×]]`, with `c` the centre of mass and `I_c` the rotational
/// inertia about the centre of mass, both in `b` coordinates.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpatialInertia {
    /// Mass `m` (kg).
    pub mass: f64,
    /// Centre of mass `c` in the body frame (m).
    pub com: Vector3<f64>,
    /// Rotational inertia about the centre of mass, body axes (kg·m²).
    pub inertia: Matrix3<f64>,
}

impl Default for SpatialInertia {
    fn default() -> Self {
        Self::zero()
    }
}

impl SpatialInertia {
    /// The zero inertia (massless body).
    pub fn zero() -> Self {
        Self { mass: 0.0, com: Vector3::zeros(), inertia: Matrix3::zeros() }
    }

    /// Builds and validates: finite, `m ≥ 0`, `I_c` symmetric positive semi-definite and satisfying the
    /// triangle inequalities of principal moments (up to 1e-12 round-off).
    pub fn new(mass: f64, com: Vector3<f64>, inertia: Matrix3<f64>) -> Result<Self> {
        let finite = mass.is_finite() && com.iter().all(|x| x.is_finite()) && inertia.iter().all(|x| x.is_finite());
        if !finite {
            return Err(MultibodyError::InvalidParameter("inertia contains a non-finite value".into()));
        }
        if mass < 0.0 {
            return Err(MultibodyError::InvalidParameter(format!("negative mass {mass}")));
        }
        if (inertia - inertia.transpose()).abs().max() > 1e-12 {
            return Err(MultibodyError::InvalidParameter("rotational inertia is not symmetric".into()));
        }
        let ev = inertia.symmetric_eigenvalues();
        let tol = 1e-12;
        if ev.iter().any(|&e| e < -tol)
            || ev[0] + ev[1] < ev[2] - tol
            || ev[1] + ev[2] < ev[0] - tol
            || ev[0] + ev[2] < ev[1] - tol
        {
            return Err(MultibodyError::InvalidParameter(format!(
                "rotational inertia is not physical: eigenvalues {ev:?}"
            )));
        }
        Ok(Self { mass, com, inertia })
    }

    /// Momentum `h = I·m`: `f = m(v + ω × c)`, `n = I_c·ω + c × f`.
    #[inline]
    pub fn mul_motion(&self, m: &Motion) -> Force {
        let f = (m.linear + m.angular.cross(&self.com)) * self.mass;
        Force { linear: f, angular: self.inertia * m.angular + self.com.cross(&f) }
    }

    /// Expresses the inertia in frame `a`, given `X = aMb`: `c_a = R c + t`, `I_c,a = R I_c Rᵀ`
    /// (equivalent to `X* I X⁻¹`).
    #[inline]
    pub fn transformed(&self, x: &Se3) -> SpatialInertia {
        SpatialInertia {
            mass: self.mass,
            com: x.act_point(&self.com),
            inertia: x.rotation * self.inertia * x.rotation.transpose(),
        }
    }

    /// Sum of two inertias expressed in the same frame (parallel-axis theorem about the joint CoM).
    pub fn add(&self, o: &SpatialInertia) -> SpatialInertia {
        let m = self.mass + o.mass;
        if m <= 0.0 {
            return SpatialInertia { mass: 0.0, com: Vector3::zeros(), inertia: self.inertia + o.inertia };
        }
        let c = (self.com * self.mass + o.com * o.mass) / m;
        let d1 = self.com - c;
        let d2 = o.com - c;
        let s1 = skew(&d1);
        let s2 = skew(&d2);
        let i = self.inertia + o.inertia - s1 * s1 * self.mass - s2 * s2 * o.mass;
        SpatialInertia { mass: m, com: c, inertia: i }
    }

    /// The 6×6 matrix form (linear part first), see the type documentation.
    pub fn to_matrix(&self) -> Matrix6<f64> {
        let s = skew(&self.com);
        let mut out = Matrix6::zeros();
        out.fixed_view_mut::<3, 3>(0, 0).copy_from(&(Matrix3::identity() * self.mass));
        out.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-s * self.mass));
        out.fixed_view_mut::<3, 3>(3, 0).copy_from(&(s * self.mass));
        out.fixed_view_mut::<3, 3>(3, 3).copy_from(&(self.inertia - s * s * self.mass));
        out
    }

    /// Kinetic energy `½ mᵀ I m` of the body moving with twist `m`.
    #[inline]
    pub fn kinetic_energy(&self, m: &Motion) -> f64 {
        0.5 * m.dot(&self.mul_motion(m))
    }
}
