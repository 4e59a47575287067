//! Per-node footholds of the MPC from the footstep planner's plan.

use crate::planning::{Foot, FootholdPlan};

/// `footholds[k][i]`, `k = 0 ..= n`: where foot `i` stands at node `k` if it is in stance then, else
/// where it lands next (the first later phase in which it is in stance); the current position
/// when the plan says nothing.
pub fn footholds_from_plan(plan: &FootholdPlan, n: usize, feet: &[[f64; 2]; 4]) -> Vec<[[f64; 2]; 4]> {
    let mut out = Vec::with_capacity(n + 1);
    footholds_from_plan_into(plan, n, feet, &mut out);
    out
}

/// [`footholds_from_plan`] written into `out` (cleared first; no allocation when its capacity
/// holds `n + 1` entries).
pub fn footholds_from_plan_into(plan: &FootholdPlan, n: usize, feet: &[[f64; 2]; 4], out: &mut Vec<[[f64; 2]; 4]>) {
    out.clear();
    out.extend((0..=n).map(|k| {
        let mut t = *feet;
        for foot in Foot::ALL {
            let i = foot.index();
            let here = plan.foothold_at_node(k, foot);
            let next = || plan.as_slice().iter().filter(|p| p.start_node > k).find_map(|p| p.foothold(foot));
            if let Some(f) = here.or_else(next) {
                t[i] = [f[0], f[1]];
            }
        }
        t
    }));
}
