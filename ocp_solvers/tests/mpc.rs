//! MPC use: warm start from the shifted solution, node changes resize only what changed,
//! parallel derivatives give identical iterates, the unicycle reaches its goal.
mod common;
use common::*;
use ocp_core::*;
use ocp_models::{LqrModel, Unicycle};
use ocp_solvers::*;
use std::sync::Arc;

#[test]
fn unicycle_reaches_the_goal() {
    let m: Arc<dyn ActionModel> = Arc::new(Unicycle::new());
    let pb = ShootingProblem::new(DVector::from_vec(vec![-1.0, -1.0, 1.0]), vec![m.clone(); 100], m).unwrap();
    for kind in [SolverKind::Ddp, SolverKind::Fddp] {
        let mut s = DdpSolver::new(
            kind,
            ShootingProblem::new(
                pb.x0().clone(),
                (0..100).map(|k| pb.running_model(k).clone()).collect(),
                pb.terminal_model().clone(),
            )
            .unwrap(),
        );
        let status = s.solve(SolveArgs::cold().max_iter(100)).unwrap();
        assert_eq!(status, SolveStatus::Converged, "{kind:?}");
        let xt = s.xs().last().unwrap();
        assert!(xt.amax() < 0.1, "{kind:?}: final state {xt}");
    }
}

#[test]
fn warm_started_mpc_cycles_converge_quickly() {
    let mut s = DdpSolver::fddp(lqr_problem(6, 3, 20, 21));
    assert!(s.solve(SolveArgs::cold().max_iter(20)).unwrap().converged());
    for cycle in 0..5 {
        // apply the first control, move x0, shift the horizon, warm-start with the shifted guess
        let x1 = s.xs()[1].clone();
        let mut xs: Vec<DVector<f64>> = s.xs()[1..].to_vec();
        xs.push(xs.last().unwrap().clone());
        let mut us: Vec<DVector<f64>> = s.us()[1..].to_vec();
        us.push(us.last().unwrap().clone());
        let m = s.problem().running_model(0).clone();
        s.problem_mut().circular_append(m).unwrap();
        s.problem_mut().set_x0(x1.as_slice()).unwrap();
        let status = s.solve(SolveArgs::from_guess(&xs, &us).max_iter(10)).unwrap();
        assert!(status.converged(), "cycle {cycle}");
        assert!(s.iterations() <= 2, "cycle {cycle}: {} iterations", s.iterations());
    }
}

#[test]
fn replacing_a_node_by_one_with_a_different_nu_resizes_and_solves() {
    let mut s = DdpSolver::fddp(lqr_problem(4, 2, 8, 2));
    assert!(s.solve(SolveArgs::cold().max_iter(10)).unwrap().converged());
    let wide: Arc<dyn ActionModel> = Arc::new(LqrModel::random(4, 3, 99));
    s.problem_mut().replace_node(3, wide).unwrap();
    assert!(s.solve(SolveArgs::cold().max_iter(10)).unwrap().converged());
    assert_eq!(s.us()[3].len(), 3);
    assert_eq!(s.feedback_gains()[3].shape(), (3, 4));
}

#[test]
fn parallel_derivatives_give_bit_identical_iterates() {
    let (xs0, us0) = random_guess(&lqr_problem(6, 3, 30, 4), 1);
    let mut seq = DdpSolver::fddp(lqr_problem(6, 3, 30, 4));
    let mut par = DdpSolver::fddp(lqr_problem(6, 3, 30, 4));
    par.problem_mut().set_threads(2).unwrap();
    seq.solve(SolveArgs::from_guess(&xs0, &us0).max_iter(3)).unwrap();
    par.solve(SolveArgs::from_guess(&xs0, &us0).max_iter(3)).unwrap();
    for (a, b) in seq.us().iter().zip(par.us()) {
        assert!(a.iter().zip(b.iter()).all(|(x, y)| x.to_bits() == y.to_bits()));
    }
    assert_eq!(seq.cost().to_bits(), par.cost().to_bits());
}

#[test]
fn logger_and_verbose_callbacks_record_every_iteration() {
    let mut s = DdpSolver::fddp(lqr_problem(4, 2, 10, 3));
    s.add_callback(Box::new(SolverLog::default()));
    s.add_callback(Box::new(VerboseCallback::to_writer(Box::new(std::io::sink()))));
    let (xs0, us0) = random_guess(s.problem(), 2);
    assert_eq!(s.solve(SolveArgs::from_guess(&xs0, &us0).max_iter(10)).unwrap(), SolveStatus::Converged);
    let cbs = s.take_callbacks();
    let log = cbs[0].as_any().downcast_ref::<SolverLog>().unwrap();
    // Crocoddyl's count: the confirming iteration is logged but not counted
    assert_eq!(log.iterations.len(), s.iterations() + 1);
    assert!(log.iterations.last().unwrap().stop < 1e-9);
    assert!(log.iterations[0].accepted && log.iterations[0].step == 1.0);
    assert!(log.to_table().lines().count() == s.iterations() + 2);
}
