//! One row of a contact timeline and the foot indexing.

/// A foot of Solo-12, in the order used everywhere in this crate (FL, FR, HL, HR).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Foot {
    /// Front left.
    FL = 0,
    /// Front right.
    FR = 1,
    /// Hind left.
    HL = 2,
    /// Hind right.
    HR = 3,
}

impl Foot {
    /// The four feet in storage order FL, FR, HL, HR.
    pub const ALL: [Foot; 4] = [Foot::FL, Foot::FR, Foot::HL, Foot::HR];

    /// Index of the foot in every `[_; 4]` array of this module (FL = 0, FR = 1, HL = 2, HR = 3).
    pub const fn index(self) -> usize {
        self as usize
    }
}

/// Stance flags with the four feet on the ground.
pub const ALL_STANCE: [bool; 4] = [true; 4];

/// One phase of a contact timeline: `nodes` consecutive MPC nodes during which the feet flagged
/// `true` in `stance` (order FL, FR, HL, HR) are in contact and the others swing.
///
/// This is one row `[n_nodes, c_FL, c_FR, c_HL, c_HR]` of the original `gait` array (facts §2).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Phase {
    /// Number of MPC nodes of the phase (at least 1 in a valid gait).
    pub nodes: usize,
    /// Contact flags, `true` = stance, in the order FL, FR, HL, HR.
    pub stance: [bool; 4],
}

impl Phase {
    /// A phase of `nodes` nodes with the given stance flags.
    pub const fn new(nodes: usize, stance: [bool; 4]) -> Self {
        Self { nodes, stance }
    }

    /// Whether `foot` is in stance during this phase.
    pub const fn is_stance(&self, foot: Foot) -> bool {
        self.stance[foot.index()]
    }

    /// Number of feet in stance (0 = flying phase, 4 = full support).
    pub fn stance_count(&self) -> usize {
        self.stance.iter().filter(|&&s| s).count()
    }
}
