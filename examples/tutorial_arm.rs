//! The tutorial's second chapter (docs/tutorial-arm.md): an arm from a URDF, a reaching task,
//! its derivatives checked and the OCP solved. `cargo run --release --example tutorial_arm`.

use ocp::core::{check_action_model, check_terminal_model, ActionModel, CheckOptions, ControlBounds, DVector};
use ocp::core::{ShootingProblem, StateManifold};
use ocp::models::multibody::{forward_kinematics, model_from_urdf_str, Data, Model, MultibodyState, RootJoint};
use ocp::models::multibody_ocp::MultibodyCosts;
use ocp::models::multibody_ocp::{Actuation, FrameTranslationResidual, FrameVelocityResidual, FreeForwardDynamics};
use ocp::models::{multibody::Motion, multibody::ReferenceFrame, WeightedQuadraticActivation};
use ocp::models::{ControlResidual, QuadraticActivation, SemiImplicitEuler, StateResidual};
use ocp::solvers::{DdpSolver, SolveArgs, SolveStatus, Solver, VerboseCallback};
use rand::SeedableRng;
use std::error::Error;
use std::sync::Arc;

/// The arm of `examples/data/arm.urdf`, fixed to the world, and its state manifold `x = (q, v)`.
pub fn arm() -> Result<(Arc<Model>, Arc<MultibodyState>), Box<dyn Error>> {
    let model = Arc::new(model_from_urdf_str(include_str!("data/arm.urdf"), RootJoint::Fixed)?);
    let state = Arc::new(MultibodyState::new(model.clone()));
    Ok((model, state))
}

/// The costs of one node: the gripper towards `target` (the terminal node also stops it there),
/// small state and control regularisations about the rest state `x_rest`.
pub fn reaching_costs(
    state: &Arc<MultibodyState>,
    target: nalgebra::Vector3<f64>,
    x_rest: &DVector<f64>,
    terminal: bool,
) -> Result<MultibodyCosts, Box<dyn Error>> {
    let model = state.model();
    let (nv, gripper) = (model.nv, model.frame_id("gripper")?);
    let s: Arc<dyn StateManifold> = state.clone();
    let reach = FrameTranslationResidual::new(state, gripper, target, nv)?;
    let mut costs = MultibodyCosts::new(s.clone(), nv).with(
        "reach",
        Arc::new(reach),
        Arc::new(QuadraticActivation::new(3)),
        if terminal { 1e4 } else { 1e1 },
    )?;
    // Joint positions lightly, velocities more: r = x ⊖ x_rest with weights (1e-2, 1).
    let w = DVector::from_fn(2 * nv, |i, _| if i < nv { 1e-2 } else { 1.0 });
    let posture = StateResidual::new(s.clone(), x_rest.clone(), nv)?;
    costs.add("posture", Arc::new(posture), Arc::new(WeightedQuadraticActivation::new(w)?), 1e-1)?;
    if terminal {
        let stop = FrameVelocityResidual::new(state, gripper, Motion::zero(), ReferenceFrame::LocalWorldAligned, nv)?;
        costs.add("stop", Arc::new(stop), Arc::new(QuadraticActivation::new(6)), 1e2)?;
    } else {
        let effort = ControlResidual::new(s, DVector::zeros(nv))?;
        costs.add("effort", Arc::new(effort), Arc::new(QuadraticActivation::new(nv)), 1e-3)?;
    }
    Ok(costs)
}

/// A node: the arm's forward dynamics (every joint driven, torques bounded by the URDF's efforts)
/// with these costs, integrated over `dt` by semi-implicit Euler; returns both.
#[allow(clippy::type_complexity)]
pub fn node(
    state: &Arc<MultibodyState>,
    costs: MultibodyCosts,
    dt: f64,
) -> Result<(Arc<FreeForwardDynamics>, Arc<dyn ActionModel>), Box<dyn Error>> {
    let effort: Vec<f64> = state.model().effort_limits().collect();
    let bounds = ControlBounds::new(-DVector::from_vec(effort.clone()), DVector::from_vec(effort))?;
    let dynamics =
        Arc::new(FreeForwardDynamics::new(state.clone(), Actuation::Full, costs)?.with_control_bounds(bounds)?);
    let integrated: Arc<dyn ActionModel> = Arc::new(SemiImplicitEuler::new(dynamics.clone(), dt)?);
    Ok((dynamics, integrated))
}

/// The public checker on the integrated models at random states and torques (Gauss–Newton cost
/// Hessians are approximations by design, so only first derivatives are compared), and each
/// residual's Jacobians through its model.
pub fn check(
    state: &Arc<MultibodyState>,
    running: (&FreeForwardDynamics, &dyn ActionModel),
    terminal: &dyn ActionModel,
) -> Result<(), Box<dyn Error>> {
    let options = CheckOptions { check_hessians: false, ..CheckOptions::default() };
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
    let nv = state.model().nv;
    for _ in 0..10 {
        let x = state.random(&mut rng);
        let u = DVector::from_fn(nv, |i, _| 0.5 * (i as f64 - 1.5) + x[i]);
        check_action_model(running.1, x.as_slice(), u.as_slice(), &options)?.assert_passed();
        check_terminal_model(terminal, x.as_slice(), &options)?.assert_passed();
        for (name, _, _) in running.0.costs().items() {
            running.0.check_residual(name, x.as_slice(), u.as_slice(), &CheckOptions::default())?.assert_passed();
        }
    }
    Ok(())
}

/// Builds the reaching OCP (`T` nodes of `dt`), checks it, and solves it with box-FDDP from the
/// rest state and gravity-compensating torques. Returns the target and the gripper's final
/// position.
pub fn reach() -> Result<(nalgebra::Vector3<f64>, nalgebra::Vector3<f64>), Box<dyn Error>> {
    let (model, state) = arm()?;
    let (t, dt) = (100, 0.01);
    let mut x0 = DVector::zeros(model.nq + model.nv);
    x0.as_mut_slice()[..4].copy_from_slice(&[0.0, 0.3, 0.6, 0.3]);
    let target = nalgebra::Vector3::new(0.3, 0.25, 0.35);
    let (dynamics, running) = node(&state, reaching_costs(&state, target, &x0, false)?, dt)?;
    let (_, terminal) = node(&state, reaching_costs(&state, target, &x0, true)?, dt)?;
    check(&state, (&dynamics, running.as_ref()), terminal.as_ref())?;

    let problem = ShootingProblem::new(x0.clone(), vec![running; t], terminal)?;
    let us = vec![dynamics.quasi_static(x0.as_slice())?; t];
    let mut solver = DdpSolver::box_fddp(problem);
    solver.add_callback(Box::new(VerboseCallback::default()));
    let status = solver.solve(SolveArgs::from_guess(&[], &us).max_iter(200))?;
    assert_eq!(status, SolveStatus::Converged);

    let mut data = Data::new(&model);
    let x_end = solver.xs().last().ok_or("no trajectory")?;
    forward_kinematics(&model, &mut data, &x_end.as_slice()[..model.nq])?;
    let reached = data.o_m_f[model.frame_id("gripper")?].translation;
    println!(
        "cost {:.6e}, gripper at {reached:?}, {:.1} mm from the target",
        solver.cost(),
        1e3 * (reached - target).norm()
    );
    Ok((target, reached))
}

fn main() -> Result<(), Box<dyn Error>> {
    reach().map(|_| ())
}
