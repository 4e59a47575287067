//! With **default options**, the DDP family returns the optimum of strictly convex LQRs: DDP and
//! FDDP the KKT solution, box-DDP and box-FDDP the projected optimum of an independent QP solve
//! (clarabel, polished on its active set), to `1e-11` relative to the solution's size, with a
//! first-order certificate (projected gradient of the single-shooting cost) below `1e-9`.
mod common;
use common::reference_qp::TrajectoryQp;
use common::*;
use ocp_core::*;
use ocp_solvers::*;

/// `(nx, nu, T)`: square, wide, tall, the client's 12 × 12 and wide-state nodes, odd sizes.
const SIZES: [(usize, usize, usize); 8] =
    [(2, 1, 10), (4, 2, 20), (6, 3, 12), (12, 12, 16), (5, 9, 8), (20, 12, 8), (21, 6, 8), (7, 13, 5)];

/// `max |u − u*| / (1 + max |u*|)`.
fn scaled_error(us: &[DVector<f64>], reference: &[DVector<f64>]) -> f64 {
    let scale = 1.0 + reference.iter().map(|u| u.amax()).fold(0.0, f64::max);
    max_abs_diff(us, reference) / scale
}

/// Largest entry of the projected gradient of the single-shooting cost `J(us)` (the states rolled
/// out from `x0`): `|g|` for a free control, the part of `g` pointing into the box for one at a
/// bound. Zero at the optimum of a convex problem, and only there.
fn certificate(pb: &mut ShootingProblem, us: &[DVector<f64>]) -> f64 {
    let xs = pb.rollout_vec(us).unwrap();
    let g = control_gradient(pb, &xs, us);
    let mut worst = 0.0f64;
    for (k, (u, gk)) in us.iter().zip(&g).enumerate() {
        let b = pb.running_model(k).control_bounds().cloned();
        for i in 0..u.len() {
            let (lb, ub) = b.as_ref().map_or((f64::NEG_INFINITY, f64::INFINITY), |b| (b.lb()[i], b.ub()[i]));
            assert!(u[i] >= lb && u[i] <= ub, "node {k}: u[{i}] = {} outside [{lb}, {ub}]", u[i]);
            let violation = if u[i] <= lb {
                (-gk[i]).max(0.0)
            } else if u[i] >= ub {
                gk[i].max(0.0)
            } else {
                gk[i].abs()
            };
            worst = worst.max(violation);
        }
    }
    worst
}

#[test]
fn ddp_and_fddp_return_the_kkt_solution_with_default_options() {
    let (mut worst_err, mut worst_cert) = (0.0f64, 0.0f64);
    for (nx, nu, t) in SIZES {
        for seed in 0..3 {
            let mut kkt = KktSolver::new(lqr_problem(nx, nu, t, seed));
            kkt.solve(SolveArgs::cold().max_iter(1)).unwrap();
            let guess = random_guess(&lqr_problem(nx, nu, t, seed), 100 + seed);
            for kind in [SolverKind::Ddp, SolverKind::Fddp] {
                for (name, (xs0, us0)) in [("cold", (vec![], vec![])), ("random guess", guess.clone())] {
                    let mut s = DdpSolver::new(kind, lqr_problem(nx, nu, t, seed));
                    let status = s.solve(SolveArgs::from_guess(&xs0, &us0).max_iter(10)).unwrap();
                    let what = format!("{kind:?} {nx}×{nu} T {t} seed {seed} from {name}");
                    assert_eq!(status, SolveStatus::Converged, "{what}");
                    let err = scaled_error(s.us(), kkt.us());
                    assert!(err <= 1e-11, "{what}: max |u − u*| = {err:e} (relative)");
                    let us = s.us().to_vec();
                    let cert = certificate(s.problem_mut(), &us);
                    assert!(cert <= 1e-9, "{what}: gradient {cert:e}");
                    (worst_err, worst_cert) = (worst_err.max(err), worst_cert.max(cert));
                }
            }
        }
    }
    println!("DDP/FDDP, default options: max |u − u*| / (1 + |u*|) = {worst_err:.2e}, gradient {worst_cert:.2e}");
}

#[test]
fn box_solvers_return_the_projected_optimum_from_feasible_and_cold_starts() {
    let (mut worst_err, mut worst_cert) = (0.0f64, 0.0f64);
    // (nx, nu, T, seed, |u| ≤ limit): the first is the case with about 2/3 of the bounds active
    for (nx, nu, t, seed, limit) in [(12, 12, 16, 42, 0.05), (4, 2, 10, 3, 0.3), (6, 3, 12, 5, 0.2), (5, 9, 8, 7, 0.1)]
    {
        let reference = TrajectoryQp::of(&mut boxed_lqr_problem(nx, nu, t, seed, limit)).solve();
        let ref_cert = certificate(&mut boxed_lqr_problem(nx, nu, t, seed, limit), &reference);
        assert!(ref_cert <= 1e-9, "the reference itself: gradient {ref_cert:e}");
        for kind in [SolverKind::BoxDdp, SolverKind::BoxFddp] {
            let mut pb = boxed_lqr_problem(nx, nu, t, seed, limit);
            let us0 = pb.zero_controls();
            let xs0 = pb.rollout_vec(&us0).unwrap();
            for (name, xs0, us0, feasible) in [("the u = 0 rollout", xs0, us0, true), ("cold", vec![], vec![], false)] {
                let mut s = DdpSolver::new(kind, boxed_lqr_problem(nx, nu, t, seed, limit));
                let status = s.solve(SolveArgs::from_guess(&xs0, &us0).max_iter(100).is_feasible(feasible)).unwrap();
                let what = format!("{kind:?} {nx}×{nu} T {t} from {name}");
                assert_eq!(status, SolveStatus::Converged, "{what}");
                let err = scaled_error(s.us(), &reference);
                assert!(err <= 1e-11, "{what}: max |u − u*| = {err:e} (relative)");
                let us = s.us().to_vec();
                let cert = certificate(s.problem_mut(), &us);
                assert!(cert <= 1e-9, "{what}: projected gradient {cert:e}");
                println!("{what}: {} iterations, error {err:.1e}, projected gradient {cert:.1e}", s.iterations());
                (worst_err, worst_cert) = (worst_err.max(err), worst_cert.max(cert));
            }
        }
    }
    println!("box solvers: max |u − u*| / (1 + |u*|) = {worst_err:.2e}, projected gradient {worst_cert:.2e}");
}

/// A node without controls (an impulse of a whole-body gait) whose `Fx` is mostly zeros, in a
/// chain of 12-state nodes: the sparse Riccati products skip its (empty) control blocks, and DDP
/// and FDDP still return the KKT solution.
#[test]
fn a_sparse_node_without_controls_is_solved_exactly() {
    use nalgebra::DMatrix;
    use ocp_models::LqrModel;
    use std::sync::Arc;
    let nx = 12;
    // Identity plus a few couplings: ≥ 8 states and sparse enough for the sparse products.
    let mut a = DMatrix::identity(nx, nx);
    a[(6, 0)] = 0.3;
    a[(7, 1)] = -0.2;
    let impulse = Arc::new(LqrModel::from_ab(a, DMatrix::zeros(nx, 0)).unwrap()) as Arc<dyn ActionModel>;
    let build = || {
        let mut running: Vec<Arc<dyn ActionModel>> = Vec::new();
        for k in 0..8 {
            running.push(if k == 4 { impulse.clone() } else { Arc::new(LqrModel::random(nx, 4, k)) });
        }
        let x0 = DVector::from_fn(nx, |i, _| (i as f64 * 0.37).sin());
        ShootingProblem::new(x0, running, Arc::new(LqrModel::random(nx, 4, 99))).unwrap()
    };
    let mut kkt = KktSolver::new(build());
    kkt.solve(SolveArgs::cold().max_iter(1)).unwrap();
    for kind in [SolverKind::Ddp, SolverKind::Fddp] {
        let mut s = DdpSolver::new(kind, build());
        assert_eq!(s.solve(SolveArgs::cold().max_iter(10)).unwrap(), SolveStatus::Converged, "{kind:?}");
        assert!(scaled_error(s.us(), kkt.us()) < 1e-11, "{kind:?}: {:e}", scaled_error(s.us(), kkt.us()));
        assert_eq!(s.us()[4].len(), 0);
    }
}
