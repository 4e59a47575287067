//! Failure paths: non-finite models, non-convex costs, malformed input; the solver stays usable.
use ocp_core::*;
use ocp_solvers::*;
use std::sync::Arc;

/// `x⁺ = x + u`, `ℓ = ½‖x‖² + ½ w ‖u‖²` (+ `¼Σ(uᵢ² − 1)²` with `double_well`); derivatives turn
/// NaN when `|x₀| > nan_beyond`.
struct Integrator {
    state: Arc<dyn StateManifold>,
    w: f64,
    nan_beyond: f64,
    double_well: bool,
}

impl ActionModel for Integrator {
    fn state(&self) -> &Arc<dyn StateManifold> {
        &self.state
    }
    fn nu(&self) -> usize {
        2
    }
    fn create_data(&self) -> ActionData {
        let mut d = ActionData::for_model(self);
        d.fx.fill_with_identity();
        d.fu.fill_with_identity();
        d.l.lxx.fill_with_identity();
        d.l.luu.fill_with_identity();
        d.l.luu *= self.w;
        d
    }
    fn calc(&self, d: &mut ActionData, x: &[f64], u: &[f64]) {
        for i in 0..2 {
            d.xnext[i] = x[i] + u[i];
        }
        d.cost = 0.5 * (x[0] * x[0] + x[1] * x[1]) + 0.5 * self.w * (u[0] * u[0] + u[1] * u[1]);
        if self.double_well {
            d.cost += 0.25 * u.iter().map(|a| (a * a - 1.0).powi(2)).sum::<f64>();
        }
    }
    fn calc_diff(&self, d: &mut ActionData, x: &[f64], u: &[f64]) {
        let bad = x[0].abs() > self.nan_beyond;
        for i in 0..2 {
            d.l.lx[i] = if bad { f64::NAN } else { x[i] };
            d.l.lu[i] = self.w * u[i];
            if self.double_well {
                d.l.lu[i] += u[i] * (u[i] * u[i] - 1.0);
                d.l.luu[(i, i)] = self.w + 3.0 * u[i] * u[i] - 1.0;
            }
        }
    }
}

fn problem(w: f64, nan_beyond: f64, x0: [f64; 2]) -> ShootingProblem {
    let m: Arc<dyn ActionModel> =
        Arc::new(Integrator { state: Arc::new(VectorState::new(2)), w, nan_beyond, double_well: false });
    ShootingProblem::new(DVector::from_row_slice(&x0), vec![m.clone(); 10], m).unwrap()
}

#[test]
fn nan_derivatives_give_non_finite_status_and_the_solver_stays_usable() {
    for kind in [SolverKind::Ddp, SolverKind::Fddp, SolverKind::BoxFddp] {
        let mut s = DdpSolver::new(kind, problem(1.0, 5.0, [10.0, 0.0]));
        let status = s.solve(SolveArgs::cold().max_iter(10)).unwrap();
        assert!(matches!(status, SolveStatus::NonFinite { .. }), "{kind:?}: {status:?}");
        assert!(!status.converged());
        assert!(s.us().iter().all(|u| u.iter().all(|a| a.is_finite())));
        // same solver, good data: converges
        s.problem_mut().set_x0(&[1.0, -1.0]).unwrap();
        let status = s.solve(SolveArgs::cold().max_iter(10)).unwrap();
        assert_eq!(status, SolveStatus::Converged, "{kind:?}");
    }
}

#[test]
fn non_convex_control_cost_is_handled_by_local_shifts_without_panicking() {
    // ℓ = ½‖x‖² − ‖u‖²: Quu = −2 + V'xx is indefinite at the last node and the problem is
    // unbounded below, so no solve may report convergence.
    let mut s = DdpSolver::fddp(problem(-2.0, f64::INFINITY, [1.0, 1.0]));
    let status = s.solve(SolveArgs::cold().max_iter(50)).unwrap();
    assert!(matches!(status, SolveStatus::RegularizationLimit | SolveStatus::MaxIterations), "{status:?}");
    assert!(s.us().iter().all(|u| u.iter().all(|a| a.is_finite())));
    // the solver stays usable: solving again reports again, without panicking
    let again = s.solve(SolveArgs::cold().max_iter(5)).unwrap();
    assert!(!again.converged());
}

#[test]
fn locally_non_convex_but_bounded_cost_converges_through_local_shifts() {
    // ℓ_u = ¼(u² − 1)²: Luu = 3u² − 1 < 0 near the start u = 0.
    let m: Arc<dyn ActionModel> = Arc::new(Integrator {
        state: Arc::new(VectorState::new(2)),
        w: 0.0,
        nan_beyond: f64::INFINITY,
        double_well: true,
    });
    let mut s =
        DdpSolver::fddp(ShootingProblem::new(DVector::from_vec(vec![0.5, -0.3]), vec![m.clone(); 10], m).unwrap());
    let status = s.solve(SolveArgs::cold().max_iter(100)).unwrap();
    assert_eq!(status, SolveStatus::Converged, "after {} iterations", s.iterations());
    let mut d = s.problem().running_model(0).create_data();
    let (x, u) = (s.xs()[0].clone(), s.us()[0].clone());
    s.problem().running_model(0).calc(&mut d, x.as_slice(), u.as_slice());
    s.problem().running_model(0).calc_diff(&mut d, x.as_slice(), u.as_slice());
    assert!(s.cost().is_finite());
}

#[test]
fn malformed_warm_starts_are_typed_errors() {
    let mut s = DdpSolver::fddp(problem(1.0, f64::INFINITY, [1.0, 1.0]));
    let e = s.solve(SolveArgs::from_guess(&[DVector::zeros(2)], &[]).max_iter(5)).unwrap_err();
    assert_eq!(e.to_string(), "the initial guess xs holds 1 states, expected 11");
    let mut us = vec![DVector::zeros(2); 10];
    us[3] = DVector::zeros(3);
    let e = s.solve(SolveArgs::from_guess(&[], &us).max_iter(5)).unwrap_err();
    assert_eq!(e.to_string(), "u at running node 3 has size 3, expected 2");
    us[3] = DVector::from_vec(vec![0.0, f64::NAN]);
    let e = s.solve(SolveArgs::from_guess(&[], &us).max_iter(5)).unwrap_err();
    assert_eq!(e.to_string(), "u at running node 3 is not finite (entry 1 = NaN)");
    let e = s.solve(SolveArgs::cold().max_iter(5).init_reg(f64::NAN)).unwrap_err();
    assert!(e.to_string().contains("init_reg"));
    assert!(s.solve(SolveArgs::cold().max_iter(10)).unwrap().converged());
}

#[test]
fn zero_iterations_reports_max_iterations() {
    let mut s = DdpSolver::ddp(problem(1.0, f64::INFINITY, [1.0, 1.0]));
    assert_eq!(s.solve(SolveArgs::cold().max_iter(0)).unwrap(), SolveStatus::MaxIterations);
}
