//! Friction-cone penalty (paper eq. 7) on the force of one stance foot.

use nalgebra::{Matrix3, Vector3};

/// `ℓ = k·½‖(F f − b)⁺‖²` with the 4-facet pyramid and normal-force bounds
///
/// ```text
/// F = [ 1  0 −μ ]   b = [ 0 ]      rows: f_x ≤ μf_z, −f_x ≤ μf_z, f_y ≤ μf_z, −f_y ≤ μf_z,
///     [−1  0 −μ ]       [ 0 ]            f_z ≥ min_fz, f_z ≤ max_fz (optional)
///     [ 0  1 −μ ]       [ 0 ]
///     [ 0 −1 −μ ]       [ 0 ]
///     [ 0  0 −1 ]       [−min_fz]
///     [ 0  0  1 ]       [ max_fz]
/// ```
///
/// Gradient `k·Fᵀ(Ff − b)⁺`, Hessian `k·Fᵀ diag(active) F` (exact away from the kinks).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrictionCone {
    /// `μ`.
    pub mu: f64,
    /// Lower bound of `f_z`.
    pub min_fz: f64,
    /// Upper bound of `f_z` (`None`: no row).
    pub max_fz: Option<f64>,
    /// Weight `k`.
    pub weight: f64,
}

impl FrictionCone {
    fn rows(&self) -> ([[f64; 3]; 6], [f64; 6], usize) {
        let m = self.mu;
        let f = [[1.0, 0.0, -m], [-1.0, 0.0, -m], [0.0, 1.0, -m], [0.0, -1.0, -m], [0.0, 0.0, -1.0], [0.0, 0.0, 1.0]];
        let b = [0.0, 0.0, 0.0, 0.0, -self.min_fz, self.max_fz.unwrap_or(0.0)];
        (f, b, if self.max_fz.is_some() { 6 } else { 5 })
    }
    /// The rows `F`, their count `n` and the residuals `s = F f − b` (first `n` entries), one sum
    /// shared by the value, its derivatives and the violation.
    fn residuals(&self, f: &Vector3<f64>) -> ([[f64; 3]; 6], [f64; 6], usize) {
        let (rows, b, n) = self.rows();
        let s = std::array::from_fn(|r| rows[r][0] * f[0] + rows[r][1] * f[1] + rows[r][2] * f[2] - b[r]);
        (rows, s, n)
    }
    /// Value, gradient and Hessian with respect to the foot force `f`.
    pub fn eval(&self, f: &Vector3<f64>) -> (f64, Vector3<f64>, Matrix3<f64>) {
        let (rows, s, n) = self.residuals(f);
        let (mut v, mut g, mut h) = (0.0, Vector3::zeros(), Matrix3::zeros());
        for r in (0..n).filter(|&r| s[r] > 0.0) {
            let a = Vector3::new(rows[r][0], rows[r][1], rows[r][2]);
            v += 0.5 * self.weight * s[r] * s[r];
            g += self.weight * s[r] * a;
            h += self.weight * a * a.transpose();
        }
        (v, g, h)
    }
    /// Value `k·½‖(F f − b)⁺‖²` alone.
    pub fn value(&self, f: &Vector3<f64>) -> f64 {
        let (_, s, n) = self.residuals(f);
        s[..n].iter().filter(|&&sr| sr > 0.0).fold(0.0, |v, sr| v + 0.5 * self.weight * sr * sr)
    }
    /// Largest violation `max_r (Ff − b)_r` (≤ 0 inside the cone).
    pub fn violation(&self, f: &Vector3<f64>) -> f64 {
        let (_, s, n) = self.residuals(f);
        s[..n].iter().copied().fold(f64::MIN, f64::max)
    }
}
