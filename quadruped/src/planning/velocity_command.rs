//! The commanded base velocity and the ramp of the original simulations
//! (M0 `Joystick.update_v_ref_multi_simu`, facts §2 "Reference velocity").

use super::error::ReferenceError;

/// A planar base velocity command in the local frame L: forward `vx` (m/s), lateral `vy` (m/s) and
/// yaw rate `wz` (rad/s).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct BaseVelocity {
    /// Forward velocity (m/s).
    pub vx: f64,
    /// Lateral velocity (m/s).
    pub vy: f64,
    /// Yaw rate (rad/s).
    pub wz: f64,
}

impl BaseVelocity {
    /// `(vx, vy, wz)`.
    pub const fn new(vx: f64, vy: f64, wz: f64) -> Self {
        Self { vx, vy, wz }
    }

    fn is_finite(&self) -> bool {
        self.vx.is_finite() && self.vy.is_finite() && self.wz.is_finite()
    }
}

/// Parameters of the velocity ramp. Defaults are the original's: start at tick 960 of 1 ms (0.96 s),
/// ramp lengths `β = max(|V|·10000, 100)` ticks for vx, vy and `β = max(|ω|·2500, 100)` for ωz,
/// truncated to whole ticks (Python `int`), i.e. accelerations 0.1 m/s² and 0.4 rad/s² with a
/// minimum ramp of 0.1 s.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RampParams {
    /// Time (s) at which the ramp starts; the command is 0 before. Default 0.96.
    pub start_time: f64,
    /// Duration (s) of one tick (the WBC period). Default 0.001.
    pub tick: f64,
    /// Ramp ticks per m/s of linear target (`1/(a·tick)`). Default 10000 (a = 0.1 m/s²).
    pub linear_ticks_per_unit: f64,
    /// Ramp ticks per rad/s of yaw-rate target. Default 2500 (0.4 rad/s²).
    pub angular_ticks_per_unit: f64,
    /// Minimum ramp length in ticks. Default 100.
    pub min_ticks: f64,
    /// Truncate the ramp length to whole ticks as the original's `int(...)`. Default true.
    pub whole_ticks: bool,
}

impl Default for RampParams {
    fn default() -> Self {
        Self {
            start_time: 0.96,
            tick: 0.001,
            linear_ticks_per_unit: 10000.0,
            angular_ticks_per_unit: 2500.0,
            min_ticks: 100.0,
            whole_ticks: true,
        }
    }
}

impl RampParams {
    /// The default parameters with the ramp expressed as accelerations: `linear` (m/s²) and
    /// `angular` (rad/s²), i.e. `ticks_per_unit = 1/(a · tick)`.
    pub fn with_accelerations(linear: f64, angular: f64) -> Self {
        let d = Self::default();
        Self { linear_ticks_per_unit: 1.0 / (linear * d.tick), angular_ticks_per_unit: 1.0 / (angular * d.tick), ..d }
    }

    fn validate(&self) -> Result<(), ReferenceError> {
        let positive = [
            ("tick", self.tick),
            ("linear_ticks_per_unit", self.linear_ticks_per_unit),
            ("angular_ticks_per_unit", self.angular_ticks_per_unit),
            ("min_ticks", self.min_ticks),
        ];
        for (name, value) in positive {
            if !(value.is_finite() && value > 0.0) {
                return Err(ReferenceError::InvalidParameter { name, value, reason: "must be positive and finite" });
            }
        }
        if self.whole_ticks && self.min_ticks < 1.0 {
            let value = self.min_ticks;
            return Err(ReferenceError::InvalidParameter { name: "min_ticks", value, reason: "must be ≥ 1 tick" });
        }
        if !self.start_time.is_finite() {
            let value = self.start_time;
            return Err(ReferenceError::InvalidParameter { name: "start_time", value, reason: "must be finite" });
        }
        Ok(())
    }
}

/// A target base velocity reached by a linear ramp: per component `i ∈ {vx, vy, ωz}`,
///
/// `V_i(t) = V*_i · clamp((t − t₀)/(β_i · tick), 0, 1)`, `β_i = max(|V*_i| · c_i, β_min)`
///
/// (`c` = ticks per unit, truncated to whole ticks by default), as the original joystick of the
/// viable-region simulations.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VelocityCommand {
    target: BaseVelocity,
    params: RampParams,
    ramp_ticks: [f64; 3],
}

impl VelocityCommand {
    /// A ramped command towards `target`.
    ///
    /// # Errors
    /// Non-finite target ([`ReferenceError::NonFiniteInput`]) or invalid ramp parameters
    /// ([`ReferenceError::InvalidParameter`]).
    pub fn new(target: BaseVelocity, params: RampParams) -> Result<Self, ReferenceError> {
        if !target.is_finite() {
            return Err(ReferenceError::NonFiniteInput { name: "target" });
        }
        params.validate()?;
        let length = |v: f64, per_unit: f64| {
            let ticks = (v.abs() * per_unit).max(params.min_ticks);
            if params.whole_ticks {
                ticks.trunc()
            } else {
                ticks
            }
        };
        let ramp_ticks = [
            length(target.vx, params.linear_ticks_per_unit),
            length(target.vy, params.linear_ticks_per_unit),
            length(target.wz, params.angular_ticks_per_unit),
        ];
        Ok(Self { target, params, ramp_ticks })
    }

    /// A ramped command with the original parameters ([`RampParams::default`]).
    ///
    /// # Errors
    /// Non-finite target.
    pub fn with_default_ramp(target: BaseVelocity) -> Result<Self, ReferenceError> {
        Self::new(target, RampParams::default())
    }

    /// The target velocity.
    pub fn target(&self) -> BaseVelocity {
        self.target
    }

    /// The ramp parameters.
    pub fn params(&self) -> &RampParams {
        &self.params
    }

    /// Ramp durations (s) of vx, vy and ωz: `β_i · tick`.
    pub fn ramp_durations(&self) -> [f64; 3] {
        self.ramp_ticks.map(|b| b * self.params.tick)
    }

    /// The commanded velocity at time `t` (s): `V*_i · clamp((t − t₀)/(β_i·tick), 0, 1)`.
    /// A NaN `t` gives a zero command.
    pub fn value_at(&self, t: f64) -> BaseVelocity {
        self.at_elapsed_ticks((t - self.params.start_time) / self.params.tick)
    }

    /// The commanded velocity at WBC tick `k` (time `k · tick`), with the elapsed ticks computed in
    /// whole ticks as the original (`k − round(t₀/tick)`).
    pub fn value_at_tick(&self, k: u64) -> BaseVelocity {
        self.at_elapsed_ticks(k as f64 - (self.params.start_time / self.params.tick).round())
    }

    fn at_elapsed_ticks(&self, elapsed: f64) -> BaseVelocity {
        // `f64::clamp` keeps NaN; treat it as "before the ramp".
        let alpha = |beta: f64| {
            let a = elapsed / beta;
            if a.is_nan() {
                0.0
            } else {
                a.clamp(0.0, 1.0)
            }
        };
        BaseVelocity {
            vx: self.target.vx * alpha(self.ramp_ticks[0]),
            vy: self.target.vy * alpha(self.ramp_ticks[1]),
            wz: self.target.wz * alpha(self.ramp_ticks[2]),
        }
    }
}
