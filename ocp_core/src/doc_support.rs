//! A tiny model used by the documentation examples (hidden from the docs).

use crate::action::{ActionData, ActionModel};
use crate::parametric::{ParametricActionModel, ParametricData};
use crate::state::{StateManifold, VectorState};
use std::sync::Arc;

/// Damped point: `x⁺ = [x₀ + dt·x₁, x₁ + dt·(u₀ − 0.1·x₁)]`, `ℓ = ½(‖x‖² + u₀²)`.
#[derive(Debug)]
pub struct ExampleModel {
    state: Arc<dyn StateManifold>,
    dt: f64,
}

impl Default for ExampleModel {
    fn default() -> Self {
        Self { state: Arc::new(VectorState::new(2)), dt: 0.1 }
    }
}

impl ActionModel for ExampleModel {
    fn state(&self) -> &Arc<dyn StateManifold> {
        &self.state
    }
    fn nu(&self) -> usize {
        1
    }
    fn name(&self) -> &str {
        "example damped point"
    }
    fn create_data(&self) -> ActionData {
        ActionData::for_model(self)
    }
    fn calc(&self, d: &mut ActionData, x: &[f64], u: &[f64]) {
        d.xnext[0] = x[0] + self.dt * x[1];
        d.xnext[1] = x[1] + self.dt * (u[0] - 0.1 * x[1]);
        d.cost = 0.5 * (x[0] * x[0] + x[1] * x[1] + u[0] * u[0]);
    }
    fn calc_diff(&self, d: &mut ActionData, x: &[f64], u: &[f64]) {
        d.fx[(0, 0)] = 1.0;
        d.fx[(0, 1)] = self.dt;
        d.fx[(1, 1)] = 1.0 - 0.1 * self.dt;
        d.fu[(1, 0)] = self.dt;
        d.l.lx[0] = x[0];
        d.l.lx[1] = x[1];
        d.l.lu[0] = u[0];
        d.l.lxx.fill_with_identity();
        d.l.luu[(0, 0)] = 1.0;
    }
}

/// Damped point with a gain parameter `p`: `x⁺ = [x₀ + dt·x₁, x₁ + dt·(p·u₀ − 0.1·x₁)]`,
/// `ℓ = ½(‖x‖² + u₀²) + ½(p − 1)² + 0.1·p·x₀·u₀` (every cross term non-zero).
#[derive(Debug)]
pub struct ExampleParametricModel {
    state: Arc<dyn StateManifold>,
    dt: f64,
}

impl Default for ExampleParametricModel {
    fn default() -> Self {
        Self { state: Arc::new(VectorState::new(2)), dt: 0.1 }
    }
}

impl ParametricActionModel for ExampleParametricModel {
    fn state(&self) -> &Arc<dyn StateManifold> {
        &self.state
    }
    fn np(&self) -> usize {
        1
    }
    fn nu(&self) -> usize {
        1
    }
    fn name(&self) -> &str {
        "example damped point with a gain parameter"
    }
    fn create_data(&self) -> ParametricData {
        ParametricData::for_model(self)
    }
    fn calc(&self, d: &mut ParametricData, x: &[f64], p: &[f64], u: &[f64]) {
        d.xnext[0] = x[0] + self.dt * x[1];
        d.xnext[1] = x[1] + self.dt * (p[0] * u[0] - 0.1 * x[1]);
        d.cost =
            0.5 * (x[0] * x[0] + x[1] * x[1] + u[0] * u[0]) + 0.5 * (p[0] - 1.0).powi(2) + 0.1 * p[0] * x[0] * u[0];
    }
    fn calc_diff(&self, d: &mut ParametricData, x: &[f64], p: &[f64], u: &[f64]) {
        let (p, u0) = (p[0], u[0]);
        d.fx[(0, 0)] = 1.0;
        d.fx[(0, 1)] = self.dt;
        d.fx[(1, 1)] = 1.0 - 0.1 * self.dt;
        d.fp[(1, 0)] = self.dt * u0;
        d.fu[(1, 0)] = self.dt * p;
        d.l.lx[0] = x[0] + 0.1 * p * u0;
        d.l.lx[1] = x[1];
        d.lp[0] = p - 1.0 + 0.1 * x[0] * u0;
        d.l.lu[0] = u0 + 0.1 * p * x[0];
        d.l.lxx.fill_with_identity();
        d.lxp[(0, 0)] = 0.1 * u0;
        d.l.lxu[(0, 0)] = 0.1 * p;
        d.lpp[(0, 0)] = 1.0;
        d.lpu[(0, 0)] = 0.1 * x[0];
        d.l.luu[(0, 0)] = 1.0;
    }
}
