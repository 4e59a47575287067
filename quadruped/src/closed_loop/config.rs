//! The settings of one closed-loop run.

use super::error::LoopError;
use super::velocity_integral::IntegralGains;
use crate::mpc::{MpcSettings, OcpKind};
use crate::planning::{BaseVelocity, FootstepParams, Gait, RampParams, VelocityCommand};
use crate::sim::{BaseWrench, SimKind};
use crate::wbc::{SwingParams, WbcSettings};

/// One run's settings.
#[derive(Debug, Clone)]
pub struct LoopConfig {
    /// The MPC's settings (which OCP, weights, iterations); [`MpcSettings::new`] gives the defaults.
    pub mpc: MpcSettings,
    /// The gait.
    pub gait: Gait,
    /// Commanded base velocity after the ramp.
    pub command: BaseVelocity,
    /// Ramp of the command (the original's: from 0.96 s at 0.1 m/s² and 0.4 rad/s²).
    pub ramp: RampParams,
    /// Simulated time (s).
    pub duration: f64,
    /// An external push on the base, in the base frame (the paper's Figs. 5–6: −165 N lateral for
    /// 11 ms).
    pub push: Option<BaseWrench>,
    /// Gain `g ∈ (0, 1]` of the executed gait timing under the Δt OCP: each MPC cycle the clock
    /// rate moves toward the latest optimum, `rate ← rate + g·(dt/Δt* − rate)`. `1` executes each
    /// cycle's optimum at once; see [`TIMING_GAIN`].
    pub timing_gain: f64,
    /// The footstep heuristic's parameters.
    pub footsteps: FootstepParams,
    /// The swing trajectories' parameters (apex height, lock).
    pub swing: SwingParams,
    /// The whole-body controller's gains and weights.
    pub wbc: WbcSettings,
    /// The simulator of [`super::run`] and [`super::run_observed`]. Default: the built-in one.
    pub simulator: SimKind,
    /// Integral action on the horizontal velocity command ([`super::VelocityIntegral`]).
    pub velocity_integral: IntegralGains,
}

/// Default [`LoopConfig::timing_gain`]: a time constant of about three MPC cycles (60 ms). The Δt
/// OCP's phase duration jumps between its bounds from one cycle to the next; executed at once
/// (gain 1), those jumps made the trot oscillate and drift (docs/closed-loop.md).
pub const TIMING_GAIN: f64 = 0.3;

/// Seconds after the end of the ramp before the metrics start averaging.
pub const SETTLING_TIME: f64 = 0.5;

impl LoopConfig {
    /// A run of `gait` under `command` for `duration` seconds with the default settings of `ocp`
    /// and the original's ramp.
    pub fn new(ocp: OcpKind, gait: Gait, command: BaseVelocity, duration: f64) -> Self {
        Self {
            mpc: MpcSettings::new(ocp),
            gait,
            command,
            ramp: RampParams::default(),
            duration,
            push: None,
            timing_gain: TIMING_GAIN,
            footsteps: FootstepParams::default(),
            swing: SwingParams::default(),
            wbc: WbcSettings::default(),
            simulator: SimKind::Builtin,
            velocity_integral: IntegralGains::default(),
        }
    }

    /// A trot of period 0.32 s at `vx` for `duration` seconds with the given OCP.
    pub fn trot(ocp: OcpKind, vx: f64, duration: f64) -> Result<Self, LoopError> {
        let gait = Gait::trot(0.32, 0.02).map_err(|e| LoopError(e.to_string()))?;
        Ok(Self::new(ocp, gait, BaseVelocity::new(vx, 0.0, 0.0), duration))
    }

    /// The time (s) from which the metrics average: the end of the slowest ramp plus
    /// [`SETTLING_TIME`].
    pub fn steady_from(&self) -> Result<f64, LoopError> {
        let command = VelocityCommand::new(self.command, self.ramp).map_err(LoopError::from_display)?;
        Ok(command.ramp_durations().iter().fold(0.0f64, |m, d| m.max(*d)) + self.ramp.start_time + SETTLING_TIME)
    }
}
