//! Test models shared by the ocp_core integration tests.
#![allow(dead_code)]

use ocp_core::*;
use std::sync::Arc;

/// A nonlinear model on ℝ²: `x⁺ = (x₀ + dt·sin(x₁) + dt·u₀, x₁ + dt·x₀·u₁)`,
/// `ℓ = ½‖x‖² + x₀²x₁ + ½‖u‖² + x₁u₀`. `bug` scales one Fx entry to plant a wrong derivative.
pub struct Pendulumish {
    pub state: Arc<dyn StateManifold>,
    pub dt: f64,
    pub bug: f64,
    pub bounds: Option<ControlBounds>,
}

impl Pendulumish {
    pub fn new() -> Self {
        Self { state: Arc::new(VectorState::new(2)), dt: 0.1, bug: 1.0, bounds: None }
    }
}

impl ActionModel for Pendulumish {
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
        "pendulumish"
    }
    fn create_data(&self) -> ActionData {
        ActionData::for_model(self)
    }
    fn calc(&self, d: &mut ActionData, x: &[f64], u: &[f64]) {
        d.xnext[0] = x[0] + self.dt * x[1].sin() + self.dt * u[0];
        d.xnext[1] = x[1] + self.dt * x[0] * u[1];
        d.cost =
            0.5 * (x[0] * x[0] + x[1] * x[1]) + x[0] * x[0] * x[1] + 0.5 * (u[0] * u[0] + u[1] * u[1]) + x[1] * u[0];
    }
    fn calc_diff(&self, d: &mut ActionData, x: &[f64], u: &[f64]) {
        let dt = self.dt;
        d.fx[(0, 0)] = 1.0;
        d.fx[(0, 1)] = dt * x[1].cos() * self.bug;
        d.fx[(1, 0)] = dt * u[1];
        d.fx[(1, 1)] = 1.0;
        d.fu[(0, 0)] = dt;
        d.fu[(1, 1)] = dt * x[0];
        d.l.lx[0] = x[0] + 2.0 * x[0] * x[1];
        d.l.lx[1] = x[1] + x[0] * x[0] + u[0];
        d.l.lu[0] = u[0] + x[1];
        d.l.lu[1] = u[1];
        d.l.lxx[(0, 0)] = 1.0 + 2.0 * x[1];
        d.l.lxx[(0, 1)] = 2.0 * x[0];
        d.l.lxx[(1, 0)] = 2.0 * x[0];
        d.l.lxx[(1, 1)] = 1.0;
        d.l.lxu[(1, 0)] = 1.0;
        d.l.luu.fill_with_identity();
    }
}

/// A parametric model: `x ∈ ℝ²`, `p ∈ ℝ²`, `u ∈ ℝ¹`:
/// `x⁺ = (x₀ + dt·p₀·x₁, x₁ + dt·(u₀ − p₁·x₀²))`,
/// `ℓ = ½‖x − p‖² + ½u₀² + p₀·p₁·u₀ + x₀·p₁²`.
pub struct ParamToy {
    pub state: Arc<dyn StateManifold>,
    pub dt: f64,
}

impl ParamToy {
    pub fn new() -> Self {
        Self { state: Arc::new(VectorState::new(2)), dt: 0.1 }
    }
}

impl ParametricActionModel for ParamToy {
    fn state(&self) -> &Arc<dyn StateManifold> {
        &self.state
    }
    fn np(&self) -> usize {
        2
    }
    fn nu(&self) -> usize {
        1
    }
    fn name(&self) -> &str {
        "parametric toy"
    }
    fn create_data(&self) -> ParametricData {
        ParametricData::for_model(self)
    }
    fn calc(&self, d: &mut ParametricData, x: &[f64], p: &[f64], u: &[f64]) {
        d.xnext[0] = x[0] + self.dt * p[0] * x[1];
        d.xnext[1] = x[1] + self.dt * (u[0] - p[1] * x[0] * x[0]);
        d.cost = 0.5 * ((x[0] - p[0]).powi(2) + (x[1] - p[1]).powi(2))
            + 0.5 * u[0] * u[0]
            + p[0] * p[1] * u[0]
            + x[0] * p[1] * p[1];
    }
    fn calc_diff(&self, d: &mut ParametricData, x: &[f64], p: &[f64], u: &[f64]) {
        let dt = self.dt;
        d.fx[(0, 0)] = 1.0;
        d.fx[(0, 1)] = dt * p[0];
        d.fx[(1, 0)] = -2.0 * dt * p[1] * x[0];
        d.fx[(1, 1)] = 1.0;
        d.fp[(0, 0)] = dt * x[1];
        d.fp[(1, 1)] = -dt * x[0] * x[0];
        d.fu[(1, 0)] = dt;
        d.l.lx[0] = x[0] - p[0] + p[1] * p[1];
        d.l.lx[1] = x[1] - p[1];
        d.lp[0] = -(x[0] - p[0]) + p[1] * u[0];
        d.lp[1] = -(x[1] - p[1]) + p[0] * u[0] + 2.0 * x[0] * p[1];
        d.l.lu[0] = u[0] + p[0] * p[1];
        d.l.lxx.fill_with_identity();
        d.lxp[(0, 0)] = -1.0;
        d.lxp[(0, 1)] = 2.0 * p[1];
        d.lxp[(1, 1)] = -1.0;
        d.lpp[(0, 0)] = 1.0;
        d.lpp[(0, 1)] = u[0];
        d.lpp[(1, 0)] = u[0];
        d.lpp[(1, 1)] = 1.0 + 2.0 * x[0];
        d.lpu[(0, 0)] = p[1];
        d.lpu[(1, 0)] = p[0];
        d.l.luu[(0, 0)] = 1.0;
    }
}

/// Cost of an update node: `ℓ = ½w‖u‖² + x₀·u₀ + ½(p₀ + u₀)²` (for nu ≥ 1).
pub struct UpdateCost {
    pub w: f64,
}

impl ParametricCost for UpdateCost {
    fn calc(&self, d: &mut ParametricData, x: &[f64], p: &[f64], u: &[f64]) {
        d.cost = 0.5 * self.w * u.iter().map(|a| a * a).sum::<f64>() + x[0] * u[0] + 0.5 * (p[0] + u[0]).powi(2);
    }
    fn calc_diff(&self, d: &mut ParametricData, x: &[f64], p: &[f64], u: &[f64]) {
        d.l.lx.fill(0.0);
        d.l.lx[0] = u[0];
        d.lp.fill(0.0);
        d.lp[0] = p[0] + u[0];
        for j in 0..u.len() {
            d.l.lu[j] = self.w * u[j];
        }
        d.l.lu[0] += x[0] + p[0] + u[0];
        d.l.lxx.fill(0.0);
        d.lxp.fill(0.0);
        d.lpp.fill(0.0);
        d.lpp[(0, 0)] = 1.0;
        d.l.lxu.fill(0.0);
        d.l.lxu[(0, 0)] = 1.0;
        d.lpu.fill(0.0);
        d.lpu[(0, 0)] = 1.0;
        d.l.luu.fill_with_identity();
        d.l.luu *= self.w;
        d.l.luu[(0, 0)] += 1.0;
    }
}

pub fn rng(seed: u64) -> rand_chacha::ChaCha8Rng {
    use rand::SeedableRng;
    rand_chacha::ChaCha8Rng::seed_from_u64(seed)
}

pub fn random_vec(r: &mut impl rand::Rng, n: usize) -> Vec<f64> {
    (0..n).map(|_| r.random_range(-1.0..1.0)).collect()
}
