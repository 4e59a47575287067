//! Box solvers: bounds held exactly, the bounded optimum, and fast convergence from feasible and
//! cold starts (the anchor needs 94 iterations from a feasible start on this problem).
mod common;
use common::*;
use ocp_core::*;
use ocp_solvers::*;

fn active_fraction(pb: &ShootingProblem, us: &[DVector<f64>]) -> f64 {
    let (mut active, mut total) = (0usize, 0usize);
    for (k, u) in us.iter().enumerate() {
        let b = pb.running_model(k).control_bounds().unwrap();
        for i in 0..u.len() {
            total += 1;
            if u[i] <= b.lb()[i] + 1e-9 || u[i] >= b.ub()[i] - 1e-9 {
                active += 1;
            }
        }
    }
    active as f64 / total as f64
}

/// KKT certificate of the bounded problem: free components have zero gradient, those at a bound
/// have the gradient pointing out of the box.
fn assert_bounded_optimum(pb: &mut ShootingProblem, xs: &[DVector<f64>], us: &[DVector<f64>], tol: f64) {
    let g = control_gradient(pb, xs, us);
    for (k, (u, gk)) in us.iter().zip(&g).enumerate() {
        let b = pb.running_model(k).control_bounds().unwrap().clone();
        for i in 0..u.len() {
            assert!(u[i] >= b.lb()[i] && u[i] <= b.ub()[i], "bound violated at node {k}");
            if u[i] <= b.lb()[i] {
                assert!(gk[i] >= -tol, "node {k} comp {i}: at lb with g = {}", gk[i]);
            } else if u[i] >= b.ub()[i] {
                assert!(gk[i] <= tol, "node {k} comp {i}: at ub with g = {}", gk[i]);
            } else {
                assert!(gk[i].abs() <= tol, "node {k} comp {i}: free with g = {}", gk[i]);
            }
        }
    }
}

/// The anchor's failure case: nx = nu = 12, T = 16, about 2/3 of the bounds active.
fn anchor_case() -> ShootingProblem {
    boxed_lqr_problem(12, 12, 16, 42, 0.05)
}

#[test]
fn box_fddp_from_a_feasible_zero_rollout_converges_within_10_iterations() {
    for kind in [SolverKind::BoxFddp, SolverKind::BoxDdp] {
        let mut pb = anchor_case();
        let us0 = pb.zero_controls();
        let xs0 = pb.rollout_vec(&us0).unwrap();
        let mut s = DdpSolver::new(kind, pb);
        let status = s.solve(SolveArgs::from_guess(&xs0, &us0).max_iter(100).feasible()).unwrap();
        assert_eq!(status, SolveStatus::Converged, "{kind:?} after {} iterations", s.iterations());
        println!("{kind:?} from the feasible u = 0 rollout: {} iterations", s.iterations());
        assert!(s.iterations() <= 10, "{kind:?}: {} iterations", s.iterations());
        let frac = active_fraction(s.problem(), s.us());
        assert!(frac > 0.6, "the test case must have about 2/3 of the bounds active, got {frac}");
        let (xs, us) = (s.xs().to_vec(), s.us().to_vec());
        assert_bounded_optimum(s.problem_mut(), &xs, &us, 1e-7);
    }
}

#[test]
fn box_solvers_from_a_cold_start_converge_within_10_iterations_to_the_same_optimum() {
    let mut reference = DdpSolver::box_fddp(anchor_case());
    let mut pb = anchor_case();
    let us0 = pb.zero_controls();
    let xs0 = pb.rollout_vec(&us0).unwrap();
    reference.solve(SolveArgs::from_guess(&xs0, &us0).max_iter(100).feasible()).unwrap();
    for kind in [SolverKind::BoxFddp, SolverKind::BoxDdp] {
        let pb = anchor_case();
        let (xs0, us0) = random_guess(&pb, 9);
        let mut s = DdpSolver::new(kind, pb);
        let status = s.solve(SolveArgs::from_guess(&xs0, &us0).max_iter(100)).unwrap();
        assert_eq!(status, SolveStatus::Converged, "{kind:?}");
        println!("{kind:?} from a cold random start: {} iterations", s.iterations());
        assert!(s.iterations() <= 10, "{kind:?}: {} iterations", s.iterations());
        assert!(max_abs_diff(s.us(), reference.us()) < 1e-6);
        assert!((s.cost() - reference.cost()).abs() < 1e-8 * reference.cost().abs().max(1.0));
    }
}

/// Independent reference on a small case: accelerated projected gradient (FISTA) on the
/// condensed problem `min_u J(u)` over the box, using only rollouts and the adjoint gradient.
#[test]
fn box_solution_matches_projected_gradient_reference() {
    let make = || boxed_lqr_problem(3, 2, 6, 5, 0.2);
    let mut s = DdpSolver::box_fddp(make());
    assert!(s.solve(SolveArgs::cold().max_iter(50)).unwrap().converged());
    let mut pb = make();
    let lim = 0.2;
    // Lipschitz bound of the gradient by power iteration on finite differences of the gradient.
    let t = pb.horizon();
    let mut u = pb.zero_controls();
    let mut y = u.clone();
    let mut tk = 1.0;
    let step = 1.0 / 50.0;
    for _ in 0..20000 {
        let xs = pb.rollout_vec(&y).unwrap();
        let g = control_gradient(&mut pb, &xs, &y);
        let u_new: Vec<DVector<f64>> = (0..t).map(|k| (&y[k] - &g[k] * step).map(|a| a.clamp(-lim, lim))).collect();
        let tk1 = (1.0 + (1.0f64 + 4.0 * tk * tk).sqrt()) / 2.0;
        y = (0..t).map(|k| &u_new[k] + (&u_new[k] - &u[k]) * ((tk - 1.0) / tk1)).collect();
        u = u_new;
        tk = tk1;
    }
    let diff = max_abs_diff(&u, s.us());
    assert!(diff < 1e-6, "box-FDDP differs from the projected-gradient optimum by {diff}");
    assert!(active_fraction(&pb, &u) > 0.3);
}

#[test]
fn box_qp_solves_a_small_problem_exactly() {
    // min ½xᵀHx + qᵀx, 0 ≤ x ≤ 1 with H = [[2, 1], [1, 2]], q = [−4, 1]: x* = (1, 0)
    let h = DMatrix::from_row_slice(2, 2, &[2.0, 1.0, 1.0, 2.0]);
    let mut qp = BoxQp::new(2);
    let mut x = [0.5, 0.5];
    let info = qp.solve(&h, &[-4.0, 1.0], &[0.0, 0.0], &[1.0, 1.0], &mut x, 100, 1e-12).unwrap();
    assert!(info.converged);
    assert_eq!(x, [1.0, 0.0]);
    assert_eq!(info.nfree, 0);
    // interior optimum: x* = −H⁻¹q for q = [−1, −1] → (1/3, 1/3)
    let info = qp.solve(&h, &[-1.0, -1.0], &[0.0, 0.0], &[1.0, 1.0], &mut x, 100, 1e-12).unwrap();
    assert_eq!(info.nfree, 2);
    assert!((x[0] - 1.0 / 3.0).abs() < 1e-14 && (x[1] - 1.0 / 3.0).abs() < 1e-14);
    let not_pd = DMatrix::from_row_slice(2, 2, &[-1.0, 0.0, 0.0, 1.0]);
    assert!(qp.solve(&not_pd, &[0.1, 0.0], &[-1.0, -1.0], &[1.0, 1.0], &mut x, 100, 1e-12).is_err());
}

#[test]
fn a_guess_outside_the_box_is_projected_and_the_bounded_optimum_reached() {
    // The unconstrained optimum u = 0 of the LQR from x0 = 0 lies outside u ≥ 0.5 on node 0:
    // the solver must move into the box (a cost increase) instead of rejecting every step.
    use ocp_models::LqrModel;
    use std::sync::Arc;
    let free: Arc<dyn ActionModel> =
        Arc::new(LqrModel::from_ab(DMatrix::identity(2, 2), DMatrix::identity(2, 1)).unwrap());
    let bounded: Arc<dyn ActionModel> = Arc::new(
        LqrModel::from_ab(DMatrix::identity(2, 2), DMatrix::identity(2, 1))
            .unwrap()
            .with_bounds(ControlBounds::new(DVector::from_element(1, 0.5), DVector::from_element(1, 0.8)).unwrap())
            .unwrap(),
    );
    for kind in [SolverKind::BoxFddp, SolverKind::BoxDdp] {
        let pb =
            ShootingProblem::new(DVector::zeros(2), vec![bounded.clone(), free.clone(), free.clone()], free.clone())
                .unwrap();
        let mut s = DdpSolver::new(kind, pb);
        let xs0 = vec![DVector::zeros(2); 4];
        let status = s.solve(SolveArgs::from_guess(&xs0, &[]).max_iter(50).feasible()).unwrap();
        assert_eq!(status, SolveStatus::Converged, "{kind:?}");
        assert_eq!(s.us()[0][0], 0.5, "{kind:?}: the optimum is on the lower bound");
    }
}
