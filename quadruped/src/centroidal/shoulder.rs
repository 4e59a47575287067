//! Shoulder-to-contact kinematic penalty (paper eq. 8).

use nalgebra::{SMatrix, SVector, Vector3};

/// Which form of the hinge is used.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum ShoulderForm {
    /// The paper: `ℓ = w·½((‖d‖² − d_lim²)⁺)²`.
    Squared,
    /// The original code: `ℓ = w·½(‖d‖² − d_lim²)⁺` (linear in the excess).
    Linear,
}

/// Penalty on the distance `d` between a shoulder and its contact point, with the small-angle
/// shoulder position of eq. 8:
///
/// `d = (x + p_x − p_y ψ − c_x,  y + p_y + p_x ψ − c_y,  z + p_y φ − p_x θ)` (contact `z = 0`),
///
/// over the variables `q = (x, y, z, φ, θ, ψ, c_x, c_y)`: `d = J q + d₀` is affine, so
/// `s = ‖d‖² − d_lim²` has gradient `2Jᵀd` and Hessian `2JᵀJ`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ShoulderPenalty {
    /// Weight `w`.
    pub weight: f64,
    /// `d_lim` (m).
    pub d_lim: f64,
    /// Hinge form.
    pub form: ShoulderForm,
}

/// Value, gradient and Hessian over `q = (x, y, z, φ, θ, ψ, c_x, c_y)`.
pub type ShoulderEval = (f64, SVector<f64, 8>, SMatrix<f64, 8, 8>);

impl ShoulderPenalty {
    /// Evaluates for CoM position `p`, roll `φ`, pitch `θ`, yaw `ψ`, shoulder `(p_x, p_y)` and
    /// contact `(c_x, c_y)`.
    pub fn eval(&self, p: &Vector3<f64>, rpy: &Vector3<f64>, shoulder: [f64; 2], contact: [f64; 2]) -> ShoulderEval {
        let [px, py] = shoulder;
        let (phi, theta, psi) = (rpy[0], rpy[1], rpy[2]);
        let d = Vector3::new(
            p[0] + px - py * psi - contact[0],
            p[1] + py + px * psi - contact[1],
            p[2] + py * phi - px * theta,
        );
        let mut j = SMatrix::<f64, 3, 8>::zeros();
        j[(0, 0)] = 1.0;
        j[(1, 1)] = 1.0;
        j[(2, 2)] = 1.0;
        j[(2, 3)] = py;
        j[(2, 4)] = -px;
        j[(0, 5)] = -py;
        j[(1, 5)] = px;
        j[(0, 6)] = -1.0;
        j[(1, 7)] = -1.0;
        let s = d.norm_squared() - self.d_lim * self.d_lim;
        if s <= 0.0 {
            return (0.0, SVector::zeros(), SMatrix::zeros());
        }
        let ds = 2.0 * j.transpose() * d;
        let dds = 2.0 * j.transpose() * j;
        match self.form {
            ShoulderForm::Squared => {
                (0.5 * self.weight * s * s, self.weight * s * ds, self.weight * (ds * ds.transpose() + s * dds))
            }
            ShoulderForm::Linear => (0.5 * self.weight * s, 0.5 * self.weight * ds, 0.5 * self.weight * dds),
        }
    }
}
