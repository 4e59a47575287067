//! Finiteness of solver iterates: NaN-aware norms and the diagnosis that names the node and block of a NaN/inf.

use crate::solver::{NonFiniteQuantity, SolveStatus};
use ocp_core::{DataBlock, ShootingProblem};

/// `max |vᵢ|`, NaN when any entry is NaN (`f64::max` would drop it).
pub(crate) fn max_abs(v: &[f64]) -> f64 {
    let mut m = 0.0f64;
    let mut nan = false;
    for a in v {
        nan |= a.is_nan();
        m = m.max(a.abs());
    }
    if nan {
        f64::NAN
    } else {
        m
    }
}

/// [`max_abs`] over several vectors.
pub(crate) fn max_abs_all<'a>(vs: impl Iterator<Item = &'a [f64]>) -> f64 {
    vs.map(max_abs).fold(0.0, |m, a| if a.is_nan() || m.is_nan() { f64::NAN } else { m.max(a) })
}

/// The blocks a terminal node is asked for (its dynamics blocks are not used).
const TERMINAL_BLOCKS: [DataBlock; 3] = [DataBlock::Cost, DataBlock::Lx, DataBlock::Lxx];

/// The first node (in node order, terminal last) whose `calc` values (`xnext`, cost) at the
/// iterate are not finite.
pub(crate) fn non_finite_value(problem: &ShootingProblem) -> Option<SolveStatus> {
    let t_end = problem.horizon();
    (0..t_end)
        .find_map(|k| problem.running_data(k).first_non_finite_among(&DataBlock::VALUES).map(|b| (k, b)))
        .or_else(|| problem.terminal_data().first_non_finite_among(&[DataBlock::Cost]).map(|b| (t_end, b)))
        .map(|(node, b)| SolveStatus::NonFinite { node, quantity: NonFiniteQuantity::Model(b) })
}

/// The first non-finite block the model wrote at the iterate, looking at node `hint` first
/// (where the backward pass stopped), then at every node.
pub(crate) fn non_finite_block(problem: &ShootingProblem, hint: usize) -> Option<SolveStatus> {
    let t_end = problem.horizon();
    let at = |k: usize| {
        let found = if k == t_end {
            problem.terminal_data().first_non_finite_among(&TERMINAL_BLOCKS)
        } else {
            problem.running_data(k).first_non_finite()
        };
        found.map(|b| SolveStatus::NonFinite { node: k, quantity: NonFiniteQuantity::Model(b) })
    };
    at(hint.min(t_end)).or_else(|| (0..=t_end).find_map(at))
}
