//! A tiny model used by the documentation examples (hidden from the docs).

use crate::action::{ActionData, ActionModel};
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
        d.lx[0] = x[0];
        d.lx[1] = x[1];
        d.lu[0] = u[0];
        d.lxx.fill_with_identity();
        d.luu[(0, 0)] = 1.0;
    }
}
