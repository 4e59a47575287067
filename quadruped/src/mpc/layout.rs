//! The sequence of nodes of one MPC horizon, derived from the gait.

use super::settings::OcpKind;
use crate::planning::Gait;

/// One node of the horizon.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum NodeKind {
    /// Force node `k` (dynamics over `[k, k+1]`).
    Force(usize),
    /// Step node before force node `k`: the feet in `landing` touch down at `k`.
    Step(usize, Vec<usize>),
    /// Time node before force node `k`: sets the integration time from `k` on.
    Time(usize),
}

impl NodeKind {
    /// The force-node index the node belongs to.
    pub fn node(&self) -> usize {
        match self {
            NodeKind::Force(k) | NodeKind::Step(k, _) | NodeKind::Time(k) => *k,
        }
    }
    /// The same node one MPC step later (index − 1), if it still exists.
    pub fn shifted(&self) -> Option<NodeKind> {
        let k = self.node().checked_sub(1)?;
        Some(match self {
            NodeKind::Force(_) => NodeKind::Force(k),
            NodeKind::Step(_, l) => NodeKind::Step(k, l.clone()),
            NodeKind::Time(_) => NodeKind::Time(k),
        })
    }
}

/// Node sequence for `n` force nodes: footstep OCP: a step node before every force node where
/// feet touch down (`k ≥ 1`); Δt OCP: additionally a time node before node 1 (re-timing the rest
/// of the current phase) and before every later phase change.
pub fn horizon_layout(kind: OcpKind, gait: &Gait, n: usize) -> Vec<NodeKind> {
    let mut out = Vec::with_capacity(n + 8);
    for k in 0..n {
        if k >= 1 {
            if kind == OcpKind::DtOptim && (k == 1 || gait.contacts(k) != gait.contacts(k - 1)) {
                out.push(NodeKind::Time(k));
            }
            if matches!(kind, OcpKind::Footstep | OcpKind::DtOptim) {
                let td = gait.touchdown_nodes(k);
                let landing: Vec<usize> = (0..4).filter(|&i| td[i]).collect();
                if !landing.is_empty() {
                    out.push(NodeKind::Step(k, landing));
                }
            }
        }
        out.push(NodeKind::Force(k));
    }
    out
}
