//! The executed gait timing: how many nominal nodes the gait advances per MPC cycle.

use crate::planning::Gait;

/// The gait clock: the gait advances in nominal nodes, one per MPC cycle, or `rate` per cycle
/// when the Δt OCP re-timed the current phase (`rate = dt / Δt*`, filtered).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GaitClock {
    /// Nominal node time per real time.
    rate: f64,
    /// Fraction of a node elapsed since the last roll.
    phase: f64,
}

impl Default for GaitClock {
    fn default() -> Self {
        Self { rate: 1.0, phase: 0.0 }
    }
}

impl GaitClock {
    /// Nominal node time per real time (1 unless the Δt OCP re-timed the phase).
    pub fn rate(&self) -> f64 {
        self.rate
    }

    /// One MPC cycle later: rolls `gait` by every whole node elapsed.
    pub fn advance(&mut self, gait: &mut Gait) {
        self.phase += self.rate;
        while self.phase >= 1.0 - 1e-9 {
            gait.roll();
            self.phase -= 1.0;
        }
    }

    /// Moves the rate toward `dt / phase_dt` by `gain` (a non-finite or non-positive `phase_dt`
    /// is ignored).
    pub fn retime(&mut self, gain: f64, dt: f64, phase_dt: f64) {
        if phase_dt.is_finite() && phase_dt > 0.0 {
            self.rate += gain * (dt / phase_dt - self.rate);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_rate_of_one_half_rolls_the_gait_every_other_cycle() {
        let fresh = Gait::trot(0.32, 0.02).unwrap();
        let mut rolled = fresh.clone();
        rolled.roll();
        assert_ne!(rolled, fresh);
        let mut gait = fresh.clone();
        let mut clock = GaitClock::default();
        clock.retime(1.0, 0.02, 0.04);
        assert_eq!(clock.rate(), 0.5);
        clock.advance(&mut gait);
        assert_eq!(gait, fresh);
        clock.advance(&mut gait);
        assert_eq!(gait, rolled);
    }

    #[test]
    fn a_non_finite_or_non_positive_phase_duration_leaves_the_rate() {
        let mut clock = GaitClock::default();
        for d in [f64::NAN, f64::INFINITY, 0.0, -0.02] {
            clock.retime(0.3, 0.02, d);
        }
        assert_eq!(clock.rate(), 1.0);
        clock.retime(0.3, 0.02, 0.01);
        assert_eq!(clock.rate(), 1.0 + 0.3 * (2.0 - 1.0));
    }
}
