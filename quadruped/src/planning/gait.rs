//! The periodic contact timeline (gait scheduler) and its roll by one MPC node.
//!
//! The timeline is the original `gait` array of `FootstepPlanner.py` (facts §2): a list of rows
//! `[n_nodes, c_FL, c_FR, c_HL, c_HR]` covering exactly one gait period from the current node.
//! Here the rows are [`Phase`]s kept in a fixed-capacity ring, so that [`Gait::roll`] and every
//! query run without allocation.

use super::error::GaitError;
use super::phase::{Phase, ALL_STANCE};

/// Capacity of the phase ring (the original array has 20 rows). A gait definition may have at most
/// `MAX_PHASES − 1` phases: rolling can split the current phase in two and needs one spare slot.
pub const MAX_PHASES: usize = 20;

const NO_PHASE: Phase = Phase::new(0, [false; 4]);
const FL_HR: [bool; 4] = [true, false, false, true];
const FR_HL: [bool; 4] = [false, true, true, false];
const FL_HL: [bool; 4] = [true, false, true, false];
const FR_HR: [bool; 4] = [false, true, false, true];
const FL_FR: [bool; 4] = [true, true, false, false];
const HL_HR: [bool; 4] = [false, false, true, true];

/// A periodic contact timeline: phases of whole MPC nodes of duration `dt`, starting at the current
/// node (node 0 of the MPC horizon) and covering exactly one period.
///
/// Invariants (checked by the constructors): at least one phase, every phase at least one node,
/// `dt` positive and finite, at most [`MAX_PHASES`]` − 1` phases. The period `P` (in nodes) is the
/// sum of the phase lengths and is left unchanged by [`Gait::roll`]. Node `k ≥ P` is node `k mod P`.
#[derive(Debug, Clone, PartialEq)]
pub struct Gait {
    pub(super) ring: [Phase; MAX_PHASES],
    pub(super) head: usize,
    pub(super) len: usize,
    pub(super) dt: f64,
    pub(super) period_nodes: usize,
}

/// `period / dt` as a whole number of nodes, or the error saying why not.
fn period_nodes(period: f64, dt: f64) -> Result<usize, GaitError> {
    check_dt(dt)?;
    if !(period.is_finite() && period > 0.0) {
        return Err(GaitError::InvalidPeriod { period });
    }
    let ratio = period / dt;
    let nodes = ratio.round();
    if nodes < 1.0 || (ratio - nodes).abs() > 1e-6 || nodes > usize::MAX as f64 / 4.0 {
        return Err(GaitError::PeriodNotWholeNodes { period, dt });
    }
    Ok(nodes as usize)
}

fn check_dt(dt: f64) -> Result<(), GaitError> {
    if dt.is_finite() && dt > 0.0 {
        Ok(())
    } else {
        Err(GaitError::InvalidDt { dt })
    }
}

fn split(gait: &'static str, nodes: usize, parts: usize) -> Result<usize, GaitError> {
    let remainder = nodes % parts;
    if remainder == 0 {
        Ok(nodes / parts)
    } else {
        Err(GaitError::PeriodNotDivisible { gait, nodes, parts })
    }
}

impl Gait {
    /// A gait from a custom list of phases (the first phase starts at node 0), for nodes of `dt`
    /// seconds. The period is `dt · Σ nodes`.
    ///
    /// # Errors
    /// [`GaitError::Empty`], [`GaitError::ZeroNodes`], [`GaitError::TooManyPhases`] (more than
    /// `MAX_PHASES − 1`), [`GaitError::InvalidDt`].
    pub fn new(phases: &[Phase], dt: f64) -> Result<Self, GaitError> {
        check_dt(dt)?;
        if phases.is_empty() {
            return Err(GaitError::Empty);
        }
        if phases.len() > MAX_PHASES - 1 {
            return Err(GaitError::TooManyPhases { count: phases.len(), max: MAX_PHASES - 1 });
        }
        if let Some(index) = phases.iter().position(|p| p.nodes == 0) {
            return Err(GaitError::ZeroNodes { index });
        }
        let mut ring = [NO_PHASE; MAX_PHASES];
        ring[..phases.len()].copy_from_slice(phases);
        let period_nodes = phases.iter().map(|p| p.nodes).sum();
        Ok(Self { ring, head: 0, len: phases.len(), dt, period_nodes })
    }

    /// Two alternating support patterns, each lasting half the period, `N = T/(2 dt)` nodes:
    /// `[N a, N b]`, or with `transitions` the original's `[1 all, N−1 a, 1 all, N−1 b]`
    /// (a one-node four-contact row before each half; facts §2).
    ///
    /// # Errors
    /// Invalid `period`/`dt`, a period that is not an even number of nodes, or with transitions
    /// `N < 2`.
    pub fn alternating(a: [bool; 4], b: [bool; 4], period: f64, dt: f64, transitions: bool) -> Result<Self, GaitError> {
        let name = if transitions { "two-beat gait with transitions" } else { "two-beat gait" };
        let nodes = period_nodes(period, dt)?;
        let half = split(name, nodes, 2)?;
        if transitions {
            if half < 2 {
                return Err(GaitError::PeriodTooShort { gait: name, nodes, min: 4 });
            }
            Self::new(
                &[
                    Phase::new(1, ALL_STANCE),
                    Phase::new(half - 1, a),
                    Phase::new(1, ALL_STANCE),
                    Phase::new(half - 1, b),
                ],
                dt,
            )
        } else {
            Self::new(&[Phase::new(half, a), Phase::new(half, b)], dt)
        }
    }

    /// Trot without transition rows (the later C++ `Gait.cpp`): `[N FL+HR, N FR+HL]`, `N = T/(2 dt)`.
    ///
    /// # Errors
    /// Invalid `period`/`dt` or an odd number of nodes per period.
    pub fn trot(period: f64, dt: f64) -> Result<Self, GaitError> {
        Self::alternating(FL_HR, FR_HL, period, dt, false)
    }

    /// The walking trot of the paper's simulations (M0 `FootstepPlanner.py`):
    /// `[1 all, N−1 FL+HR, 1 all, N−1 FR+HL]` with `N = T/(2 dt)`; e.g. `[1, 7, 1, 7]` for
    /// T = 0.32 s, dt = 0.02 s.
    ///
    /// # Errors
    /// Invalid `period`/`dt`, an odd number of nodes, or `N < 2`.
    pub fn walking_trot(period: f64, dt: f64) -> Result<Self, GaitError> {
        Self::alternating(FL_HR, FR_HL, period, dt, true)
    }

    /// Pace (lateral pairs) as in the C++ `Gait.cpp`: `[N FL+HL, N FR+HR]`. The original Python
    /// "side-walking" gait with transitions is `Gait::alternating(FL+HL, FR+HR, T, dt, true)`.
    ///
    /// # Errors
    /// Invalid `period`/`dt` or an odd number of nodes per period.
    pub fn pace(period: f64, dt: f64) -> Result<Self, GaitError> {
        Self::alternating(FL_HL, FR_HR, period, dt, false)
    }

    /// Bound (front pair, then hind pair) as in the C++ `Gait.cpp`: `[N FL+FR, N HL+HR]`. The original
    /// Python bounding gait with transitions is `Gait::alternating(FL+FR, HL+HR, T, dt, true)`.
    ///
    /// # Errors
    /// Invalid `period`/`dt` or an odd number of nodes per period.
    pub fn bound(period: f64, dt: f64) -> Result<Self, GaitError> {
        Self::alternating(FL_FR, HL_HR, period, dt, false)
    }

    /// Static walk, one foot swinging at a time: four phases of `T/4` nodes, each with three feet in
    /// stance. The swing order is the lateral sequence HL, FL, HR, FR (the order of the C++
    /// `Gait.cpp` walk is not recorded in the facts — an assumption, documented here).
    ///
    /// # Errors
    /// Invalid `period`/`dt` or a period that is not a multiple of 4 nodes.
    pub fn walk(period: f64, dt: f64) -> Result<Self, GaitError> {
        let nodes = period_nodes(period, dt)?;
        let q = split("walk", nodes, 4)?;
        let swing = |foot: usize| {
            let mut s = ALL_STANCE;
            s[foot] = false;
            Phase::new(q, s)
        };
        Self::new(&[swing(2), swing(0), swing(3), swing(1)], dt)
    }

    /// Standing on four feet for the whole period: `[2N all]` = `[T/dt all]`.
    ///
    /// # Errors
    /// Invalid `period`/`dt` or a period that is not a whole number of nodes.
    pub fn static_stand(period: f64, dt: f64) -> Result<Self, GaitError> {
        let nodes = period_nodes(period, dt)?;
        Self::new(&[Phase::new(nodes, ALL_STANCE)], dt)
    }

    /// Node duration (s).
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// Period in nodes `P = Σ nodes` (constant under [`Gait::roll`]); the stored timeline covers nodes
    /// `0 .. P` of the horizon.
    pub fn horizon_nodes(&self) -> usize {
        self.period_nodes
    }

    /// Period in seconds, `P · dt`.
    pub fn period(&self) -> f64 {
        self.period_nodes as f64 * self.dt
    }

    /// Number of stored phases (rows), at most [`MAX_PHASES`].
    pub fn phase_count(&self) -> usize {
        self.len
    }

    /// The `i`-th stored phase (row), `i < phase_count()`; row 0 is the current phase with its
    /// remaining nodes. `None` when out of range.
    pub fn phase(&self, i: usize) -> Option<Phase> {
        (i < self.len).then(|| self.row(i))
    }

    /// Row `i` of the ring, `i < len` (unchecked modulo access; never panics).
    pub(super) fn row(&self, i: usize) -> Phase {
        self.ring[(self.head + i) % MAX_PHASES]
    }

    fn row_mut(&mut self, i: usize) -> &mut Phase {
        &mut self.ring[(self.head + i) % MAX_PHASES]
    }

    /// Advances the timeline by one MPC node, exactly as the original (facts §2):
    /// 1. if the first row's pattern equals the last row's pattern, the last row gets one more node;
    ///    otherwise a new one-node row with the first row's pattern is appended;
    /// 2. the first row loses one node and is removed when it reaches zero.
    ///
    /// The period is unchanged, so after `P` rolls the gait is back to its definition (up to the
    /// splitting of rows). O(1), no allocation.
    pub fn roll(&mut self) {
        let first = self.row(0).stance;
        let last = self.len - 1;
        if self.row(last).stance == first {
            self.row_mut(last).nodes += 1;
        } else {
            // The list covers one period: at most (definition rows + 1) rows, within MAX_PHASES.
            debug_assert!(self.len < MAX_PHASES);
            let len = self.len;
            *self.row_mut(len) = Phase::new(1, first);
            self.len += 1;
        }
        let head = self.row_mut(0);
        head.nodes -= 1;
        if head.nodes == 0 {
            self.head = (self.head + 1) % MAX_PHASES;
            self.len -= 1;
        }
    }
}
