//! Swing-foot trajectories (the original `Foot_trajectory_generator`).
//!
//! Horizontal motion: a 5th-order polynomial re-planned every tick. At swing time `t₀` (from lift-off,
//! swing duration `T`) with state `(x₀, ẋ₀, ẍ₀)` and target `x₁`, with `D = T − t₀` and `s = t − t₀`,
//!
//! `x(t) = x₀ + ẋ₀ s + ½ẍ₀ s² + c₃ s³ + c₄ s⁴ + c₅ s⁵`,
//!
//! where, from the residuals `R₀ = x₁ − (x₀ + ẋ₀D + ½ẍ₀D²)`, `R₁ = −(ẋ₀ + ẍ₀D)`, `R₂ = −ẍ₀`,
//! `c₃ = (10R₀ − 4R₁D + ½R₂D²)/D³`, `c₄ = (−15R₀ + 7R₁D − R₂D²)/D⁴`, `c₅ = (6R₀ − 3R₁D + ½R₂D²)/D⁵`,
//! so that `x(T) = x₁`, `ẋ(T) = ẍ(T) = 0`.
//!
//! Vertical motion: the fixed 6th-order bump `z(t) = z_g + h·t³(T − t)³/(T/2)⁶` (apex `h` at `T/2`,
//! zero velocity and acceleration at both ends).
//!
//! Lock: once the swing reaches the lock point ([`SwingLock`]) the horizontal coefficients freeze, so
//! late foothold changes no longer move the foot (the original froze them when `T − t₀ ≤ 0.1 s`; the
//! paper says at 90 % of the swing).

use nalgebra::Vector3;

use super::error::WbcError;

/// When the horizontal target stops being re-planned.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SwingLock {
    /// Lock when `t ≥ fraction·T` (paper: 0.9). `1.0` never locks before touchdown.
    Fraction(f64),
    /// Lock when the remaining time `T − t ≤ seconds` (original code: 0.1 s).
    BeforeTouchdown(f64),
}

/// Parameters of a [`SwingTrajectory`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SwingParams {
    /// Apex height `h` above the ground height (m). Default 0.05.
    pub apex: f64,
    /// Ground height `z_g` of the tracked foot point at lift-off and touchdown (m). Default 0.
    pub ground: f64,
    /// Lock rule. Default `Fraction(0.9)` (paper).
    pub lock: SwingLock,
}

impl Default for SwingParams {
    fn default() -> Self {
        Self { apex: 0.05, ground: 0.0, lock: SwingLock::Fraction(0.9) }
    }
}

impl SwingParams {
    /// Checks that the apex and ground are finite and the lock parameter is in range
    /// (fraction in `[0, 1]`, time ≥ 0).
    pub fn validate(&self) -> Result<(), WbcError> {
        if !(self.apex.is_finite() && self.ground.is_finite()) {
            return Err(WbcError::InvalidParameter("swing apex and ground must be finite".into()));
        }
        let ok = match self.lock {
            SwingLock::Fraction(f) => (0.0..=1.0).contains(&f),
            SwingLock::BeforeTouchdown(s) => s.is_finite() && s >= 0.0,
        };
        if !ok {
            return Err(WbcError::InvalidParameter(format!("bad swing lock {:?}", self.lock)));
        }
        Ok(())
    }
}

/// Position, velocity and acceleration of the swing foot at one instant (world axes).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SwingSample {
    /// Position (m).
    pub position: Vector3<f64>,
    /// Velocity (m/s).
    pub velocity: Vector3<f64>,
    /// Acceleration (m/s²).
    pub acceleration: Vector3<f64>,
}

/// A swing-foot trajectory of duration `T`, re-planned in `x, y` by [`SwingTrajectory::replan`].
#[derive(Clone, Debug, PartialEq)]
pub struct SwingTrajectory {
    params: SwingParams,
    duration: f64,
    /// Polynomial origin `t₀` of the current coefficients.
    t0: f64,
    /// `[axis][k]`: coefficient of `(t − t₀)^k`.
    coeffs: [[f64; 6]; 2],
    planned: bool,
    locked: bool,
}

/// Coefficients of the quintic from `(x₀, ẋ₀, ẍ₀)` to `(x₁, 0, 0)` over `D` (module docs).
fn quintic(x0: f64, v0: f64, a0: f64, x1: f64, d: f64) -> [f64; 6] {
    let r0 = x1 - (x0 + v0 * d + 0.5 * a0 * d * d);
    let r1 = -(v0 + a0 * d);
    let r2 = -a0;
    let (d2, d3) = (d * d, d * d * d);
    [
        x0,
        v0,
        0.5 * a0,
        (10.0 * r0 - 4.0 * r1 * d + 0.5 * r2 * d2) / d3,
        (-15.0 * r0 + 7.0 * r1 * d - r2 * d2) / (d3 * d),
        (6.0 * r0 - 3.0 * r1 * d + 0.5 * r2 * d2) / (d3 * d2),
    ]
}

/// `(p, ṗ, p̈)` of `Σ c_k s^k` (Horner on the polynomial and its two derivatives).
fn eval_poly(c: &[f64; 6], s: f64) -> (f64, f64, f64) {
    let mut p = 0.0;
    let mut d1 = 0.0;
    let mut d2 = 0.0;
    for k in (0..6).rev() {
        p = p * s + c[k];
        if k >= 1 {
            d1 = d1 * s + k as f64 * c[k];
        }
        if k >= 2 {
            d2 = d2 * s + (k * (k - 1)) as f64 * c[k];
        }
    }
    (p, d1, d2)
}

impl SwingTrajectory {
    /// A swing of duration `T > 0` (s); call [`Self::replan`] before sampling.
    pub fn new(params: SwingParams, duration: f64) -> Result<Self, WbcError> {
        params.validate()?;
        if !(duration.is_finite() && duration > 0.0) {
            return Err(WbcError::InvalidParameter(format!("swing duration must be > 0, got {duration}")));
        }
        Ok(Self { params, duration, t0: 0.0, coeffs: [[0.0; 6]; 2], planned: false, locked: false })
    }

    /// Starts a new swing of duration `T` (clears the plan and the lock).
    pub fn restart(&mut self, duration: f64) -> Result<(), WbcError> {
        *self = Self::new(self.params, duration)?;
        Ok(())
    }

    /// Swing duration `T` (s).
    pub fn duration(&self) -> f64 {
        self.duration
    }

    /// Whether `t` (swing time) is past the lock point.
    pub fn lock_reached(&self, t: f64) -> bool {
        match self.params.lock {
            SwingLock::Fraction(f) => t >= f * self.duration,
            SwingLock::BeforeTouchdown(s) => self.duration - t <= s,
        }
    }

    /// Whether the horizontal coefficients are frozen.
    pub fn is_locked(&self) -> bool {
        self.locked
    }

    /// Re-plans `x, y` at swing time `t` from the horizontal state `p, v, a` (world, m, m/s, m/s²) to
    /// `target` with zero velocity and acceleration at `T`, unless locked. The state is usually the
    /// previous sample of this trajectory (a continuous reference, as the original) or the measured foot.
    /// The first call always plans; later calls past the lock point keep the coefficients. Calls with
    /// `T − t < 1 µs` keep the previous plan.
    ///
    /// Errors: non-finite inputs, `t < 0`, or a first call with `t ≥ T`.
    pub fn replan(&mut self, t: f64, p: [f64; 2], v: [f64; 2], a: [f64; 2], target: [f64; 2]) -> Result<(), WbcError> {
        let all = [t, p[0], p[1], v[0], v[1], a[0], a[1], target[0], target[1]];
        if let Some(i) = all.iter().position(|x| !x.is_finite()) {
            return Err(WbcError::NonFinite { what: "swing replan input", index: i });
        }
        if t < 0.0 {
            return Err(WbcError::InvalidParameter(format!("swing time must be >= 0, got {t}")));
        }
        if self.planned && (self.locked || self.lock_reached(t)) {
            self.locked = true;
            return Ok(());
        }
        let d = self.duration - t;
        if d < 1e-6 {
            if self.planned {
                return Ok(());
            }
            return Err(WbcError::InvalidParameter("first swing plan at or after touchdown".into()));
        }
        for axis in 0..2 {
            self.coeffs[axis] = quintic(p[axis], v[axis], a[axis], target[axis], d);
        }
        self.t0 = t;
        self.planned = true;
        self.locked = self.lock_reached(t);
        Ok(())
    }

    /// Position, velocity and acceleration at swing time `t`, clamped to `[t₀, T]` in `x, y` and to
    /// `[0, T]` in `z` (so the sample stays at the target with zero velocity after touchdown).
    pub fn sample(&self, t: f64) -> SwingSample {
        let big_t = self.duration;
        let ts = if t.is_finite() { t.clamp(self.t0, big_t) } else { big_t };
        let mut pos = Vector3::zeros();
        let mut vel = Vector3::zeros();
        let mut acc = Vector3::zeros();
        for axis in 0..2 {
            let (p, dp, ddp) = eval_poly(&self.coeffs[axis], ts - self.t0);
            pos[axis] = p;
            vel[axis] = dp;
            acc[axis] = ddp;
        }
        let (z, dz, ddz) = bump(self.params.apex, big_t, if t.is_finite() { t.clamp(0.0, big_t) } else { big_t });
        pos.z = self.params.ground + z;
        vel.z = dz;
        acc.z = ddz;
        SwingSample { position: pos, velocity: vel, acceleration: acc }
    }
}

/// The height bump `h·t³(T − t)³/(T/2)⁶` and its first two time derivatives.
///
/// With `u = t(T − t)`: `z = k u³`, `ż = 3k u² u̇`, `z̈ = k(6u u̇² + 3u² ü)`, `u̇ = T − 2t`, `ü = −2`,
/// `k = h/(T/2)⁶`.
pub fn bump(h: f64, big_t: f64, t: f64) -> (f64, f64, f64) {
    let k = h / (0.5 * big_t).powi(6);
    let u = t * (big_t - t);
    let du = big_t - 2.0 * t;
    (k * u * u * u, 3.0 * k * u * u * du, k * (6.0 * u * du * du - 6.0 * u * u))
}
