//! The layout of the (augmented) centroidal state: the base state `x = [p, rpy, v, ω]`, then the
//! static parameters of a [`ParamLayout`] — the footholds `(c_x, c_y)` of FL, FR, HL, HR and the
//! integration time `Δt`.

use serde::{Deserialize, Serialize};
use std::ops::Range;

/// Which static parameters the node carries, in this order: the 8 foothold coordinates
/// `(c_x, c_y)` of FL, FR, HL, HR, then the integration time `Δt`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct ParamLayout {
    /// Footholds are parameters (footstep and Δt OCPs).
    pub feet: bool,
    /// The integration time is a parameter (Δt OCP).
    pub dt: bool,
}

impl ParamLayout {
    /// Number of parameters.
    pub fn np(&self) -> usize {
        8 * self.feet as usize + self.dt as usize
    }
    /// Index of `Δt` among the parameters.
    pub fn dt_index(&self) -> Option<usize> {
        self.dt.then_some(8 * self.feet as usize)
    }
}

/// Where each part of the augmented state `[x (12), c_FL, c_FR, c_HL, c_HR (2 each), Δt]` sits,
/// for the parameters of a [`ParamLayout`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct StateLayout(pub ParamLayout);

impl StateLayout {
    /// Size of the base state `[p, rpy, v, ω]`.
    pub const BASE: usize = 12;

    /// Size of the augmented state.
    pub fn nx(&self) -> usize {
        Self::BASE + self.0.np()
    }
    /// The base state `[p, rpy, v, ω]`.
    pub fn base(&self) -> Range<usize> {
        0..Self::BASE
    }
    /// The static parameters (empty without any).
    pub fn params(&self) -> Range<usize> {
        Self::BASE..self.nx()
    }
    /// The foothold `(c_x, c_y)` of foot `i` (FL, FR, HL, HR), if the footholds are parameters.
    pub fn foothold(&self, i: usize) -> Option<Range<usize>> {
        let start = Self::BASE + 2 * i;
        (self.0.feet && i < 4).then_some(start..start + 2)
    }
    /// The integration time `Δt`, if it is a parameter.
    pub fn dt(&self) -> Option<usize> {
        self.0.dt_index().map(|k| Self::BASE + k)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_footholds_follow_the_base_state_and_the_time_follows_the_footholds() {
        let dt_ocp = StateLayout(ParamLayout { feet: true, dt: true });
        assert_eq!((dt_ocp.nx(), dt_ocp.base(), dt_ocp.params()), (21, 0..12, 12..21));
        assert_eq!(dt_ocp.foothold(0), Some(12..14));
        assert_eq!(dt_ocp.foothold(3), Some(18..20));
        assert_eq!(dt_ocp.foothold(4), None);
        assert_eq!(dt_ocp.dt(), Some(20));
        let linear = StateLayout::default();
        assert_eq!((linear.nx(), linear.params(), linear.foothold(0), linear.dt()), (12, 12..12, None, None));
        assert_eq!(StateLayout(ParamLayout { feet: false, dt: true }).dt(), Some(12));
    }
}
