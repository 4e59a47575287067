//! Step nodes (foothold displacement) and time nodes (new integration time) of the footstep and
//! Δt OCPs: [`ocp_core::ParameterUpdateNode`]s with the costs below.

use super::speed::FootSpeedPenalty;
use super::state_layout::ParamLayout;
use super::tracking::state_tracking;
use ocp_core::{ControlBounds, DMatrix, DVector, ParameterUpdate, ParameterUpdateNode, ParametricCost, ParametricData};
use ocp_core::{OcpError, StateManifold, VectorState};
use std::sync::Arc;

/// Cost of a step node, control `δ` = displacements `(δ_x, δ_y)` of the landing feet:
///
/// `ℓ = ½‖w_s(x − x*)‖² + ½Σ_feet ‖w_h(c_i − c_i,heur)‖² + ½‖w_step ⊙ δ‖² + Σ_landing ℓ_speed`
///
/// (the heuristic is evaluated on the held footholds, all feet, as in the original; the speed
/// penalty, Δt OCP only, uses the Δt parameter).
#[derive(Debug, Clone, Default)]
pub struct StepCost {
    /// State weights.
    pub state_weights: [f64; 12],
    /// Reference state.
    pub x_ref: [f64; 12],
    /// Heuristic weights (x, y).
    pub heuristic_weights: [f64; 2],
    /// Heuristic footholds.
    pub heuristic_footholds: [[f64; 2]; 4],
    /// Step-length weights (x, y).
    pub step_weights: [f64; 2],
    /// The landing feet, in control order.
    pub landing: Vec<usize>,
    /// One speed penalty per landing foot (Δt OCP), empty otherwise.
    pub speed: Vec<FootSpeedPenalty>,
    /// Parameter layout of the problem.
    pub layout: ParamLayout,
}

impl StepCost {
    fn eval(&self, x: &[f64], p: &[f64], u: &[f64], mut d: Option<&mut ParametricData>) -> f64 {
        let mut v = state_tracking(&self.state_weights, &self.x_ref, x, 1.0, None, d.as_deref_mut());
        for i in 0..4 {
            for a in 0..2 {
                let (w2, e) = (self.heuristic_weights[a].powi(2), p[2 * i + a] - self.heuristic_footholds[i][a]);
                v += 0.5 * w2 * e * e;
                if let Some(d) = d.as_deref_mut() {
                    d.lp[2 * i + a] += w2 * e;
                    d.lpp[(2 * i + a, 2 * i + a)] += w2;
                }
            }
        }
        for (j, uj) in u.iter().enumerate() {
            let w2 = self.step_weights[j % 2].powi(2);
            v += 0.5 * w2 * uj * uj;
            if let Some(d) = d.as_deref_mut() {
                d.l.lu[j] += w2 * uj;
                d.l.luu[(j, j)] += w2;
            }
        }
        if let Some(dti) = self.layout.dt_index() {
            for (l, pen) in self.speed.iter().enumerate() {
                let i = self.landing[l];
                let (sv, g, h) = pen.eval(p[dti], [p[2 * i], p[2 * i + 1]], [u[2 * l], u[2 * l + 1]]);
                v += sv;
                let Some(d) = d.as_deref_mut() else { continue };
                // z = (Δt, c_x, c_y, δ_x, δ_y) → parameter indices (dti, 2i, 2i+1), control (2l, 2l+1)
                let pidx = [dti, 2 * i, 2 * i + 1];
                for (a, &pa) in pidx.iter().enumerate() {
                    d.lp[pa] += g[a];
                    for (b, &pb) in pidx.iter().enumerate() {
                        d.lpp[(pa, pb)] += h[(a, b)];
                    }
                    for b in 0..2 {
                        d.lpu[(pa, 2 * l + b)] += h[(a, 3 + b)];
                    }
                }
                for a in 0..2 {
                    d.l.lu[2 * l + a] += g[3 + a];
                    for b in 0..2 {
                        d.l.luu[(2 * l + a, 2 * l + b)] += h[(3 + a, 3 + b)];
                    }
                }
            }
        }
        v
    }
}

impl ParametricCost for StepCost {
    fn calc(&self, d: &mut ParametricData, x: &[f64], p: &[f64], u: &[f64]) {
        d.cost = self.eval(x, p, u, None);
    }
    fn calc_diff(&self, d: &mut ParametricData, x: &[f64], p: &[f64], u: &[f64]) {
        d.clear_cost_derivatives();
        d.cost = self.eval(x, p, u, Some(d));
    }
}

/// Cost of a time node, control = the new `Δt`: `ℓ = ½‖w_s(x − x*)‖² + ½w_dt²(Δt_new − Δt_ref)²`
/// (bounds on `Δt_new` are control bounds, enforced by the box solvers).
#[derive(Debug, Clone, Default)]
pub struct TimeCost {
    /// State weights.
    pub state_weights: [f64; 12],
    /// Reference state.
    pub x_ref: [f64; 12],
    /// `w_dt`.
    pub dt_weight: f64,
    /// `Δt_ref`.
    pub dt_ref: f64,
}

impl ParametricCost for TimeCost {
    fn calc(&self, d: &mut ParametricData, x: &[f64], _p: &[f64], u: &[f64]) {
        d.cost = state_tracking(&self.state_weights, &self.x_ref, x, 1.0, None, None)
            + 0.5 * self.dt_weight.powi(2) * (u[0] - self.dt_ref).powi(2);
    }
    fn calc_diff(&self, d: &mut ParametricData, x: &[f64], _p: &[f64], u: &[f64]) {
        d.clear_cost_derivatives();
        let w2 = self.dt_weight.powi(2);
        d.cost = state_tracking(&self.state_weights, &self.x_ref, x, 1.0, None, Some(d))
            + 0.5 * w2 * (u[0] - self.dt_ref).powi(2);
        d.l.lu[0] = w2 * (u[0] - self.dt_ref);
        d.l.luu[(0, 0)] = w2;
    }
}

fn base() -> Arc<dyn StateManifold> {
    Arc::new(VectorState::new(12))
}

/// A step node moving the landing feet: `c_i⁺ = c_i + δ_i` for each landing foot `i` (any subset
/// of the four feet, in any gait), `x⁺ = x`, Δt unchanged. Its references change in place through
/// [`ParameterUpdateNode::update_cost`] (the landing feet are fixed at construction).
pub fn step_node(cost: StepCost) -> Result<ParameterUpdateNode, OcpError> {
    let (layout, landing, n_speed) = (cost.layout, &cost.landing, cost.speed.len());
    if !layout.feet {
        return Err(OcpError::InvalidArgument("a step node needs the footholds among the parameters".into()));
    }
    if landing.is_empty() || landing.iter().any(|&i| i >= 4) {
        return Err(OcpError::InvalidArgument(format!("invalid landing feet {landing:?}")));
    }
    if n_speed != 0 && n_speed != landing.len() {
        return Err(OcpError::InvalidArgument("one speed penalty per landing foot is needed".into()));
    }
    let mut s = DMatrix::zeros(layout.np(), 2 * landing.len());
    for (l, &i) in landing.iter().enumerate() {
        s[(2 * i, 2 * l)] = 1.0;
        s[(2 * i + 1, 2 * l + 1)] = 1.0;
    }
    Ok(ParameterUpdateNode::new(base(), layout.np(), ParameterUpdate::Additive(s))?.with_cost(Arc::new(cost)))
}

/// A time node assigning the integration time of the following phase, `Δt⁺ = u ∈ [dt_min, dt_max]`;
/// its reference changes in place through [`ParameterUpdateNode::update_cost`].
pub fn time_node(
    layout: ParamLayout,
    cost: TimeCost,
    dt_min: f64,
    dt_max: f64,
) -> Result<ParameterUpdateNode, OcpError> {
    let Some(dti) = layout.dt_index() else {
        return Err(OcpError::InvalidArgument("a time node needs Δt among the parameters".into()));
    };
    if !(dt_min > 0.0 && dt_min.is_finite()) {
        return Err(OcpError::InvalidArgument(format!("dt_min must be finite and positive, got {dt_min}")));
    }
    let bounds = ControlBounds::new(DVector::from_element(1, dt_min), DVector::from_element(1, dt_max))?;
    ParameterUpdateNode::new(base(), layout.np(), ParameterUpdate::Assign(vec![dti]))?
        .with_cost(Arc::new(cost))
        .with_bounds(bounds)
}
