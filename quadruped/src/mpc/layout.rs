//! The sequence of nodes of one MPC horizon, derived from the gait.

use super::settings::OcpKind;
use crate::planning::Gait;
use ocp_core::HorizonNode;

/// One node of the horizon.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum NodeKind {
    /// Force node `k` (dynamics over `[k, k+1]`).
    Force(usize),
    /// Step node before force node `k`: the feet flagged in the mask touch down at `k`.
    Step(usize, [bool; 4]),
    /// Time node before force node `k`: sets the integration time from `k` on.
    Time(usize),
}

impl NodeKind {
    /// The force-node index the node belongs to.
    pub fn force_node(&self) -> usize {
        match self {
            NodeKind::Force(k) | NodeKind::Step(k, _) | NodeKind::Time(k) => *k,
        }
    }
    /// The same node one MPC step later (index − 1), if it still exists (step and time nodes
    /// only exist before nodes `k ≥ 1`).
    pub fn shifted(&self) -> Option<NodeKind> {
        let k = self.force_node().checked_sub(1)?;
        if k == 0 && !matches!(self, NodeKind::Force(_)) {
            return None;
        }
        Some(match self {
            NodeKind::Force(_) => NodeKind::Force(k),
            NodeKind::Step(_, l) => NodeKind::Step(k, *l),
            NodeKind::Time(_) => NodeKind::Time(k),
        })
    }
}

/// Node sequence for `n` force nodes: footstep OCP: a step node before every force node where
/// feet touch down (`k ≥ 1`); Δt OCP: additionally a time node before node 1 (re-timing the rest
/// of the current phase) and before every later phase change.
pub fn horizon_layout(kind: OcpKind, gait: &Gait, n: usize) -> Vec<NodeKind> {
    let mut out = Vec::with_capacity(n + 8);
    horizon_layout_into(kind, gait, n, &mut out);
    out
}

/// [`horizon_layout`] into a reused buffer (no allocation once its capacity suffices).
pub fn horizon_layout_into(kind: OcpKind, gait: &Gait, n: usize, out: &mut Vec<NodeKind>) {
    out.clear();
    for k in 0..n {
        if k >= 1 {
            if kind == OcpKind::DtOptim && (k == 1 || gait.contacts(k) != gait.contacts(k - 1)) {
                out.push(NodeKind::Time(k));
            }
            if matches!(kind, OcpKind::Footstep | OcpKind::DtOptim) {
                let td = gait.touchdown_nodes(k);
                if td.iter().any(|b| *b) {
                    out.push(NodeKind::Step(k, td));
                }
            }
        }
        out.push(NodeKind::Force(k));
    }
}

impl NodeKind {
    /// Same node type and control size (force, time, or step with the same landing feet).
    pub fn same_shape(&self, other: &NodeKind) -> bool {
        match (self, other) {
            (NodeKind::Force(_), NodeKind::Force(_)) | (NodeKind::Time(_), NodeKind::Time(_)) => true,
            (NodeKind::Step(_, a), NodeKind::Step(_, b)) => a == b,
            _ => false,
        }
    }
    /// Control size.
    pub fn nu(&self) -> usize {
        match self {
            NodeKind::Force(_) => 12,
            NodeKind::Step(_, l) => 2 * l.iter().filter(|b| **b).count(),
            NodeKind::Time(_) => 1,
        }
    }
}

/// The MPC's nodes as nodes of an [`ocp_core::RecedingHorizon`].
impl HorizonNode for NodeKind {
    fn shifted(&self) -> Option<Self> {
        NodeKind::shifted(self)
    }
    fn same_shape(&self, other: &Self) -> bool {
        NodeKind::same_shape(self, other)
    }
    fn nu(&self) -> usize {
        NodeKind::nu(self)
    }
}
