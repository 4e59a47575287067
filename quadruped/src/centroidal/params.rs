//! Solo-12 centroidal parameters (one typed set, overridable from JSON).

use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

/// Foot order of every array: FL, FR, HL, HR.
pub const FEET: [&str; 4] = ["FL", "FR", "HL", "HR"];

/// Physical parameters of the centroidal model.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct CentroidalParams {
    /// Total mass `m` (kg); the URDF total, 2.50000279.
    pub mass: f64,
    /// Composite body inertia `I_l` in the local frame (kg·m², row-major 3×3).
    pub inertia: [[f64; 3]; 3],
    /// Gravity magnitude `g` (m/s²); the original code uses 9.81 (the paper writes 9.8).
    pub gravity: f64,
    /// Friction coefficient `μ` of the cone penalty.
    pub mu: f64,
    /// Minimum normal force of stance feet (N).
    pub min_fz: f64,
    /// Maximum normal force (N); `None` drops that row (the footstep OCP of the original).
    pub max_fz: Option<f64>,
    /// Shoulder positions `(p_x, p_y)` in the local frame, per foot.
    pub shoulders: [[f64; 2]; 4],
    /// Reference CoM height (m).
    pub com_height: f64,
}

impl Default for CentroidalParams {
    fn default() -> Self {
        Self {
            mass: 2.50000279,
            inertia: [
                [3.09249e-2, -8.00101e-7, 1.865287e-5],
                [-8.00101e-7, 5.106100e-2, 1.245813e-4],
                [1.865287e-5, 1.245813e-4, 6.939757e-2],
            ],
            gravity: 9.81,
            mu: 0.9,
            min_fz: 0.2,
            max_fz: Some(25.0),
            shoulders: [[0.1946, 0.15005], [0.1946, -0.15005], [-0.1946, 0.15005], [-0.1946, -0.15005]],
            com_height: 0.2027682,
        }
    }
}

/// Invalid centroidal parameters.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ParamsError {
    /// A value is out of its valid range.
    #[error("invalid centroidal parameter {name} = {value}: {why}")]
    Invalid {
        /// The parameter.
        name: &'static str,
        /// Its value.
        value: f64,
        /// The rule it breaks.
        why: &'static str,
    },
    /// The inertia is not symmetric positive definite.
    #[error("the inertia matrix must be symmetric positive definite")]
    Inertia,
    /// The JSON text does not parse.
    #[error("cannot read centroidal parameters: {0}")]
    Parse(String),
}

impl CentroidalParams {
    /// Checks ranges: `m > 0`, `g > 0`, `μ > 0`, `0 ≤ min_fz < max_fz`, finite shoulders and
    /// height, inertia symmetric positive definite.
    pub fn validate(&self) -> Result<(), ParamsError> {
        let pos = |name, value: f64| {
            if value.is_finite() && value > 0.0 {
                Ok(())
            } else {
                Err(ParamsError::Invalid { name, value, why: "must be finite and positive" })
            }
        };
        pos("mass", self.mass)?;
        pos("gravity", self.gravity)?;
        pos("mu", self.mu)?;
        pos("com_height", self.com_height)?;
        if !(self.min_fz.is_finite() && self.min_fz >= 0.0) {
            return Err(ParamsError::Invalid { name: "min_fz", value: self.min_fz, why: "must be finite and ≥ 0" });
        }
        if let Some(m) = self.max_fz {
            if !(m.is_finite() && m > self.min_fz) {
                return Err(ParamsError::Invalid { name: "max_fz", value: m, why: "must be finite and > min_fz" });
            }
        }
        if let Some(v) = self.shoulders.iter().flatten().find(|v| !v.is_finite()) {
            return Err(ParamsError::Invalid { name: "shoulders", value: *v, why: "must be finite" });
        }
        let i = self.inertia_matrix();
        if (i - i.transpose()).amax() > 1e-12 || i.cholesky().is_none() || i.iter().any(|v| !v.is_finite()) {
            return Err(ParamsError::Inertia);
        }
        Ok(())
    }
    /// Parses and validates a JSON object; missing fields keep the Solo-12 defaults.
    pub fn from_json(text: &str) -> Result<Self, ParamsError> {
        let p: Self = serde_json::from_str(text).map_err(|e| ParamsError::Parse(e.to_string()))?;
        p.validate()?;
        Ok(p)
    }
    /// `I_l` as a matrix.
    pub fn inertia_matrix(&self) -> Matrix3<f64> {
        Matrix3::from_fn(|r, c| self.inertia[r][c])
    }
    /// World-aligned inverse inertia at yaw `ψ`: `(R_z(ψ) I_l R_z(ψ)ᵀ)⁻¹ = R_z(ψ) I_l⁻¹ R_z(ψ)ᵀ`
    /// (paper §II; the original code used `(R_z I_l)⁻¹`, fixed upstream in 2021).
    pub fn inverse_inertia_at_yaw(&self, yaw: f64) -> Matrix3<f64> {
        let r = nalgebra::Rotation3::from_axis_angle(&Vector3::z_axis(), yaw).into_inner();
        let inv = self.inertia_matrix().try_inverse().unwrap_or_else(Matrix3::identity);
        r * inv * r.transpose()
    }
}
