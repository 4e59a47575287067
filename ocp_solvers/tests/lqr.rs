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
        assert_eq!(kkt.solve(SolveArgs::from_guess(&xs0, &us0).max_iter(1)).unwrap(), SolveStatus::MaxIterations);
        for kind in [SolverKind::Ddp, SolverKind::Fddp] {
            let mut s = DdpSolver::new(kind, lqr_problem(nx, nu, t, seed));
            let status = s.solve(SolveArgs::from_guess(&xs0, &us0).max_iter(1).init_reg(0.0)).unwrap();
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
        let status = s.solve(SolveArgs::cold().max_iter(10)).unwrap();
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
    let status = s.solve(SolveArgs::from_guess(&xs0, &us0).max_iter(20)).unwrap();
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
    s.solve(SolveArgs::cold().max_iter(5).init_reg(0.0)).unwrap();
    let (u0, k0) = (s.us()[0].clone(), s.feedback_gains()[0].clone());
    let mut x0 = s.problem().x0().clone();
    x0[0] += 0.1;
    let dx = &x0 - s.problem().x0();
    s.problem_mut().set_x0(x0.as_slice()).unwrap();
    let (xs, us) = (s.xs().to_vec(), s.us().to_vec());
    s.solve(SolveArgs::from_guess(&xs, &us).max_iter(5).init_reg(0.0)).unwrap();
    let predicted = &u0 - &k0 * &dx;
    assert!((predicted - &s.us()[0]).amax() < 1e-6);
}

/// An LQR with the structure of an integrator and of swing feet: `A = I + Δt·[[0, I], [0, 0]]`
/// (a quarter nonzero at most: the entry-by-entry products), `B` dense on half its columns and
/// zero on the others (dense products over the runs of nonzero columns), or `B` with one entry per
/// column (entry by entry too).
fn structured_lqr(nx: usize, seed: u64, sparse_b: bool) -> ocp_core::ShootingProblem {
    lqr_with_zero_columns(nx, seed, sparse_b, false)
}

/// [`structured_lqr`]; with `decoupled`, the controls of the zero columns of `B` also get their
/// own rows and columns of `R` (no cross terms): they drop out of the Riccati step.
fn lqr_with_zero_columns(nx: usize, seed: u64, sparse_b: bool, decoupled: bool) -> ocp_core::ShootingProblem {
    use ocp_core::{ActionModel, DMatrix, ShootingProblem};
    use rand::Rng;
    use std::sync::Arc;
    let (nu, t) = (12, 10);
    let mut r = rng(seed);
    let mut a = DMatrix::identity(nx, nx);
    for k in 0..nx / 2 {
        a[(k, nx / 2 + k)] = 0.02;
    }
    let b = DMatrix::from_fn(nx, nu, |i, j| match (sparse_b, (j / 3) % 2) {
        (true, _) => f64::from(u8::from(i == j)) * r.random_range(0.5..1.5),
        (false, 0) => r.random_range(-1.0..1.0),
        (false, _) => 0.0,
    });
    let g = DMatrix::from_fn(nx, nx, |_, _| r.random_range(-1.0..1.0));
    let q = DMatrix::identity(nx, nx) + g.transpose() * &g / nx as f64;
    let h = DMatrix::from_fn(nu, nu, |_, _| r.random_range(-1.0..1.0));
    let mut rr = DMatrix::identity(nu, nu) + h.transpose() * &h / nu as f64;
    for j in (0..nu).filter(|&j| decoupled && b.column(j).iter().all(|&x| x == 0.0)) {
        for i in (0..nu).filter(|&i| i != j) {
            rr[(i, j)] = 0.0;
            rr[(j, i)] = 0.0;
        }
    }
    let m = ocp_models::LqrModel::new(
        a,
        b,
        q,
        rr,
        DMatrix::zeros(nx, nu),
        random_dvec(&mut r, nx, 0.1),
        random_dvec(&mut r, nx, 1.0),
        random_dvec(&mut r, nu, 1.0),
    )
    .unwrap();
    let m: Arc<dyn ActionModel> = Arc::new(m);
    ShootingProblem::new(random_dvec(&mut r, nx, 1.0), vec![m.clone(); t], m).unwrap()
}

/// One DDP and one FDDP iteration on `pb()` from a random guess (seed `guess`) equal the KKT
/// step to 1e-9; returns both solvers for further checks.
fn one_iteration_is_the_kkt_step(pb: impl Fn() -> ocp_core::ShootingProblem, guess: u64, what: &str) -> Vec<DdpSolver> {
    let (xs0, us0) = random_guess(&pb(), guess);
    let mut kkt = KktSolver::new(pb());
    kkt.solve(SolveArgs::from_guess(&xs0, &us0).max_iter(1)).unwrap();
    [SolverKind::Ddp, SolverKind::Fddp]
        .into_iter()
        .map(|kind| {
            let mut s = DdpSolver::new(kind, pb());
            s.solve(SolveArgs::from_guess(&xs0, &us0).max_iter(1).init_reg(0.0)).unwrap();
            let (dx, du) = (max_abs_diff(s.xs(), kkt.xs()), max_abs_diff(s.us(), kkt.us()));
            assert!(dx < 1e-9 && du < 1e-9, "{kind:?} {what}: xs {dx:e}, us {du:e}");
            s
        })
        .collect()
}

#[test]
fn sparse_jacobians_give_the_kkt_solution_too() {
    // 12, 20 and 21 states with 12 controls take the constant-size kernels, 16 the general ones
    for nx in [12, 16, 20, 21] {
        for (seed, sparse_b) in [(1, false), (2, true), (3, false)] {
            let what = format!("nx {nx} sparse_b {sparse_b}");
            one_iteration_is_the_kkt_step(|| structured_lqr(nx, seed, sparse_b), 50 + seed, &what);
        }
    }
}

#[test]
fn decoupled_controls_give_the_kkt_solution() {
    // half of the controls enter neither the dynamics nor a cross term of the cost (the swing-foot
    // forces of a trot): from 16 states the pass removes them (20 and 21 states then take the
    // constant-size copies for 6 controls), below it keeps them
    for nx in [12, 16, 20, 21] {
        for seed in [4, 5] {
            let what = format!("nx {nx}");
            for s in one_iteration_is_the_kkt_step(|| lqr_with_zero_columns(nx, seed, false, true), 60 + seed, &what) {
                // the decoupled controls (columns 3..6 and 9..12 of B are zero) get no feedback
                for k in s.feedback_gains() {
                    for j in (3..6).chain(9..12) {
                        assert!(k.row(j).iter().all(|&g| g == 0.0), "nx {nx}: K row {j}");
                    }
                }
            }
        }
    }
}

#[test]
fn every_constant_size_kernel_gives_the_kkt_solution() {
    // dense Jacobians at the sizes with constant-size kernels (12 × 12; 20 and 21 states with 12
    // controls) and next to them, from an infeasible start (FDDP's gap terms)
    for (nx, nu) in [(12, 12), (20, 12), (21, 12), (20, 11), (22, 12)] {
        one_iteration_is_the_kkt_step(|| lqr_problem(nx, nu, 8, nx as u64), 3, &format!("{nx}×{nu}"));
    }
}
