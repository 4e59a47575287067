//! The output of the footstep planner: the foothold of every foot for each phase of the horizon.

use nalgebra::Vector3;

use super::gait::MAX_PHASES;
use super::phase::{Foot, Phase};

/// Capacity of a [`FootholdPlan`]: two gait periods' worth of rows.
pub const MAX_PLAN_PHASES: usize = 2 * MAX_PHASES;

/// One phase of the horizon with its footholds (the original `fsteps` row
/// `[n_nodes, (x, y, z) × 4]`, with `None` where the original has NaN).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlannedPhase {
    /// The phase (nodes within the horizon and stance flags).
    pub phase: Phase,
    /// Horizon node at which the phase starts.
    pub start_node: usize,
    /// Time (s) from node 0 to the start of the phase, `start_node · dt`.
    pub start_time: f64,
    /// Feet that touch down at the start of this phase (swing in the previous phase, stance here);
    /// always `false` for phase 0.
    pub touchdown: [bool; 4],
    /// Foothold of each stance foot in the local frame L; `None` for swing feet.
    pub footholds: [Option<Vector3<f64>>; 4],
}

impl PlannedPhase {
    const EMPTY: PlannedPhase = PlannedPhase {
        phase: Phase::new(0, [false; 4]),
        start_node: 0,
        start_time: 0.0,
        touchdown: [false; 4],
        footholds: [None; 4],
    };

    /// Foothold of `foot` during this phase (`None` while it swings).
    pub fn foothold(&self, foot: Foot) -> Option<Vector3<f64>> {
        self.footholds[foot.index()]
    }
}

/// Footholds for each phase of a horizon, in fixed-capacity storage ([`MAX_PLAN_PHASES`] phases);
/// filled in place by [`crate::planning::FootstepPlanner::plan_into`] without allocation.
#[derive(Debug, Clone, PartialEq)]
pub struct FootholdPlan {
    pub(super) phases: [PlannedPhase; MAX_PLAN_PHASES],
    pub(super) len: usize,
}

impl Default for FootholdPlan {
    fn default() -> Self {
        Self::new()
    }
}

impl FootholdPlan {
    /// An empty plan.
    pub const fn new() -> Self {
        Self { phases: [PlannedPhase::EMPTY; MAX_PLAN_PHASES], len: 0 }
    }

    /// Number of planned phases.
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether the plan has no phase.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// The planned phases, in horizon order.
    pub fn as_slice(&self) -> &[PlannedPhase] {
        &self.phases[..self.len]
    }

    /// Phase `i` of the plan, `None` if out of range.
    pub fn get(&self, i: usize) -> Option<&PlannedPhase> {
        self.as_slice().get(i)
    }

    /// The planned phase containing horizon node `k`, `None` beyond the horizon.
    pub fn phase_at_node(&self, k: usize) -> Option<&PlannedPhase> {
        self.as_slice().iter().find(|p| k >= p.start_node && k < p.start_node + p.phase.nodes)
    }

    /// Foothold of `foot` at horizon node `k` (`None` while it swings or beyond the horizon).
    pub fn foothold_at_node(&self, k: usize, foot: Foot) -> Option<Vector3<f64>> {
        self.phase_at_node(k).and_then(|p| p.foothold(foot))
    }

    /// The next landing position of `foot`: its foothold at its first touchdown within the horizon.
    pub fn next_touchdown(&self, foot: Foot) -> Option<Vector3<f64>> {
        self.as_slice().iter().find(|p| p.touchdown[foot.index()]).and_then(|p| p.foothold(foot))
    }

    pub(super) fn clear(&mut self) {
        self.len = 0;
    }

    pub(super) fn push(&mut self, phase: PlannedPhase) -> bool {
        match self.phases.get_mut(self.len) {
            Some(slot) => {
                *slot = phase;
                self.len += 1;
                true
            }
            None => false,
        }
    }
}
