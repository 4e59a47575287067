//! A damped, torque-actuated pendulum.

use super::{DifferentialActionModel, DifferentialData};
use crate::cost_sum::{StageCosts, StageCostsData};
use crate::util::{check_bounds, check_non_negative, check_positive};
use ocp_core::{workspace, ControlBounds, DVector, Location, Result, StateManifold, VectorState};
use std::f64::consts::PI;
use std::sync::Arc;

/// Physical parameters of a [`Pendulum`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PendulumParams {
    /// Point mass `m` (kg), `> 0`.
    pub mass: f64,
    /// Length `l` (m), `> 0`.
    pub length: f64,
    /// Gravity `g` (m/s²), `≥ 0`.
    pub gravity: f64,
    /// Viscous damping `b` (1/s), `≥ 0`.
    pub damping: f64,
}

impl Default for PendulumParams {
    /// `m = 1`, `l = 1`, `g = 9.81`, `b = 0.1`.
    fn default() -> Self {
        Self { mass: 1.0, length: 1.0, gravity: 9.81, damping: 0.1 }
    }
}

/// Pendulum `x = (θ, θ̇)` (θ = 0 hanging down), torque `u`:
///
/// ```text
/// θ̈ = −(g/l) sin θ − b θ̇ + u / (m l²)
/// ∂θ̈/∂x = [−(g/l) cos θ, −b],   ∂θ̈/∂u = 1 / (m l²)
/// ```
///
/// Default costs ([`Pendulum::new`]) for a swing-up to `x_ref = (π, 0)`: cost rate
/// `ℓ = ½[(θ − π)² + 0.1 θ̇²] + ½·0.01 u²`, terminal `ℓ_T = ½[100 (θ − π)² + 10 θ̇²]`.
pub struct Pendulum {
    params: PendulumParams,
    costs: StageCosts,
    bounds: Option<ControlBounds>,
}

const LOCATION: Location = Location::Item("the pendulum");

impl Pendulum {
    /// A pendulum with the default swing-up costs.
    pub fn new(params: PendulumParams) -> Result<Self> {
        let state: Arc<dyn StateManifold> = Arc::new(VectorState::new(2));
        let costs = StageCosts::tracking(
            state,
            DVector::from_vec(vec![PI, 0.0]),
            DVector::from_vec(vec![1.0, 0.1]),
            DVector::from_vec(vec![0.01]),
            DVector::from_vec(vec![100.0, 10.0]),
        )?;
        Self::with_costs(params, costs)
    }
    /// A pendulum with arbitrary stage costs (on `ℝ²`, one control).
    pub fn with_costs(params: PendulumParams, costs: StageCosts) -> Result<Self> {
        check_positive("mass", &LOCATION, params.mass)?;
        check_positive("length", &LOCATION, params.length)?;
        check_non_negative("gravity", &LOCATION, params.gravity)?;
        check_non_negative("damping", &LOCATION, params.damping)?;
        costs.check_sizes(&LOCATION, 2, 1)?;
        Ok(Self { params, costs, bounds: None })
    }
    /// Adds torque bounds (one entry).
    pub fn with_bounds(mut self, bounds: ControlBounds) -> Result<Self> {
        check_bounds(&bounds, &LOCATION, 1)?;
        self.bounds = Some(bounds);
        Ok(self)
    }
    /// The parameters.
    pub fn params(&self) -> &PendulumParams {
        &self.params
    }
}

impl DifferentialActionModel for Pendulum {
    fn nq(&self) -> usize {
        1
    }
    fn nv(&self) -> usize {
        1
    }
    fn nu(&self) -> usize {
        1
    }
    fn name(&self) -> &str {
        "pendulum"
    }
    fn control_bounds(&self) -> Option<&ControlBounds> {
        self.bounds.as_ref()
    }
    fn create_data(&self) -> DifferentialData {
        let p = &self.params;
        let mut d = DifferentialData::new(1, 1).with_workspace(self.costs.create_data());
        d.ax[(0, 1)] = -p.damping;
        d.au[(0, 0)] = 1.0 / (p.mass * p.length * p.length);
        d
    }
    fn calc(&self, data: &mut DifferentialData, x: &[f64], u: &[f64]) {
        let p = &self.params;
        data.a[0] = -(p.gravity / p.length) * x[0].sin() - p.damping * x[1] + u[0] / (p.mass * p.length * p.length);
        data.cost = self.costs.calc(workspace::<StageCostsData>(&mut data.workspace), x, u);
    }
    fn calc_diff(&self, data: &mut DifferentialData, x: &[f64], u: &[f64]) {
        data.ax[(0, 0)] = -(self.params.gravity / self.params.length) * x[0].cos();
        self.costs.calc_diff_owned(workspace::<StageCostsData>(&mut data.workspace), x, u, 1.0, &mut data.l);
    }
    fn calc_terminal(&self, data: &mut DifferentialData, x: &[f64]) {
        data.cost = self.costs.calc_terminal(workspace::<StageCostsData>(&mut data.workspace), x);
    }
    fn calc_diff_terminal(&self, data: &mut DifferentialData, x: &[f64]) {
        self.costs.calc_diff_terminal(workspace::<StageCostsData>(&mut data.workspace), x, &mut data.l);
    }
}
