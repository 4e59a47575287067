//! Integral action on the horizontal velocity command.
//!
//! A receding-horizon MPC whose only lever on the base velocity costs something (here the moments
//! of the horizontal forces about the CoM, which its orientation weights penalise over a 0.32 s
//! horizon) settles below its reference: each cycle the optimum starts accelerating a little later
//! than the tracking cost alone would ask. The whole-body controller also realises less forward
//! force than planned (its level-base task). Both are steady offsets proportional to the speed
//! (docs/closed-loop.md, "Velocity tracking"); an integrator on the velocity error removes them,
//! whatever the OCP.

use super::error::LoopError;
use crate::planning::BaseVelocity;

/// Gains of [`VelocityIntegral`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IntegralGains {
    /// `k_i` (1/s). `0` switches the integral action off. Default [`IntegralGains::DEFAULT_GAIN`].
    pub gain: f64,
    /// Largest `|b|` per axis (m/s), the anti-windup clip. Default 0.2.
    pub limit: f64,
}

impl IntegralGains {
    /// Default `k_i`: a time constant of about 0.5 s (the MPC tracks `≈ 0.9–0.97 v_ref` without it).
    pub const DEFAULT_GAIN: f64 = 2.0;

    /// No integral action (the MPC's reference is the command itself).
    pub const OFF: IntegralGains = IntegralGains { gain: 0.0, limit: 0.0 };

    /// Checks the gains: finite and non-negative.
    pub fn validate(&self) -> Result<(), LoopError> {
        for (name, v) in [("velocity integral gain", self.gain), ("velocity integral limit", self.limit)] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(LoopError(format!("the {name} must be finite and non-negative, got {v}")));
            }
        }
        Ok(())
    }
}

impl Default for IntegralGains {
    fn default() -> Self {
        Self { gain: Self::DEFAULT_GAIN, limit: 0.2 }
    }
}

/// The integrator: the MPC follows `v_ref = v_cmd + b`, with, once per MPC cycle of `Δt`,
///
/// `b ← clip(b + k_i·Δt·(v_cmd − v), ±b_max)`
///
/// per horizontal axis of the heading frame (`v` the measured base velocity). The yaw rate is
/// passed through unchanged.
#[derive(Debug, Clone, PartialEq)]
pub struct VelocityIntegral {
    gains: IntegralGains,
    bias: [f64; 2],
}

impl VelocityIntegral {
    /// An integrator at rest (`b = 0`).
    pub fn new(gains: IntegralGains) -> Result<Self, LoopError> {
        gains.validate()?;
        Ok(Self { gains, bias: [0.0; 2] })
    }

    /// The current bias `b` (m/s, heading frame).
    pub fn bias(&self) -> [f64; 2] {
        self.bias
    }

    /// Integrates the error of the velocity `v = (vx, vy)` measured under `command` over `dt`
    /// seconds and returns the MPC's reference `command + b`.
    pub fn update(&mut self, command: BaseVelocity, v: [f64; 2], dt: f64) -> BaseVelocity {
        let IntegralGains { gain, limit } = self.gains;
        let err = [command.vx - v[0], command.vy - v[1]];
        for (b, e) in self.bias.iter_mut().zip(err) {
            // a non-finite measurement leaves the bias as it was (the MPC reports it)
            let next = *b + gain * dt * e;
            if next.is_finite() {
                *b = next.clamp(-limit, limit);
            }
        }
        BaseVelocity::new(command.vx + self.bias[0], command.vy + self.bias[1], command.wz)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_bias_integrates_the_error_and_stops_at_the_limit() {
        let mut i = VelocityIntegral::new(IntegralGains { gain: 2.0, limit: 0.05 }).unwrap();
        let cmd = BaseVelocity::new(0.3, 0.0, 0.5);
        let r = i.update(cmd, [0.2, 0.01], 0.02);
        assert!((i.bias()[0] - 2.0 * 0.02 * 0.1).abs() < 1e-15 && (i.bias()[1] + 2.0 * 0.02 * 0.01).abs() < 1e-15);
        assert_eq!((r.vx, r.vy, r.wz), (0.3 + i.bias()[0], i.bias()[1], 0.5));
        for _ in 0..100 {
            i.update(cmd, [0.2, 0.01], 0.02);
        }
        assert_eq!(i.bias()[0], 0.05);
        i.update(cmd, [f64::NAN, 0.0], 0.02);
        assert_eq!(i.bias()[0], 0.05);
    }

    #[test]
    fn off_passes_the_command_through_and_bad_gains_are_refused() {
        let mut i = VelocityIntegral::new(IntegralGains::OFF).unwrap();
        let cmd = BaseVelocity::new(0.3, -0.1, 0.0);
        assert_eq!(i.update(cmd, [0.0, 0.0], 0.02), cmd);
        for g in [IntegralGains { gain: -1.0, limit: 0.1 }, IntegralGains { gain: 1.0, limit: f64::NAN }] {
            assert!(VelocityIntegral::new(g).unwrap_err().to_string().contains("velocity integral"));
        }
    }
}
