//! Which OCP the MPC solves and with what settings.

use crate::centroidal::{CentroidalParams, ForceWeights, ShoulderForm};
use serde::{Deserialize, Serialize};

/// The four OCPs of the paper.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum OcpKind {
    /// §III: lever arm at the reference CoM, implicit integration (convex).
    Linear,
    /// §IV: lever arm at the predicted CoM, shoulder penalty.
    NonLinear,
    /// §V: footholds as parameters, step nodes before touchdowns.
    Footstep,
    /// §VI: footholds and phase integration time as parameters, time nodes before each phase.
    DtOptim,
}

impl OcpKind {
    /// All four, in the paper's order.
    pub const ALL: [OcpKind; 4] = [OcpKind::Linear, OcpKind::NonLinear, OcpKind::Footstep, OcpKind::DtOptim];
    /// The CLI name.
    pub fn name(self) -> &'static str {
        match self {
            OcpKind::Linear => "linear",
            OcpKind::NonLinear => "nonlinear",
            OcpKind::Footstep => "footstep",
            OcpKind::DtOptim => "dt-optim",
        }
    }
    /// Parses a CLI name.
    pub fn from_name(s: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|k| k.name() == s)
    }
}

/// MPC settings. Defaults per kind follow the original wrappers (facts §1.1, §1.3, §1.4), on a
/// 16-node, 0.02 s horizon.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MpcSettings {
    /// The OCP.
    pub kind: OcpKind,
    /// Node duration (s).
    pub dt: f64,
    /// Number of force nodes in the horizon.
    pub nodes: usize,
    /// Solver iterations per cycle.
    pub iterations: usize,
    /// Robot parameters.
    pub params: CentroidalParams,
    /// Force-node weights.
    pub weights: ForceWeights,
    /// Step-length weights (x, y) of step nodes.
    pub step_weights: [f64; 2],
    /// Heuristic weights (x, y) of step nodes.
    pub step_heuristic_weights: [f64; 2],
    /// Flying-foot speed limit (m/s) and weight of the speed penalty (Δt OCP).
    pub speed_limit: f64,
    /// Weight of the speed penalty.
    pub speed_weight: f64,
    /// Bounds of the phase integration time as multiples of `dt`.
    pub dt_bounds: (f64, f64),
    /// Weight pulling a time node to the nominal `dt`.
    pub dt_weight: f64,
}

impl MpcSettings {
    /// Defaults for `kind`.
    pub fn new(kind: OcpKind) -> Self {
        let mut weights = ForceWeights::default();
        let mut params = CentroidalParams::default();
        let iterations = match kind {
            // at most; the solver stops at convergence. The paper's 3 are enough between contact
            // switches, but right after one the warm start needs up to 4 (with 3 the robot
            // sinks and falls laterally: measured)
            OcpKind::Linear | OcpKind::NonLinear => 10,
            OcpKind::Footstep => 5,
            // non-smooth speed penalty, non-convex in the phase durations: a cycle either
            // converges within a few iterations or enters a cycle of regularisation shifts at the
            // time nodes where the cost moves by ~1e-6 relative per iteration; more than 15 only
            // prolongs those (docs/results.md, "Speed of the sweeps"; the original ran two stages
            // of up to 100)
            OcpKind::DtOptim => 15,
        };
        match kind {
            OcpKind::Linear => weights.shoulder = 0.0,
            OcpKind::NonLinear => {}
            OcpKind::Footstep | OcpKind::DtOptim => {
                // facts §1.3 (footstep wrapper)
                let s03 = 0.3f64.sqrt();
                weights.state = [
                    0.3,
                    0.3,
                    2.0,
                    0.9,
                    1.0,
                    0.4,
                    1.5 * s03,
                    2.0 * s03,
                    2f64.sqrt(),
                    0.05 * 0.9f64.sqrt(),
                    0.07,
                    0.05 * 0.4f64.sqrt(),
                ];
                weights.friction = 0.5;
                params.mu = 1.0 / 2f64.sqrt();
                params.min_fz = 0.0;
            }
        }
        weights.shoulder_form = ShoulderForm::Squared;
        Self {
            kind,
            dt: 0.02,
            nodes: 16,
            iterations,
            params,
            weights,
            step_weights: [0.8, 0.8],
            step_heuristic_weights: [0.3, 0.4],
            speed_limit: 1.5,
            speed_weight: 5.0,
            dt_bounds: (0.9, 2.3),
            dt_weight: 0.0,
        }
    }
}
