//! LQR: DDP and FDDP match the dense KKT Newton step; convergence in one iteration.
mod common;
use common::*;

use ocp_solvers::*;

#[test]
fn ddp_one_iteration_equals_the_kkt_solution_from_any_start() {
    for seed in 0..4 {
        let (nx, nu, t) = (6, 3, 12);
        let (xs0, us0) = random_guess(&lqr_problem(nx, nu, t, seed), 100 + seed);
        let mut kkt = KktSolver::new(lqr_problem(nx, nu, t, seed));
        assert_eq!(kkt.solve(&xs0, &us0, 1, false, None).unwrap(), SolveStatus::MaxIterations);
        for kind in [SolverKind::Ddp, SolverKind::Fddp] {
            let mut s = DdpSolver::new(kind, lqr_problem(nx, nu, t, seed));
            let status = s.solve(&xs0, &us0, 1, false, Some(0.0)).unwrap();
            assert_eq!(status, SolveStatus::MaxIterations);
            assert!(max_abs_diff(s.xs(), kkt.xs()) < 1e-9, "{kind:?} xs differ by {}", max_abs_diff(s.xs(), kkt.xs()));
            assert!(max_abs_diff(s.us(), kkt.us()) < 1e-9, "{kind:?} us differ by {}", max_abs_diff(s.us(), kkt.us()));
            assert!(s.is_feasible(), "{kind:?}: a full step closes every gap");
        }
    }
}

#[test]
fn ddp_converges_in_one_iteration_on_lqr() {
    for kind in [SolverKind::Ddp, SolverKind::Fddp, SolverKind::BoxDdp, SolverKind::BoxFddp] {
        let mut s = DdpSolver::new(kind, lqr_problem(12, 12, 16, 7));
        let status = s.solve(&[], &[], 10, false, None).unwrap();
        assert_eq!(status, SolveStatus::Converged, "{kind:?}");
        assert_eq!(s.iterations(), 1, "{kind:?}");
        assert!(s.stop() < 1e-9);
        // first-order optimality of the single-shooting cost
        let (xs, us) = (s.xs().to_vec(), s.us().to_vec());
        let g = control_gradient(s.problem_mut(), &xs, &us);
        let gmax = g.iter().map(|gi| gi.amax()).fold(0.0, f64::max);
        assert!(gmax < 1e-6, "{kind:?}: gradient {gmax}");
    }
}

#[test]
fn fddp_closes_all_gaps_from_a_random_infeasible_start() {
    let pb = lqr_problem(8, 4, 20, 3);
    let (xs0, us0) = random_guess(&pb, 5);
    let mut s = DdpSolver::fddp(pb);
    let status = s.solve(&xs0, &us0, 20, false, None).unwrap();
    assert!(status.converged());
    assert!(s.gaps().iter().all(|f| f.amax() == 0.0));
    let mut pb = s.into_problem();
    let xs = pb.rollout_vec(&[]).err(); // wrong size on purpose: typed error, no panic
    assert!(xs.is_some());
    let _ = &mut pb;
}

#[test]
fn feedback_policy_matches_the_kkt_sensitivity() {
    // At the LQR optimum, u_t = ū_t − K_t (x − x̄_t) is the optimal policy: perturb x0 and compare
    // the feedback prediction at node 0 with a re-solve.
    let pb = lqr_problem(4, 2, 10, 11);
    let mut s = DdpSolver::ddp(pb);
    s.solve(&[], &[], 5, false, Some(0.0)).unwrap();
    let (u0, k0) = (s.us()[0].clone(), s.feedback_gains()[0].clone());
    let mut x0 = s.problem().x0().clone();
    x0[0] += 0.1;
    let dx = &x0 - s.problem().x0();
    s.problem_mut().set_x0(x0.as_slice()).unwrap();
    let (xs, us) = (s.xs().to_vec(), s.us().to_vec());
    s.solve(&xs, &us, 5, false, Some(0.0)).unwrap();
    let predicted = &u0 - &k0 * &dx;
    assert!((predicted - &s.us()[0]).amax() < 1e-6);
}
