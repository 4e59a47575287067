//! The swing state of the four feet: one [`SwingTrajectory`] per foot, its swing clock, its last
//! sample and landing point, advanced once per control tick.
//!
//! The swing clock runs in nominal seconds at `rate` × real time (the Δt OCP re-times a phase);
//! [`SwingFeet::references`] gives the samples with their derivatives in real time, for the
//! whole-body controller.

use nalgebra::Vector3;

use super::error::WbcError;
use super::swing::{SwingParams, SwingSample, SwingTrajectory};

const REST: SwingSample = SwingSample {
    position: Vector3::new(0.0, 0.0, 0.0),
    velocity: Vector3::new(0.0, 0.0, 0.0),
    acceleration: Vector3::new(0.0, 0.0, 0.0),
};

/// The swing trajectories of four feet and their clocks (world axes).
#[derive(Clone, Debug, PartialEq)]
pub struct SwingFeet {
    trajectories: [SwingTrajectory; 4],
    /// Swing time of each foot in nominal seconds.
    time: [f64; 4],
    /// Last sample of each trajectory (nominal time derivatives).
    sample: [SwingSample; 4],
    /// [`Self::sample`] with real-time derivatives.
    reference: [SwingSample; 4],
    /// Landing point (world xy) each swing is re-planned toward.
    landing: [[f64; 2]; 4],
}

impl SwingFeet {
    /// Four feet at rest with trajectories of `params` and the initial duration `duration` (s).
    pub fn new(params: SwingParams, duration: f64) -> Result<Self, WbcError> {
        let trajectory = SwingTrajectory::new(params, duration)?;
        Ok(Self {
            trajectories: std::array::from_fn(|_| trajectory.clone()),
            time: [0.0; 4],
            sample: [REST; 4],
            reference: [REST; 4],
            landing: [[0.0; 2]; 4],
        })
    }

    /// Foot `foot` lifts off from `position` (world) for a swing of `duration` seconds (nominal).
    pub fn lift_off(&mut self, foot: usize, duration: f64, position: Vector3<f64>) -> Result<(), WbcError> {
        self.trajectories[foot].restart(duration)?;
        self.time[foot] = 0.0;
        self.sample[foot] = SwingSample { position, velocity: Vector3::zeros(), acceleration: Vector3::zeros() };
        Ok(())
    }

    /// Sets where foot `foot` lands (world xy); the next [`Self::advance`] re-plans toward it.
    pub fn set_landing(&mut self, foot: usize, landing: [f64; 2]) {
        self.landing[foot] = landing;
    }

    /// One control tick of `period` seconds for every foot not in `stance`: re-plans from the last
    /// sample toward the landing point (a refused re-plan keeps the previous plan), advances the
    /// swing clock by `period · rate` and samples.
    pub fn advance(&mut self, stance: [bool; 4], period: f64, rate: f64) {
        for i in 0..4 {
            if stance[i] {
                continue;
            }
            let (ts, s) = (self.time[i], self.sample[i]);
            let trajectory = &mut self.trajectories[i];
            let _ = trajectory.replan(
                ts.min(trajectory.duration() - 1e-6),
                [s.position[0], s.position[1]],
                [s.velocity[0], s.velocity[1]],
                [s.acceleration[0], s.acceleration[1]],
                self.landing[i],
            );
            self.time[i] += period * rate;
            let s = trajectory.sample(self.time[i]);
            self.sample[i] = s;
            // derivatives in real time
            self.reference[i] = SwingSample {
                position: s.position,
                velocity: s.velocity * rate,
                acceleration: s.acceleration * (rate * rate),
            };
        }
    }

    /// The last samples with real-time derivatives (a foot in stance keeps its last swing's).
    pub fn references(&self) -> [SwingSample; 4] {
        self.reference
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_stance_foot_does_not_move_and_a_swing_foot_reaches_its_landing_point() {
        let mut feet = SwingFeet::new(SwingParams::default(), 0.16).unwrap();
        feet.lift_off(1, 0.1, Vector3::new(0.2, -0.1, 0.0)).unwrap();
        feet.set_landing(1, [0.25, -0.1]);
        let stance = [true, false, true, true];
        for _ in 0..120 {
            feet.advance(stance, 1e-3, 1.0);
        }
        let r = feet.references();
        assert_eq!(r[0], REST);
        assert!((r[1].position[0] - 0.25).abs() < 1e-9 && (r[1].position[1] + 0.1).abs() < 1e-9);
        assert!(r[1].velocity.norm() < 1e-9);
    }

    #[test]
    fn the_rate_scales_the_derivatives_into_real_time() {
        let mut a = SwingFeet::new(SwingParams::default(), 0.16).unwrap();
        a.lift_off(0, 0.2, Vector3::zeros()).unwrap();
        a.set_landing(0, [0.1, 0.0]);
        let mut b = a.clone();
        a.advance([false, true, true, true], 2e-3, 1.0);
        b.advance([false, true, true, true], 1e-3, 2.0);
        let (ra, rb) = (a.references()[0], b.references()[0]);
        assert_eq!(ra.position, rb.position);
        assert!((rb.velocity - 2.0 * ra.velocity).norm() < 1e-12);
        assert!((rb.acceleration - 4.0 * ra.acceleration).norm() < 1e-9);
    }
}
