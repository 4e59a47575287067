//! Times one FDDP iteration on the random LQR (nx = nu = 12, T = 16) with plain wall-clock
//! batches (min and median of 50 batches); also a convenient target for `perf`/callgrind.
//!
//! `cargo run --release -p ocp_solvers --example lqr_iteration [iterations-per-batch]`

use ocp_core::{ActionModel, DVector, ShootingProblem};
use ocp_models::LqrModel;
use ocp_solvers::{DdpSolver, SolveArgs, Solver};
use std::sync::Arc;
use std::time::Instant;

fn main() {
    let n: usize = std::env::args().nth(1).and_then(|a| a.parse().ok()).unwrap_or(200);
    let m: Arc<dyn ActionModel> = Arc::new(LqrModel::random(12, 12, 42));
    let x0 = DVector::from_fn(12, |i, _| ((i * 7) % 5) as f64 - 2.0);
    let pb = ShootingProblem::new(x0, vec![m.clone(); 16], m).unwrap();
    let mut s = DdpSolver::fddp(pb);
    let us0 = s.problem().zero_controls();
    let xs0 = vec![s.problem().x0().clone(); 17];
    let mut batches = Vec::with_capacity(50);
    for _ in 0..50 {
        let t = Instant::now();
        for _ in 0..n {
            std::hint::black_box(s.solve(SolveArgs::from_guess(&xs0, &us0).max_iter(1)).unwrap());
        }
        batches.push(t.elapsed().as_secs_f64() * 1e6 / n as f64);
    }
    batches.sort_by(f64::total_cmp);
    println!("FDDP iteration, LQR nx=nu=12 T=16: min {:.2} µs, median {:.2} µs", batches[0], batches[25]);
    // the model share: problem.calc + calc_diff at the same point
    let xs = s.xs().to_vec();
    let us = s.us().to_vec();
    let pb = s.problem_mut();
    let mut model = Vec::with_capacity(50);
    for _ in 0..50 {
        let t = Instant::now();
        for _ in 0..n {
            std::hint::black_box(pb.calc(&xs, &us).unwrap());
            pb.calc_diff(&xs, &us).unwrap();
        }
        model.push(t.elapsed().as_secs_f64() * 1e6 / n as f64);
    }
    model.sort_by(f64::total_cmp);
    println!("  of which one problem calc + calc_diff: min {:.2} µs, median {:.2} µs", model[0], model[25]);
}
