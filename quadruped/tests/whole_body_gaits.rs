//! The whole-body Solo-12 trot and jump against Crocoddyl 3.2.1's solution of the same problems
//! (`quadrupedal_gaits_fwddyn.py`'s parameters on a fresh `SimpleQuadrupedalGaitProblem`, FDDP
//! from `x0` and the quasi-static controls; figures recorded from the recipe in
//! docs/whole-body.md): the cost of the initial guess and of the optimum, and the iteration
//! count; the solution's feet and CoM reach their targets; box-FDDP keeps the torques in their
//! bounds.

use ocp_core::DVector;
use ocp_solvers::{DdpSolver, SolveArgs, SolveStatus, Solver};
use quadruped::whole_body::{solo12_gaits, GaitNode, JumpParams, TrotParams};

/// Crocoddyl's figures: `problem.calc` at the initial guess, the cost at convergence, and
/// `solver.iter` (the index of the converged iteration).
const TROT: (f64, f64, usize) = (287532.57272427244, 495.1252547498334, 13);
const JUMP: (f64, f64, usize) = (1858161.5803845166, 2753.4243339131704, 16);

fn relative(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

#[test]
fn trot_and_jump_reach_crocoddyls_optimum() {
    let g = solo12_gaits(1000.0).unwrap();
    for (name, gp, (c0, c_opt, iters)) in
        [("trot", g.trot(TrotParams::default()).unwrap(), TROT), ("jump", g.jump(JumpParams::default()).unwrap(), JUMP)]
    {
        let mut gp = gp;
        let xs0: Vec<DVector<f64>> = vec![gp.problem.x0().clone(); gp.problem.horizon() + 1];
        let us0 = gp.initial_controls.clone();
        let initial = gp.problem.calc(&xs0, &us0).unwrap();
        assert!(relative(initial, c0) < 1e-12, "{name}: initial cost {initial} against Crocoddyl's {c0}");
        let mut s = DdpSolver::fddp(gp.problem);
        let status = s.solve(SolveArgs::from_guess(&xs0, &us0).max_iter(100)).unwrap();
        assert_eq!(status, SolveStatus::Converged, "{name}");
        assert!(relative(s.cost(), c_opt) < 1e-9, "{name}: cost {} against Crocoddyl's {c_opt}", s.cost());
        assert_eq!(s.iterations(), iters, "{name}: iterations");
    }
}

#[test]
fn the_trot_lands_its_feet_where_the_targets_are() {
    let g = solo12_gaits(1000.0).unwrap();
    let gp = g.trot(TrotParams::default()).unwrap();
    let nodes = gp.nodes.clone();
    let us0 = gp.initial_controls.clone();
    let xs0 = vec![gp.problem.x0().clone(); gp.problem.horizon() + 1];
    let mut s = DdpSolver::fddp(gp.problem);
    s.solve(SolveArgs::from_guess(&xs0, &us0).max_iter(100)).unwrap();
    let (start, _) = g.feet_and_com(&xs0[0]).unwrap();
    let (end, com) = g.feet_and_com(s.xs().last().unwrap()).unwrap();
    // Every foot moved forward by one step (the first diagonal by half a step, then the other by
    // a full one; each foot swings once) and touched down at its last swing target, 8 mm above
    // its start (Crocoddyl's triangle ends at 0.08 of the apex height, and the contacts have no
    // position gain), the CoM in between.
    let steps = [0.15, 0.075, 0.075, 0.15];
    for l in 0..4 {
        assert!((end[l].x - start[l].x - steps[l]).abs() < 5e-3, "foot {l}: {} → {}", start[l].x, end[l].x);
        assert!((end[l].z - start[l].z - 0.008).abs() < 2e-3, "foot {l} height {}", end[l].z);
    }
    assert!(com.x > 0.05 && com.x < 0.15, "CoM x {}", com.x);
    let impulses = nodes.iter().filter(|n| matches!(n, GaitNode::Impulse { .. })).count();
    assert_eq!((nodes.len(), impulses), (57, 2));
}

#[test]
fn box_fddp_keeps_the_torques_within_the_motor_limits() {
    let g = solo12_gaits(2.7).unwrap();
    let gp = g.trot(TrotParams { step_knots: 13, ..TrotParams::default() }).unwrap();
    let us0: Vec<DVector<f64>> = gp.initial_controls.iter().map(|u| u.map(|v| v.clamp(-2.7, 2.7))).collect();
    let xs0 = vec![gp.problem.x0().clone(); gp.problem.horizon() + 1];
    let mut s = DdpSolver::box_fddp(gp.problem);
    let status = s.solve(SolveArgs::from_guess(&xs0, &us0).max_iter(200)).unwrap();
    assert_eq!(status, SolveStatus::Converged);
    let worst = s.us().iter().flat_map(|u| u.iter()).fold(0.0f64, |m, v| m.max(v.abs()));
    assert!(worst <= 2.7 + 1e-12, "largest torque {worst}");
}
