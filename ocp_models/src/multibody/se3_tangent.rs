//! Tangent-space calculus of SE(3) (Pinocchio's `log6`, `Jexp6`, `Jlog6`, and the adjoint), for
//! twists `ξ = (v, ω)` stored linear part first and `exp(ξ) = (exp3(ω), V(ω)·v)`.
//!
//! With `θ = ‖ω‖` and the SO(3) right Jacobian `J_r(ω) = I − a(θ)[ω]× + b(θ)[ω]×²`,
//! `a = (1 − cos θ)/θ²`, `b = (θ − sin θ)/θ³`:
//! - `Jexp6(ξ) = [[J_r(ω), Q_r(v, ω)], [0, J_r(ω)]]`, the right Jacobian of `exp`, so that
//!   `exp(ξ + δ) ≈ exp(ξ)·exp(Jexp6(ξ)·δ)`; `Q_r(v, ω) = Q_l(−v, −ω)` with Barfoot's
//!   `Q_l(ρ, φ) = ½[ρ] + b([φ][ρ] + [ρ][φ] + [φ][ρ][φ]) + c([φ]²[ρ] + [ρ][φ]² − 3[φ][ρ][φ])
//!   + d([φ][ρ][φ]² + [φ]²[ρ][φ])`, `c = (θ² + 2cos θ − 2)/(2θ⁴)`, `d = (2θ − 3 sin θ + θ cos θ)/(2θ⁵)`;
//! - `Jlog6(M) = Jexp6(log6 M)⁻¹ = [[J_r⁻¹, −J_r⁻¹ Q_r J_r⁻¹], [0, J_r⁻¹]]`, with
//!   `J_r⁻¹(ω) = I + ½[ω]× + e(θ)[ω]×²`, `e = 1/θ² − cot(θ/2)/(2θ)`;
//! - `log6(R, p) = (V⁻¹(ω)·p, ω)` with `ω = log3(R)` and `V⁻¹ = I − ½[ω]× + e(θ)[ω]×²`;
//! - `Ad(M) = [[R, [p]×R], [0, R]]`, mapping twists in `b` coordinates to `a` coordinates.
//!
//! The coefficients use their Taylor series below θ = 0.5, where the closed forms cancel.

use nalgebra::{Matrix3, Matrix6, Vector3};

use super::motion::Motion;
use super::se3::{log3, skew, Se3};

const SERIES_BELOW: f64 = 0.5;

/// `Σ_k (−1)^k θ^{2k} / (2k + offset)!` and similar alternating series, summed to round-off.
fn alternating(t2: f64, term0: f64, next: impl Fn(usize) -> f64) -> f64 {
    let (mut sum, mut term) = (0.0, term0);
    for k in 0..10 {
        sum += term;
        term *= -t2 * next(k);
    }
    sum
}

/// `(b, c, d)` of the module docs at `θ² = t2`.
fn q_coefficients(t2: f64) -> (f64, f64, f64) {
    let t = t2.sqrt();
    if t < SERIES_BELOW {
        // b = Σ (−1)^k θ^{2k}/(2k+3)!, c = Σ (−1)^k θ^{2k}/(2k+4)!, d = Σ_{k≥2} (−1)^k (k−1) θ^{2k−4}/(2k+1)!.
        let b = alternating(t2, 1.0 / 6.0, |k| 1.0 / (((2 * k + 4) * (2 * k + 5)) as f64));
        let c = alternating(t2, 1.0 / 24.0, |k| 1.0 / (((2 * k + 5) * (2 * k + 6)) as f64));
        let d = alternating(t2, 1.0 / 120.0, |k| {
            let j = (k + 2) as f64; // term k ↔ index j = k + 2 of the sum
            (j / (j - 1.0)) / ((2.0 * j + 2.0) * (2.0 * j + 3.0))
        });
        (b, c, d)
    } else {
        let (s, co) = t.sin_cos();
        (
            (t - s) / (t2 * t),
            (t2 + 2.0 * co - 2.0) / (2.0 * t2 * t2),
            (2.0 * t - 3.0 * s + t * co) / (2.0 * t2 * t2 * t),
        )
    }
}

/// `(a, b)` of `J_r` at `θ² = t2`.
fn jr_coefficients(t2: f64) -> (f64, f64) {
    let t = t2.sqrt();
    if t < SERIES_BELOW {
        let a = alternating(t2, 0.5, |k| 1.0 / (((2 * k + 3) * (2 * k + 4)) as f64));
        let b = alternating(t2, 1.0 / 6.0, |k| 1.0 / (((2 * k + 4) * (2 * k + 5)) as f64));
        (a, b)
    } else {
        let (s, c) = t.sin_cos();
        ((1.0 - c) / t2, (t - s) / (t2 * t))
    }
}

/// `e(θ) = 1/θ² − cot(θ/2)/(2θ)` (series `1/12 + θ²/720 + θ⁴/30240 + θ⁶/1209600` for small θ).
fn inverse_coefficient(t2: f64) -> f64 {
    let t = t2.sqrt();
    if t < 1e-2 {
        1.0 / 12.0 + t2 / 720.0 + t2 * t2 / 30240.0 + t2 * t2 * t2 / 1_209_600.0
    } else {
        let (s, c) = (0.5 * t).sin_cos();
        1.0 / t2 - c / (2.0 * t * s)
    }
}

/// SO(3) right Jacobian `J_r(ω)`.
pub fn jexp3(w: &Vector3<f64>) -> Matrix3<f64> {
    let (a, b) = jr_coefficients(w.norm_squared());
    let k = skew(w);
    Matrix3::identity() - k * a + k * k * b
}

/// Inverse SO(3) right Jacobian `J_r⁻¹(ω)`; `Jlog3(R) = J_r⁻¹(log3 R)`.
pub fn jexp3_inverse(w: &Vector3<f64>) -> Matrix3<f64> {
    let k = skew(w);
    Matrix3::identity() + k * 0.5 + k * k * inverse_coefficient(w.norm_squared())
}

/// Barfoot's `Q_l(ρ, φ)` (module docs).
fn q_left(rho: &Vector3<f64>, phi: &Vector3<f64>) -> Matrix3<f64> {
    let (b, c, d) = q_coefficients(phi.norm_squared());
    let (r, p) = (skew(rho), skew(phi));
    let pr = p * r;
    let rp = r * p;
    let prp = pr * p;
    let ppr = p * pr;
    let rpp = rp * p;
    r * 0.5 + (pr + rp + prp) * b + (ppr + rpp - prp * 3.0) * c + (prp * p + ppr * p) * d
}

/// Right Jacobian of the SE(3) exponential, `Jexp6(ξ)` (module docs).
pub fn jexp6(xi: &Motion) -> Matrix6<f64> {
    let jr = jexp3(&xi.angular);
    let q = q_left(&(-xi.linear), &(-xi.angular));
    let mut out = Matrix6::zeros();
    out.fixed_view_mut::<3, 3>(0, 0).copy_from(&jr);
    out.fixed_view_mut::<3, 3>(0, 3).copy_from(&q);
    out.fixed_view_mut::<3, 3>(3, 3).copy_from(&jr);
    out
}

/// SE(3) logarithm `log6(M)`: the twist `ξ` with `exp(ξ) = M`, `|ω| ≤ π`.
pub fn log6(m: &Se3) -> Motion {
    let w = log3(&m.rotation);
    let k = skew(&w);
    let v_inv = Matrix3::identity() - k * 0.5 + k * k * inverse_coefficient(w.norm_squared());
    Motion::new(v_inv * m.translation, w)
}

/// `Jlog6(M) = Jexp6(log6 M)⁻¹` (module docs).
pub fn jlog6(m: &Se3) -> Matrix6<f64> {
    let xi = log6(m);
    let ji = jexp3_inverse(&xi.angular);
    let q = q_left(&(-xi.linear), &(-xi.angular));
    let mut out = Matrix6::zeros();
    out.fixed_view_mut::<3, 3>(0, 0).copy_from(&ji);
    out.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-(ji * q * ji)));
    out.fixed_view_mut::<3, 3>(3, 3).copy_from(&ji);
    out
}

/// The adjoint `Ad(M) = [[R, [p]×R], [0, R]]`: `M·exp(ξ)·M⁻¹ = exp(Ad(M)·ξ)`.
pub fn adjoint(m: &Se3) -> Matrix6<f64> {
    let mut out = Matrix6::zeros();
    out.fixed_view_mut::<3, 3>(0, 0).copy_from(&m.rotation);
    out.fixed_view_mut::<3, 3>(0, 3).copy_from(&(skew(&m.translation) * m.rotation));
    out.fixed_view_mut::<3, 3>(3, 3).copy_from(&m.rotation);
    out
}
