//! Helpers shared by the integration tests.
#![allow(dead_code)]

use nalgebra::{DMatrix, DVector};
use ocp_core::{check_action_model, check_terminal_model, ActionData, ActionModel, CheckOptions, StateManifold};
use ocp_models::{Cost, CostData};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::sync::Arc;

/// Number of random points per check.
pub const POINTS: usize = 20;

pub fn rng(seed: u64) -> ChaCha8Rng {
    ChaCha8Rng::seed_from_u64(seed)
}

pub fn random_vec(rng: &mut ChaCha8Rng, n: usize, scale: f64) -> DVector<f64> {
    DVector::from_fn(n, |_, _| scale * rng.random_range(-1.0..1.0))
}

pub fn random_mat(rng: &mut ChaCha8Rng, r: usize, c: usize) -> DMatrix<f64> {
    DMatrix::from_fn(r, c, |_, _| rng.random_range(-1.0..1.0))
}

/// Checks a model's running derivatives at `POINTS` random points (state from the manifold,
/// scaled by `x_scale`; controls uniform in `[−u_scale, u_scale]`).
pub fn check_running(model: &dyn ActionModel, seed: u64, x_scale: f64, u_scale: f64, opts: &CheckOptions) {
    let mut r = rng(seed);
    for _ in 0..POINTS {
        let x = model.state().random(&mut r) * x_scale;
        let u = random_vec(&mut r, model.nu(), u_scale);
        check_action_model(model, x.as_slice(), u.as_slice(), opts).unwrap().assert_passed();
    }
}

/// Checks a model's terminal derivatives at `POINTS` random points.
pub fn check_terminal(model: &dyn ActionModel, seed: u64, x_scale: f64, opts: &CheckOptions) {
    let mut r = rng(seed);
    for _ in 0..POINTS {
        let x = model.state().random(&mut r) * x_scale;
        check_terminal_model(model, x.as_slice(), opts).unwrap().assert_passed();
    }
}

/// Both checks with the default options (Hessians included).
pub fn check_model(model: &dyn ActionModel, seed: u64) {
    check_running(model, seed, 1.0, 1.0, &CheckOptions::default());
    check_terminal(model, seed + 1, 1.0, &CheckOptions::default());
}

/// A cost-only action model around a [`Cost`]: `x⁺ = x`, `ℓ = cost(x, u)` (so the derivative
/// checker can test costs, residuals and activations).
pub struct CostModel {
    pub cost: Arc<dyn Cost>,
}

impl ActionModel for CostModel {
    fn state(&self) -> &Arc<dyn StateManifold> {
        self.cost.state()
    }
    fn nu(&self) -> usize {
        self.cost.nu()
    }
    fn name(&self) -> &str {
        "cost-only model"
    }
    fn create_data(&self) -> ActionData {
        let mut d = ActionData::for_model(self).with_workspace(self.cost.create_data());
        d.fx.fill_with_identity();
        d
    }
    fn calc(&self, data: &mut ActionData, x: &[f64], u: &[f64]) {
        data.xnext.as_mut_slice().copy_from_slice(x);
        data.cost = self.cost.calc(ocp_core::workspace::<CostData>(&mut data.workspace), x, u);
    }
    fn calc_diff(&self, data: &mut ActionData, x: &[f64], u: &[f64]) {
        data.l.set_zero();
        self.cost.calc_diff(ocp_core::workspace::<CostData>(&mut data.workspace), x, u, 1.0, &mut data.l);
    }
}

/// Runs `calc` then `calc_diff` on a fresh data and returns it.
pub fn eval(model: &dyn ActionModel, x: &[f64], u: &[f64]) -> ActionData {
    let mut d = model.create_data();
    model.calc(&mut d, x, u);
    model.calc_diff(&mut d, x, u);
    d
}

/// Max absolute entry difference.
pub fn max_diff(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter().zip(b).fold(0.0, |m, (x, y)| m.max((x - y).abs()))
}
