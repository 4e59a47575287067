//! The external wrenches scheduled on a simulator's base, in a fixed-size buffer (scheduling
//! allocates nothing), shared by the simulators.

use super::{BaseWrench, SimError};

/// How many wrenches may be pending at once.
pub(crate) const MAX_WRENCHES: usize = 8;

/// Pending wrenches, each acting during `[start, start + duration)`.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct WrenchSchedule {
    slots: [Option<BaseWrench>; MAX_WRENCHES],
}

impl WrenchSchedule {
    /// Schedules `wrench`: finite entries and a positive duration, at most [`MAX_WRENCHES`] pending.
    pub fn add(&mut self, wrench: BaseWrench) -> Result<(), SimError> {
        let finite = wrench.force.iter().chain(wrench.torque.iter()).all(|x| x.is_finite())
            && wrench.start.is_finite()
            && wrench.duration.is_finite();
        if !finite {
            return Err(SimError::NonFinite { what: "wrench" });
        }
        if wrench.duration <= 0.0 {
            return Err(SimError::InvalidParameter("wrench duration must be > 0".into()));
        }
        match self.slots.iter_mut().find(|w| w.is_none()) {
            Some(slot) => {
                *slot = Some(wrench);
                Ok(())
            }
            None => Err(SimError::TooManyWrenches(MAX_WRENCHES)),
        }
    }

    /// Removes every wrench.
    pub fn clear(&mut self) {
        self.slots = [None; MAX_WRENCHES];
    }

    /// Removes the wrenches that have ended by time `end`.
    pub fn expire(&mut self, end: f64) {
        for w in self.slots.iter_mut() {
            if matches!(w, Some(x) if x.start + x.duration <= end) {
                *w = None;
            }
        }
    }

    /// The wrenches acting at time `t`.
    pub fn active(&self, t: f64) -> impl Iterator<Item = &BaseWrench> {
        self.slots.iter().flatten().filter(move |w| t >= w.start && t < w.start + w.duration)
    }
}
