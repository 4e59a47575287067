//! Displacement of a constant body-frame velocity under a constant yaw rate.

/// Below this |ω t| the closed form is replaced by its Taylor series (the exact expressions lose
/// precision as `0/0`; the series' truncation error is below `(ωt)⁶/5040`, i.e. < 1e-21 here).
const SERIES_THRESHOLD: f64 = 1e-3;

/// Planar displacement `(dx, dy)` after `t` seconds of a velocity `(vx, vy)` that is constant in a
/// frame turning at the constant yaw rate `omega`, starting aligned with the frame of `(vx, vy)`:
///
/// `d(t) = ∫₀ᵗ R_z(ω s)·v ds`, i.e. (facts §3)
/// - `dx = (vx·sin(ωt) + vy·(cos(ωt) − 1)) / ω`,
/// - `dy = (vy·sin(ωt) − vx·(cos(ωt) − 1)) / ω`,
///
/// with the straight-line limit `(vx·t, vy·t)` as ω → 0. It is evaluated as
/// `dx = t·(vx·sinc θ − vy·c(θ))`, `dy = t·(vy·sinc θ + vx·c(θ))` with `θ = ωt`,
/// `sinc θ = sin θ/θ` and `c(θ) = (1 − cos θ)/θ`, using their series `1 − θ²/6 + θ⁴/120` and
/// `θ/2 − θ³/24 + θ⁵/720` for |θ| < 1e-3, so the result is continuous (and smooth) in ω at 0.
pub fn yaw_rate_displacement(vx: f64, vy: f64, omega: f64, t: f64) -> (f64, f64) {
    let theta = omega * t;
    let (sinc, versinc) = if theta.abs() < SERIES_THRESHOLD {
        let t2 = theta * theta;
        (1.0 - t2 / 6.0 + t2 * t2 / 120.0, theta * (0.5 - t2 / 24.0 + t2 * t2 / 720.0))
    } else {
        let half = 0.5 * theta;
        (theta.sin() / theta, 2.0 * half.sin() * half.sin() / theta)
    };
    (t * (vx * sinc - vy * versinc), t * (vy * sinc + vx * versinc))
}
