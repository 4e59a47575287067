//! Problem builders shared by the solver tests.
#![allow(dead_code)]

pub mod reference_qp;

use ocp_core::*;
use ocp_models::LqrModel;
use rand::{Rng, SeedableRng};
use std::sync::Arc;

pub fn rng(seed: u64) -> rand_chacha::ChaCha8Rng {
    rand_chacha::ChaCha8Rng::seed_from_u64(seed)
}

pub fn random_dvec(r: &mut impl Rng, n: usize, scale: f64) -> DVector<f64> {
    DVector::from_fn(n, |_, _| scale * r.random_range(-1.0..1.0))
}

/// A random LQR problem with `t` nodes of the same model.
pub fn lqr_problem(nx: usize, nu: usize, t: usize, seed: u64) -> ShootingProblem {
    let m: Arc<dyn ActionModel> = Arc::new(LqrModel::random(nx, nu, seed));
    let x0 = random_dvec(&mut rng(seed + 1), nx, 1.0);
    ShootingProblem::new(x0, vec![m.clone(); t], m).unwrap()
}

/// A random LQR with bounds `|u| ≤ limit` on every node.
pub fn boxed_lqr_problem(nx: usize, nu: usize, t: usize, seed: u64, limit: f64) -> ShootingProblem {
    let m: Arc<dyn ActionModel> =
        Arc::new(LqrModel::random(nx, nu, seed).with_bounds(ControlBounds::symmetric(nu, limit).unwrap()).unwrap());
    let x0 = random_dvec(&mut rng(seed + 1), nx, 3.0);
    ShootingProblem::new(x0, vec![m.clone(); t], m).unwrap()
}

/// Random infeasible initial guess.
pub fn random_guess(pb: &ShootingProblem, seed: u64) -> (Vec<DVector<f64>>, Vec<DVector<f64>>) {
    let mut r = rng(seed);
    let xs = (0..=pb.horizon()).map(|_| random_dvec(&mut r, pb.nx(), 1.0)).collect();
    let us = (0..pb.horizon()).map(|k| random_dvec(&mut r, pb.nu(k), 1.0)).collect();
    (xs, us)
}

/// Gradient of the total (single-shooting) cost with respect to every control, by the adjoint
/// recursion on the datas at a feasible trajectory: `λ_T = Lx_T`, `λ_t = Lx_t + Fxᵀλ_{t+1}`,
/// `g_t = Lu_t + Fuᵀλ_{t+1}`.
pub fn control_gradient(pb: &mut ShootingProblem, xs: &[DVector<f64>], us: &[DVector<f64>]) -> Vec<DVector<f64>> {
    pb.calc(xs, us).unwrap();
    pb.calc_diff(xs, us).unwrap();
    let t_end = pb.horizon();
    let mut lam = pb.terminal_data().l.lx.clone();
    let mut g = vec![DVector::zeros(0); t_end];
    for t in (0..t_end).rev() {
        let d = pb.running_data(t);
        g[t] = &d.l.lu + d.fu.transpose() * &lam;
        lam = &d.l.lx + d.fx.transpose() * &lam;
    }
    g
}

pub fn max_abs_diff(a: &[DVector<f64>], b: &[DVector<f64>]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y).amax()).fold(0.0, f64::max)
}
