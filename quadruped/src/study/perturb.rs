//! The perturbation experiment of the paper's Figs. 5–6: trotting in place, a lateral push on the
//! base (−165 N for 11 ms, Δv ≈ 0.73 m/s), the base angles and velocities of the footstep and Δt
//! controllers, the stance lengthening of the Δt controller, and the largest push each survives.

use crate::closed_loop::{base_motion, run, run_observed, LoopConfig, LoopError};
use crate::mpc::OcpKind;
use crate::planning::Foot;
use crate::sim::{BaseWrench, SimKind, WrenchFrame};
use nalgebra::Vector3;
use serde::Serialize;

/// The experiment's settings.
#[derive(Debug, Clone, PartialEq)]
pub struct PerturbSettings {
    /// Lateral force on the base, base frame (N). Default −165 (facts §5).
    pub force: f64,
    /// Push duration (s). Default 0.011.
    pub duration: f64,
    /// Push start (s). Default 2.0: the robot has been trotting in place for 2 s (the original
    /// pushed at 0.55 s, right after its start-up; ours settles from standing first).
    pub start: f64,
    /// Simulated time of each run (s). Default 5.
    pub run_time: f64,
    /// Bisection steps of the largest survivable push. Default 8.
    pub bisection_steps: usize,
    /// Upper end of the bisection bracket (N, magnitude). Default 800.
    pub max_force: f64,
    /// The simulator of every run. Default: the built-in one.
    pub simulator: SimKind,
}

impl Default for PerturbSettings {
    fn default() -> Self {
        Self {
            force: -165.0,
            duration: 0.011,
            start: 2.0,
            run_time: 5.0,
            bisection_steps: 8,
            max_force: 800.0,
            simulator: SimKind::Builtin,
        }
    }
}

impl PerturbSettings {
    /// Checks the settings.
    pub fn validate(&self) -> Result<(), LoopError> {
        if !self.simulator.available() {
            return Err(LoopError(crate::sim::MUJOCO_MISSING.into()));
        }
        let positive = [("duration", self.duration), ("run_time", self.run_time), ("max_force", self.max_force)];
        for (name, v) in positive {
            if !(v.is_finite() && v > 0.0) {
                return Err(LoopError(format!("{name} must be positive and finite, got {v}")));
            }
        }
        if !(self.force.is_finite() && self.start.is_finite() && self.start >= 0.0) {
            return Err(LoopError(format!(
                "force and start must be finite (start ≥ 0), got {} and {}",
                self.force, self.start
            )));
        }
        if self.start + self.duration >= self.run_time {
            return Err(LoopError(format!(
                "the push ({} s) must end before the run ({} s)",
                self.start, self.run_time
            )));
        }
        Ok(())
    }

    fn config(&self, ocp: OcpKind, force: f64) -> Result<LoopConfig, LoopError> {
        let mut cfg = LoopConfig::trot(ocp, 0.0, self.run_time)?;
        cfg.simulator = self.simulator;
        cfg.push = Some(BaseWrench {
            force: Vector3::new(0.0, force, 0.0),
            torque: Vector3::zeros(),
            frame: WrenchFrame::Base,
            start: self.start,
            duration: self.duration,
        });
        Ok(cfg)
    }
}

/// The time series of one pushed run (every tick).
#[derive(Debug, Clone, Default, Serialize)]
pub struct PerturbTrace {
    /// Time (s).
    pub t: Vec<f64>,
    /// Base roll, pitch, yaw (rad).
    pub rpy: Vec<[f64; 3]>,
    /// Base velocity `(vx, vy)` in the heading frame and `ωz` (m/s, rad/s).
    pub vel: Vec<[f64; 3]>,
    /// Planned stance flags (FL, FR, HL, HR).
    pub stance: Vec<[bool; 4]>,
}

/// One controller's result.
#[derive(Debug, Clone, Serialize)]
pub struct PerturbRun {
    /// The OCP.
    pub ocp: &'static str,
    /// Whether it fell under the experiment's push.
    pub fell: bool,
    /// Largest lateral velocity after the push (m/s, magnitude).
    pub peak_lateral_velocity: f64,
    /// Longest stance (s) of any foot starting within 1 s after the push; nominal 0.16.
    pub longest_stance_after_push: f64,
    /// Nominal stance of the gait (s).
    pub nominal_stance: f64,
    /// Largest push magnitude (N, same duration) survived, by bisection: the robot survives this and
    /// falls at `max_survived + resolution`.
    pub max_survived: f64,
    /// Bisection resolution (N).
    pub resolution: f64,
    /// The base-velocity change of `max_survived` (N·s / kg): `F·T / m`.
    pub max_survived_dv: f64,
    /// The run's time series.
    #[serde(skip)]
    pub trace: PerturbTrace,
}

/// Runs the pushed trot with `ocp`, recording the trace.
pub fn pushed_run(ocp: OcpKind, s: &PerturbSettings) -> Result<(bool, PerturbTrace), LoopError> {
    s.validate()?;
    let cfg = s.config(ocp, s.force)?;
    let mut trace = PerturbTrace::default();
    let m = run_observed(&cfg, &mut |x| {
        let (rpy, vel) = base_motion(x.q, x.v);
        trace.t.push(x.time);
        trace.rpy.push(rpy);
        trace.vel.push(vel);
        trace.stance.push(x.contacts);
    })?;
    Ok((m.fell, trace))
}

/// Whether `ocp` survives a lateral push of `force` N.
pub fn survives(ocp: OcpKind, force: f64, s: &PerturbSettings) -> Result<bool, LoopError> {
    Ok(!run(&s.config(ocp, force)?)?.fell)
}

/// Longest stance (s) of any foot that starts within `[from, to)`, from a trace's stance flags.
pub fn longest_stance(trace: &PerturbTrace, from: f64, to: f64) -> f64 {
    let mut best = 0.0f64;
    for foot in 0..4 {
        let mut start: Option<f64> = None;
        for (k, st) in trace.stance.iter().enumerate() {
            let t = trace.t[k];
            match (st[foot], start) {
                (true, None) if k > 0 && !trace.stance[k - 1][foot] => start = Some(t),
                (false, Some(t0)) => {
                    if t0 >= from && t0 < to {
                        best = best.max(t - t0);
                    }
                    start = None;
                }
                _ => {}
            }
        }
    }
    best
}

/// The whole experiment for one OCP: the pushed run and the bisection of the largest push
/// (direction of `force`, magnitudes in `[0, max_force]`).
pub fn perturb(ocp: OcpKind, s: &PerturbSettings) -> Result<PerturbRun, LoopError> {
    let (fell, trace) = pushed_run(ocp, s)?;
    let peak =
        trace.t.iter().zip(&trace.vel).filter(|(t, _)| **t >= s.start).map(|(_, v)| v[1].abs()).fold(0.0, f64::max);
    let longest = longest_stance(&trace, s.start, s.start + 1.0);
    let sign = if s.force < 0.0 { -1.0 } else { 1.0 };
    let (mut lo, mut hi) = (0.0, s.max_force);
    if survives(ocp, sign * hi, s)? {
        lo = hi;
    } else {
        for _ in 0..s.bisection_steps {
            let mid = 0.5 * (lo + hi);
            if survives(ocp, sign * mid, s)? {
                lo = mid;
            } else {
                hi = mid;
            }
        }
    }
    let mass = crate::centroidal::CentroidalParams::default().mass;
    let nominal = s.config(ocp, 0.0)?.gait.stance_duration(Foot::FL);
    Ok(PerturbRun {
        ocp: ocp.name(),
        fell,
        peak_lateral_velocity: peak,
        longest_stance_after_push: longest,
        nominal_stance: nominal,
        max_survived: lo,
        resolution: hi - lo,
        max_survived_dv: lo * s.duration / mass,
        trace,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn longest_stance_measures_stances_starting_in_the_window() {
        // FL: stance 0.1–0.3 (0.2 s) and 0.5–0.6; other feet always swinging
        let t: Vec<f64> = (0..80).map(|k| k as f64 * 0.01).collect();
        let stance =
            t.iter().map(|&t| [(0.1..0.3).contains(&t) || (0.5..0.6).contains(&t), false, false, false]).collect();
        let tr = PerturbTrace { t: t.clone(), rpy: vec![[0.0; 3]; 80], vel: vec![[0.0; 3]; 80], stance };
        assert!((longest_stance(&tr, 0.0, 1.0) - 0.2).abs() < 1e-9);
        assert!((longest_stance(&tr, 0.4, 1.0) - 0.1).abs() < 1e-9);
        assert_eq!(longest_stance(&tr, 0.7, 1.0), 0.0);
    }

    #[test]
    fn invalid_settings_are_rejected() {
        let bad = [
            PerturbSettings { duration: 0.0, ..Default::default() },
            PerturbSettings { force: f64::NAN, ..Default::default() },
            PerturbSettings { start: 10.0, ..Default::default() },
        ];
        for s in bad {
            assert!(s.validate().is_err(), "{s:?}");
        }
    }
}
