//! Crocoddyl's unicycle.

use crate::cost_sum::{StageCosts, StageCostsData};
use crate::util::{check_bounds, check_positive};
use ocp_core::{
    workspace, ActionData, ActionModel, ControlBounds, DVector, Location, Result, StateManifold, VectorState,
};
use std::sync::Arc;

/// A unicycle on the plane, `x = (px, py, θ)`, `u = (v, ω)` (forward and angular velocity),
/// explicit Euler over a step `dt`:
///
/// ```text
/// x⁺ = (px + v cosθ dt,  py + v sinθ dt,  θ + ω dt)
/// ```
///
/// with `Fx = [[1, 0, −v sinθ dt], [0, 1, v cosθ dt], [0, 0, 1]]`, `Fu = [[cosθ dt, 0],
/// [sinθ dt, 0], [0, dt]]`.
///
/// Costs are [`StageCosts`]. The default ([`Unicycle::new`]) is Crocoddyl's: cost weights
/// `[10, 1]` on the residual `r = (10·x, 1·u)`, i.e.
/// `ℓ(x, u) = ½‖r‖² = ½·10²‖x‖² + ½·1²‖u‖² = 50‖x‖² + ½‖u‖²` (not multiplied by `dt`), and the
/// terminal cost `ℓ_T(x) = 50‖x‖²` (state cost only), `dt = 0.1`. Any other cost sums on
/// `ℝ³` with two controls can be given with [`Unicycle::with_costs`].
pub struct Unicycle {
    state: Arc<dyn StateManifold>,
    dt: f64,
    costs: StageCosts,
    bounds: Option<ControlBounds>,
}

const LOCATION: Location = Location::Item("the unicycle");

impl Unicycle {
    /// Crocoddyl's default step `dt = 0.1`.
    pub const DEFAULT_DT: f64 = 0.1;
    /// Crocoddyl's default cost weights `[state, control]`.
    pub const DEFAULT_COST_WEIGHTS: [f64; 2] = [10.0, 1.0];

    /// Crocoddyl's unicycle: `dt = 0.1`, `ℓ = ½·10²‖x‖² + ½·1²‖u‖²`, `ℓ_T = ½·10²‖x‖²`.
    pub fn new() -> Self {
        Self::with_weights(Self::DEFAULT_DT, Self::DEFAULT_COST_WEIGHTS).expect("default unicycle parameters are valid")
    }

    /// Step `dt > 0` and cost weights `[w_x, w_u]`: `ℓ = ½ w_x²‖x‖² + ½ w_u²‖u‖²`,
    /// `ℓ_T = ½ w_x²‖x‖²`.
    pub fn with_weights(dt: f64, weights: [f64; 2]) -> Result<Self> {
        let state: Arc<dyn StateManifold> = Arc::new(VectorState::new(3));
        let (wx, wu) = (weights[0] * weights[0], weights[1] * weights[1]);
        let costs = StageCosts::tracking(
            state.clone(),
            DVector::zeros(3),
            DVector::from_element(3, wx),
            DVector::from_element(2, wu),
            DVector::from_element(3, wx),
        )?;
        Self::with_costs(dt, costs)
    }

    /// Step `dt > 0` and arbitrary stage costs (on `ℝ³`, two controls).
    pub fn with_costs(dt: f64, costs: StageCosts) -> Result<Self> {
        check_positive("dt", &LOCATION, dt)?;
        let state: Arc<dyn StateManifold> = Arc::new(VectorState::new(3));
        costs.check_sizes(&LOCATION, 3, 2)?;
        Ok(Self { state, dt, costs, bounds: None })
    }

    /// Adds control bounds (two entries).
    pub fn with_bounds(mut self, bounds: ControlBounds) -> Result<Self> {
        check_bounds(&bounds, &LOCATION, 2)?;
        self.bounds = Some(bounds);
        Ok(self)
    }

    /// The time step.
    pub fn dt(&self) -> f64 {
        self.dt
    }
    /// The costs.
    pub fn costs(&self) -> &StageCosts {
        &self.costs
    }
}

impl Default for Unicycle {
    fn default() -> Self {
        Self::new()
    }
}

impl ActionModel for Unicycle {
    fn state(&self) -> &Arc<dyn StateManifold> {
        &self.state
    }
    fn nu(&self) -> usize {
        2
    }
    fn control_bounds(&self) -> Option<&ControlBounds> {
        self.bounds.as_ref()
    }
    fn name(&self) -> &str {
        "unicycle"
    }
    /// Allocates the data; writes the constant entries of `Fx` (identity part) and `Fu[2,1] = dt`.
    fn create_data(&self) -> ActionData {
        let mut d = ActionData::for_model(self).with_workspace(self.costs.create_data());
        d.fx.fill_with_identity();
        d.fu[(2, 1)] = self.dt;
        d
    }
    fn calc(&self, data: &mut ActionData, x: &[f64], u: &[f64]) {
        let (s, c) = x[2].sin_cos();
        data.xnext[0] = x[0] + c * u[0] * self.dt;
        data.xnext[1] = x[1] + s * u[0] * self.dt;
        data.xnext[2] = x[2] + u[1] * self.dt;
        data.cost = self.costs.calc(workspace::<StageCostsData>(&mut data.workspace), x, u);
    }
    fn calc_diff(&self, data: &mut ActionData, x: &[f64], u: &[f64]) {
        let (s, c) = x[2].sin_cos();
        data.fx[(0, 2)] = -s * u[0] * self.dt;
        data.fx[(1, 2)] = c * u[0] * self.dt;
        data.fu[(0, 0)] = c * self.dt;
        data.fu[(1, 0)] = s * self.dt;
        self.costs.calc_diff_owned(workspace::<StageCostsData>(&mut data.workspace), x, u, 1.0, &mut data.l);
    }
    /// `ℓ_T(x)`, `x⁺ = x`.
    fn calc_terminal(&self, data: &mut ActionData, x: &[f64]) {
        data.xnext.as_mut_slice().copy_from_slice(x);
        data.cost = self.costs.calc_terminal(workspace::<StageCostsData>(&mut data.workspace), x);
    }
    fn calc_diff_terminal(&self, data: &mut ActionData, x: &[f64]) {
        self.costs.calc_diff_terminal(workspace::<StageCostsData>(&mut data.workspace), x, &mut data.l);
    }
}
