//! Contact queries on a [`Gait`]: flags at a node, touchdown/lift-off events, times to the next
//! event, swing/stance durations and the phases of a horizon. All O(number of phases), no allocation.

use super::gait::Gait;
use super::phase::{Foot, Phase};

/// The stored phase that contains a node, as returned by [`Gait::phase_at`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PhaseSlot {
    /// Index of the row in the stored list (`0 .. phase_count()`); 0 is the current phase.
    pub index: usize,
    /// Node of the horizon (same unwrapped numbering as the query) at which this occurrence of the
    /// row starts; `start ≤ k < start + phase.nodes`.
    pub start: usize,
    /// The row itself.
    pub phase: Phase,
}

impl Gait {
    /// The stored phase containing horizon node `k` (periodic: node `k` is node `k mod P`).
    pub fn phase_at(&self, k: usize) -> PhaseSlot {
        let p = self.period_nodes;
        let base = k - k % p;
        let mut local = k % p;
        let mut start = base;
        for index in 0..self.len {
            let phase = self.row(index);
            if local < phase.nodes {
                return PhaseSlot { index, start, phase };
            }
            local -= phase.nodes;
            start += phase.nodes;
        }
        // Unreachable: the rows sum to P > k mod P. Return the last row rather than panicking.
        let phase = self.row(self.len - 1);
        PhaseSlot { index: self.len - 1, start: start - phase.nodes, phase }
    }

    /// Contact flags (FL, FR, HL, HR; `true` = stance) at horizon node `k`, wrapping periodically.
    pub fn contacts(&self, k: usize) -> [bool; 4] {
        self.phase_at(k).phase.stance
    }

    /// Contact flags at node `k − 1`, with node −1 ≡ node `P − 1` (the gait is periodic).
    fn previous_contacts(&self, k: usize) -> [bool; 4] {
        let p = self.period_nodes;
        self.contacts((k + p - 1) % p)
    }

    /// Feet that touch down at node `k`: swing at node `k − 1` and stance at node `k` (node −1 is
    /// node `P − 1`).
    pub fn touchdown_nodes(&self, k: usize) -> [bool; 4] {
        let (prev, cur) = (self.previous_contacts(k), self.contacts(k));
        std::array::from_fn(|f| !prev[f] && cur[f])
    }

    /// Feet that lift off at node `k`: stance at node `k − 1` and swing at node `k`.
    pub fn liftoff_nodes(&self, k: usize) -> [bool; 4] {
        let (prev, cur) = (self.previous_contacts(k), self.contacts(k));
        std::array::from_fn(|f| prev[f] && !cur[f])
    }

    /// First node `k ∈ [0, P)` at which `foot` switches to `to_stance` (from the other state at
    /// `k − 1`), scanning row boundaries only.
    fn next_switch(&self, foot: Foot, to_stance: bool) -> Option<usize> {
        let f = foot.index();
        let mut prev = self.row(self.len - 1).stance[f];
        let mut start = 0;
        for i in 0..self.len {
            let row = self.row(i);
            if row.stance[f] == to_stance && prev != to_stance {
                return Some(start);
            }
            prev = row.stance[f];
            start += row.nodes;
        }
        None
    }

    /// Number of consecutive nodes from node `start` during which `foot` keeps the state it has at
    /// `start` (capped at `P`).
    fn run_length(&self, foot: Foot, start: usize) -> usize {
        let f = foot.index();
        let slot = self.phase_at(start);
        let state = slot.phase.stance[f];
        let mut count = slot.start + slot.phase.nodes - start;
        let mut i = slot.index;
        while count < self.period_nodes {
            i = (i + 1) % self.len;
            let row = self.row(i);
            if row.stance[f] != state {
                break;
            }
            count += row.nodes;
        }
        count.min(self.period_nodes)
    }

    /// Time (s) from node 0 to the next touchdown of `foot`: `k · dt` for the first `k ∈ [0, P)` with
    /// the foot swinging at `k − 1` and in stance at `k` (0 when it lands at node 0). `None` if the
    /// foot never swings or never touches down within a period.
    pub fn time_to_touchdown(&self, foot: Foot) -> Option<f64> {
        self.next_switch(foot, true).map(|k| k as f64 * self.dt)
    }

    /// Time (s) from node 0 to the next lift-off of `foot` (first stance → swing switch at `k ∈ [0, P)`),
    /// `None` if the foot never leaves (or never touches) the ground.
    pub fn time_to_liftoff(&self, foot: Foot) -> Option<f64> {
        self.next_switch(foot, false).map(|k| k as f64 * self.dt)
    }

    /// Duration (s) of the next complete swing of `foot`, the one starting at its next lift-off.
    /// A foot that never swings gives 0; a foot that always swings gives the period.
    pub fn swing_duration(&self, foot: Foot) -> f64 {
        self.duration(foot, false)
    }

    /// Duration (s) of the next complete stance of `foot`, the one starting at its next touchdown
    /// (the current one if it lands at node 0). Never in stance gives 0, always in stance the period.
    pub fn stance_duration(&self, foot: Foot) -> f64 {
        self.duration(foot, true)
    }

    fn duration(&self, foot: Foot, stance: bool) -> f64 {
        match self.next_switch(foot, stance) {
            Some(k) => self.run_length(foot, k) as f64 * self.dt,
            None if self.row(0).stance[foot.index()] == stance => self.period(),
            None => 0.0,
        }
    }

    /// Iterator over the phases of a horizon of `n` nodes from node 0: the stored rows in order,
    /// repeated periodically, the last one shortened so that the node counts sum to `n`.
    /// Adjacent rows may share a pattern (a current phase split by [`Gait::roll`]).
    pub fn phases(&self, n: usize) -> HorizonPhases<'_> {
        HorizonPhases { gait: self, row: 0, remaining: n }
    }
}

/// Iterator returned by [`Gait::phases`]; yields [`Phase`]s by value, no allocation.
#[derive(Debug, Clone)]
pub struct HorizonPhases<'a> {
    gait: &'a Gait,
    row: usize,
    remaining: usize,
}

impl Iterator for HorizonPhases<'_> {
    type Item = Phase;

    fn next(&mut self) -> Option<Phase> {
        if self.remaining == 0 {
            return None;
        }
        let row = self.gait.row(self.row % self.gait.len);
        self.row = (self.row + 1) % self.gait.len;
        let nodes = row.nodes.min(self.remaining);
        self.remaining -= nodes;
        Some(Phase::new(nodes, row.stance))
    }
}
