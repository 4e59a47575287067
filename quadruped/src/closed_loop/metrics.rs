//! What a run measured, and the accumulator that measures it tick by tick.

use super::state::base_motion;
use crate::planning::BaseVelocity;

/// What a run measured.
#[derive(Debug, Clone, PartialEq)]
pub struct LoopMetrics {
    /// Whether the robot fell (simulator fall criteria) or the controller failed.
    pub fell: bool,
    /// Why the controller stopped the run early (e.g. an infeasible whole-body QP), if it did.
    pub failure: Option<String>,
    /// Simulated time reached (s).
    pub time: f64,
    /// Mean |v_xy − v_cmd| (m/s) after the ramp ended (and [`super::SETTLING_TIME`]),
    /// instantaneous base velocity in the heading frame (yaw only), so it includes the trot's
    /// oscillation within each step.
    pub vel_err_mean: f64,
    /// Mean forward base velocity over the same window, heading frame (m/s).
    pub vx_mean: f64,
    /// Mean lateral base velocity over the same window, heading frame (m/s).
    pub vy_mean: f64,
    /// Mean yaw rate over the same window (rad/s).
    pub wz_mean: f64,
    /// Seconds of the averaging window actually simulated (0 if the run ended before it).
    pub steady_time: f64,
    /// Mean |ω_z − ω_z,cmd| over the same window (rad/s).
    pub yaw_rate_err_mean: f64,
    /// Largest distance of the base from where it started, after the first second (m) — the
    /// drift of a standing run.
    pub base_drift: f64,
    /// Mean and largest MPC cycle time (ms).
    pub mpc_ms_mean: f64,
    /// Largest MPC cycle time (ms).
    pub mpc_ms_max: f64,
    /// Mean WBC tick time (ms).
    pub wbc_ms_mean: f64,
}

/// Wall-clock time spent in the controller's layers (sums over a run).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Timings {
    /// Sum of the MPC cycle times (ms).
    pub mpc_ms: f64,
    /// Largest MPC cycle time (ms).
    pub mpc_ms_max: f64,
    /// Number of MPC cycles.
    pub mpc_cycles: usize,
    /// Sum of the WBC tick times (ms).
    pub wbc_ms: f64,
}

impl Timings {
    /// Adds one MPC cycle of `ms` milliseconds.
    pub fn add_mpc(&mut self, ms: f64) {
        (self.mpc_ms, self.mpc_ms_max, self.mpc_cycles) =
            (self.mpc_ms + ms, self.mpc_ms_max.max(ms), self.mpc_cycles + 1);
    }
}

/// Sums of the velocity errors over the steady window and the base drift, one [`Self::record`]
/// per tick.
#[derive(Debug, Clone, PartialEq)]
pub struct MetricsAccumulator {
    steady_from: f64,
    err_sum: f64,
    wz_err: f64,
    vel_sum: [f64; 3],
    steady_ticks: usize,
    base_start: Option<[f64; 3]>,
    base_drift: f64,
}

impl MetricsAccumulator {
    /// An accumulator averaging from `steady_from` seconds.
    pub fn new(steady_from: f64) -> Self {
        Self {
            steady_from,
            err_sum: 0.0,
            wz_err: 0.0,
            vel_sum: [0.0; 3],
            steady_ticks: 0,
            base_start: None,
            base_drift: 0.0,
        }
    }

    /// Records the state `(q, v)` measured at time `t` under the command `cmd`.
    pub fn record(&mut self, t: f64, cmd: BaseVelocity, q: &[f64], v: &[f64]) {
        if t >= self.steady_from {
            let (_, [vx, vy, wz]) = base_motion(q, v);
            self.err_sum += ((vx - cmd.vx).powi(2) + (vy - cmd.vy).powi(2)).sqrt();
            self.wz_err += (wz - cmd.wz).abs();
            self.vel_sum = [self.vel_sum[0] + vx, self.vel_sum[1] + vy, self.vel_sum[2] + wz];
            self.steady_ticks += 1;
        }
        if t >= 1.0 {
            let b = self.base_start.get_or_insert([q[0], q[1], q[2]]);
            let d = ((q[0] - b[0]).powi(2) + (q[1] - b[1]).powi(2) + (q[2] - b[2]).powi(2)).sqrt();
            self.base_drift = self.base_drift.max(d);
        }
    }

    /// The metrics of a run that reached `time` after `total` planned ticks of `period` seconds.
    pub fn finish(
        &self,
        fell: bool,
        failure: Option<String>,
        time: f64,
        period: f64,
        total: usize,
        timings: &Timings,
    ) -> LoopMetrics {
        let n = self.steady_ticks;
        let mean = |sum: f64| if n > 0 { sum / n as f64 } else { f64::NAN };
        LoopMetrics {
            fell: fell || failure.is_some(),
            failure,
            time,
            vel_err_mean: mean(self.err_sum),
            vx_mean: mean(self.vel_sum[0]),
            vy_mean: mean(self.vel_sum[1]),
            wz_mean: mean(self.vel_sum[2]),
            steady_time: n as f64 * period,
            yaw_rate_err_mean: mean(self.wz_err),
            base_drift: self.base_drift,
            mpc_ms_mean: timings.mpc_ms / timings.mpc_cycles.max(1) as f64,
            mpc_ms_max: timings.mpc_ms_max,
            wbc_ms_mean: timings.wbc_ms / total.max(1) as f64,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const STILL: [f64; 18] = [0.0; 18];

    fn standing_q(x: f64) -> [f64; 19] {
        let mut q = [0.0; 19];
        (q[0], q[6]) = (x, 1.0);
        q
    }

    #[test]
    fn only_the_steady_window_is_averaged_and_the_drift_counts_from_the_first_second() {
        let mut acc = MetricsAccumulator::new(2.0);
        let cmd = BaseVelocity::new(0.1, 0.0, 0.0);
        acc.record(0.5, cmd, &standing_q(5.0), &STILL);
        acc.record(1.0, cmd, &standing_q(0.0), &STILL);
        acc.record(2.0, cmd, &standing_q(0.3), &STILL);
        let m = acc.finish(false, None, 2.001, 1e-3, 3, &Timings::default());
        assert!((m.vel_err_mean - 0.1).abs() < 1e-15);
        assert_eq!(m.steady_time, 1e-3);
        assert!((m.base_drift - 0.3).abs() < 1e-15);
        assert!(!m.fell);
    }

    #[test]
    fn a_run_ending_before_the_window_has_nan_means_and_a_failure_counts_as_a_fall() {
        let acc = MetricsAccumulator::new(2.0);
        let m = acc.finish(false, Some("t = 0.1 s: x".into()), 0.1, 1e-3, 10, &Timings::default());
        assert!(m.vel_err_mean.is_nan() && m.wz_mean.is_nan());
        assert!(m.fell);
    }
}
