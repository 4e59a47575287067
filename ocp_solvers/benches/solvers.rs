//! Solver benchmarks: one FDDP iteration on random LQRs (nx = nu = 12, T = 16 and 32), the
//! unicycle (T = 100) and box-FDDP on the bound-active LQR. Single thread.
//!
//! `cargo bench -p ocp_solvers --bench solvers -- --noplot`

use criterion::{criterion_group, criterion_main, Criterion};
use ocp_core::{ActionModel, ControlBounds, DVector, ShootingProblem};
use ocp_models::{LqrModel, Unicycle};
use ocp_solvers::{DdpSolver, SolveArgs, Solver};
use std::hint::black_box;
use std::sync::Arc;

fn lqr(t: usize, bounds: Option<f64>) -> ShootingProblem {
    let mut m = LqrModel::random(12, 12, 42);
    if let Some(l) = bounds {
        m = m.with_bounds(ControlBounds::symmetric(12, l).unwrap()).unwrap();
    }
    let m: Arc<dyn ActionModel> = Arc::new(m);
    let x0 = DVector::from_fn(12, |i, _| ((i * 7) % 5) as f64 - 2.0);
    ShootingProblem::new(x0, vec![m.clone(); t], m).unwrap()
}

fn one_iteration(c: &mut Criterion, name: &str, mut s: DdpSolver) {
    let us0 = s.problem().zero_controls();
    let xs0 = vec![s.problem().x0().clone(); s.problem().horizon() + 1];
    s.solve(SolveArgs::from_guess(&xs0, &us0).max_iter(1)).unwrap();
    c.bench_function(name, |b| b.iter(|| black_box(s.solve(SolveArgs::from_guess(&xs0, &us0).max_iter(1)).unwrap())));
}

fn benches(c: &mut Criterion) {
    one_iteration(c, "fddp_iteration/lqr12_T16", DdpSolver::fddp(lqr(16, None)));
    one_iteration(c, "fddp_iteration/lqr12_T32", DdpSolver::fddp(lqr(32, None)));
    one_iteration(c, "ddp_iteration/lqr12_T16", DdpSolver::ddp(lqr(16, None)));
    let uni: Arc<dyn ActionModel> = Arc::new(Unicycle::new());
    let pb = ShootingProblem::new(DVector::from_vec(vec![-1.0, -1.0, 1.0]), vec![uni.clone(); 100], uni).unwrap();
    one_iteration(c, "fddp_iteration/unicycle_T100", DdpSolver::fddp(pb));
    one_iteration(c, "box_fddp_iteration/lqr12_T16_boxed", DdpSolver::box_fddp(lqr(16, Some(0.05))));

    let mut s = DdpSolver::box_fddp(lqr(16, Some(0.05)));
    let mut pb = lqr(16, Some(0.05));
    let us0 = pb.zero_controls();
    let xs0 = pb.rollout_vec(&us0).unwrap();
    s.solve(SolveArgs::from_guess(&xs0, &us0).max_iter(100).feasible()).unwrap();
    c.bench_function("box_fddp_solve/lqr12_T16_boxed_feasible_start", |b| {
        b.iter(|| black_box(s.solve(SolveArgs::from_guess(&xs0, &us0).max_iter(100).feasible()).unwrap()))
    });
    let uni: Arc<dyn ActionModel> = Arc::new(Unicycle::new());
    let pb = ShootingProblem::new(DVector::from_vec(vec![-1.0, -1.0, 1.0]), vec![uni.clone(); 100], uni).unwrap();
    let mut s = DdpSolver::fddp(pb);
    c.bench_function("fddp_solve/unicycle_T100", |b| {
        b.iter(|| black_box(s.solve(SolveArgs::cold().max_iter(100)).unwrap()))
    });
}

criterion_group! {
    name = solvers;
    config = Criterion::default().sample_size(50).warm_up_time(std::time::Duration::from_millis(500)).measurement_time(std::time::Duration::from_secs(2));
    targets = benches
}
criterion_main!(solvers);
