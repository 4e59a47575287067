//! The convex-MPC QP baseline (paper §IX-A): hard constraints and dynamics of the QP solution,
//! agreement with the linear DDP OCP where the cone is inactive, the paper's RMSE target, and the
//! difference once the cone becomes active.

use nalgebra::Vector3;
use quadruped::baseline::*;
use quadruped::centroidal::{CentroidalDynamics, FrictionCone, Integration, LeverArm};
use quadruped::mpc::{MpcSettings, OcpKind, Scenario};
use quadruped::planning::{BaseVelocity, Gait};

fn linear_settings() -> MpcSettings {
    let mut s = MpcSettings::new(OcpKind::Linear);
    s.iterations = DDP_MAX_ITERATIONS;
    s
}

/// Every stance force inside the hard cone to `tol`, swing forces exactly 0, and
/// `x_{k+1} = f(x_k, u_k)` of the linear OCP's dynamics to `tol`.
fn check_solution(qp: &ConvexMpcQp, sc: &Scenario, sol: &QpSolution, tol: f64) {
    let p = qp.params();
    let cone = FrictionCone { mu: p.mu, min_fz: p.min_fz, max_fz: p.max_fz, weight: 1.0 };
    assert_eq!(sol.force_plan.len(), qp.nodes());
    assert_eq!(sol.states.len(), qp.nodes() + 1);
    assert_eq!(sol.states[0], sc.state);
    for (k, u) in sol.force_plan.iter().enumerate() {
        let c = sc.gait.contacts(k);
        for i in 0..4 {
            let f = Vector3::new(u[3 * i], u[3 * i + 1], u[3 * i + 2]);
            if c[i] {
                let v = cone.violation(&f);
                assert!(v <= tol, "node {k} foot {i}: cone violated by {v} N ({f:?})");
            } else {
                assert_eq!(f, Vector3::zeros(), "node {k}: swing foot {i} has a force");
            }
        }
        let x_ref = &sc.references[k];
        let dyn_k = CentroidalDynamics::new(
            p,
            x_ref[5],
            c,
            LeverArm::Reference,
            Vector3::new(x_ref[0], x_ref[1], x_ref[2]),
            Integration::Implicit,
        );
        let mut next = [0.0; 12];
        dyn_k.step(&sol.states[k], &sc.footholds[k], qp.dt(), u, &mut next);
        for j in 0..12 {
            let e = (next[j] - sol.states[k + 1][j]).abs();
            assert!(e <= tol, "node {k}: dynamics residual {e} on state {j}");
        }
    }
}

#[test]
fn qp_solution_satisfies_the_hard_constraints_and_the_dynamics() {
    for (mu, vx) in [(0.9, 0.3), (0.9, 1.0), (0.03, 0.3)] {
        let sc = Scenario::table_one(vx).unwrap();
        let mut s = linear_settings();
        s.params.mu = mu;
        let qp = ConvexMpcQp::from_settings(&s).unwrap();
        let sol = qp.solve(&sc.input()).unwrap();
        println!("μ = {mu}, vx = {vx}: {:?}, {} IP iterations, {:.2} ms", sol.status, sol.iterations, sol.solve_ms);
        assert_eq!(sol.status, QpStatus::Solved);
        check_solution(&qp, &sc, &sol, 1e-6);
    }
}

#[test]
fn standing_qp_and_ddp_agree() {
    let sc =
        Scenario::new(Gait::static_stand(0.32, 0.02).unwrap(), 16, 0.02, [0.0, 0.0], BaseVelocity::new(0.0, 0.0, 0.0))
            .unwrap();
    let s = linear_settings();
    let c = compare_on(&sc, &s).unwrap();
    println!("standing: {}", serde_json::to_string(&c).unwrap());
    assert!(c.rmse_n <= 1e-3 && c.max_abs_n <= 1e-3, "{c:?}");
    assert_eq!(c.qp_active_rows, 0);
    let mg = s.params.mass * s.params.gravity;
    for u in &c.plans.0 {
        for i in 0..4 {
            assert!((u[3 * i + 2] - mg / 4.0).abs() < 1e-4, "uneven standing split {u:?}");
        }
    }
}

#[test]
fn paper_scenario_rmse_is_within_the_target() {
    let c = compare_with_ddp(0.3).unwrap();
    let json = serde_json::to_value(&c).unwrap();
    println!("qp-compare --vx 0.3: {json}");
    println!(
        "DDP converged: {}, its worst cone row {:.3} N (≤ 0: inside), QP active rows {}",
        c.ddp_converged, c.ddp_cone_violation_n, c.qp_active_rows
    );
    let keys: Vec<&str> = json.as_object().unwrap().keys().map(|k| k.as_str()).collect();
    assert_eq!(keys.len(), 5);
    for k in ["vx", "nodes", "rmse_n", "max_abs_n", "ddp_iters"] {
        assert!(keys.contains(&k), "missing {k} in {json}");
    }
    assert_eq!((c.vx, c.nodes), (0.3, 16));
    assert!(c.ddp_converged);
    assert!(c.ddp_iters <= 3, "the paper's 3 DDP iterations do not suffice: {}", c.ddp_iters);
    assert!(c.rmse_n <= 0.3, "RMSE {} N above the paper's 0.3 N", c.rmse_n);
    // the paper's 3 iterations give the same forces (the closed loop allows up to 10, for the cycles
    // right after a contact switch)
    let mut s = MpcSettings::new(OcpKind::Linear);
    s.iterations = 3;
    let c3 = compare_on(&Scenario::table_one(0.3).unwrap(), &s).unwrap();
    assert!((c3.rmse_n - c.rmse_n).abs() < 1e-9);
}

#[test]
fn rmse_over_commanded_speeds() {
    for vx in [0.0, 0.3, 0.5, 1.0, 1.5] {
        let c = compare_with_ddp(vx).unwrap();
        println!(
            "vx {vx}: rmse {:.2e} N, max {:.2e} N, DDP iters {}, DDP worst cone row {:.3} N, QP active rows {}",
            c.rmse_n, c.max_abs_n, c.ddp_iters, c.ddp_cone_violation_n, c.qp_active_rows
        );
        assert!(c.ddp_converged);
        if c.qp_active_rows == 0 && c.ddp_cone_violation_n < 0.0 {
            assert!(c.rmse_n <= 1e-3, "vx {vx}: cone inactive but RMSE {}", c.rmse_n);
        }
    }
}

#[test]
fn an_active_cone_separates_the_hard_constraints_from_the_penalty() {
    // μ = 0.03 makes the trot's tangential forces hit the pyramid
    let sc = Scenario::table_one(0.3).unwrap();
    let mut s = linear_settings();
    s.params.mu = 0.03;
    let c = compare_on(&sc, &s).unwrap();
    println!(
        "μ = 0.03: rmse {:.2e} N, max {:.2e} N, DDP iters {}, DDP worst cone row {:.2e} N, QP active rows {}",
        c.rmse_n, c.max_abs_n, c.ddp_iters, c.ddp_cone_violation_n, c.qp_active_rows
    );
    assert!(c.qp_active_rows > 0);
    // the penalty (k = 1) dominates the force weight (w_f² = 1e-4) by 10⁴: it leaves a violation,
    // but a small one, and the forces stay close to the hard-constrained ones
    assert!(c.ddp_cone_violation_n > 0.0, "the penalty should leave a violation");
    assert!(c.ddp_cone_violation_n < 0.01);
    assert!(c.rmse_n > 1e-5 && c.rmse_n < 0.3);
}

#[test]
fn invalid_inputs_give_typed_errors() {
    assert!(matches!(compare_with_ddp(f64::NAN), Err(QpError::Reference(_))));
    let sc = Scenario::table_one(0.3).unwrap();
    assert!(matches!(compare_on(&sc, &MpcSettings::new(OcpKind::NonLinear)), Err(QpError::InvalidInput(_))));
    let s = MpcSettings::new(OcpKind::Linear);
    assert!(matches!(ConvexMpcQp::new(s.params.clone(), s.weights.clone(), 0.02, 0), Err(QpError::InvalidInput(_))));
    assert!(matches!(ConvexMpcQp::new(s.params.clone(), s.weights.clone(), -0.02, 16), Err(QpError::InvalidInput(_))));
    let mut bad = s.params.clone();
    bad.mu = -1.0;
    assert!(matches!(ConvexMpcQp::new(bad, s.weights.clone(), 0.02, 16), Err(QpError::InvalidInput(_))));
    let qp = ConvexMpcQp::from_settings(&s).unwrap();
    let mut input = sc.input();
    input.references = &sc.references[..10];
    assert!(matches!(qp.solve(&input), Err(QpError::InvalidInput(_))));
    let mut input = sc.input();
    input.state[0] = f64::INFINITY;
    assert!(matches!(qp.solve(&input), Err(QpError::InvalidInput(_))));
    assert!(matches!(qp.clone().with_tolerance(0.0), Err(QpError::InvalidInput(_))));
}

#[test]
fn qp_is_converged_well_below_the_measured_difference() {
    // the residual QP–DDP difference comes from the DDP (its Quu regularisation 1e-9 against the
    // force weight w_f² = 1e-4), not from clarabel's tolerance
    let sc = Scenario::table_one(0.3).unwrap();
    let s = linear_settings();
    let tight = ConvexMpcQp::from_settings(&s).unwrap().with_tolerance(1e-12).unwrap().solve(&sc.input()).unwrap();
    let default = ConvexMpcQp::from_settings(&s).unwrap().solve(&sc.input()).unwrap();
    let contacts: Vec<[bool; 4]> = (0..16).map(|k| sc.gait.contacts(k)).collect();
    let (rmse, max) = force_difference(&tight.force_plan, &default.force_plan, &contacts);
    println!("QP tol 1e-12 vs 1e-10: rmse {rmse:.2e} N, max {max:.2e} N");
    assert!(max < 1e-8);
    assert!((tight.cost - default.cost).abs() < 1e-9);
}
