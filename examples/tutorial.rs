//! The code of the tutorial `docs/tutorial.md` ("write your own OCP"), run by `tests/tutorial.rs`.
//! The page shows this whole file after these lines, in order, and the test checks that it does.
//!
//! `cargo run --release --example tutorial`

use ocp::core::{
    check_action_model, check_terminal_model, workspace, ActionData, ActionModel, CheckOptions, ControlBounds, DVector,
    HoldNode, ParameterUpdate, ParameterUpdateNode, ParametricActionModel, ParametricData, ShootingProblem,
    StateManifold, VectorState,
};
use ocp::solvers::{DdpSolver, SolveArgs, SolveStatus, Solver, VerboseCallback};
use std::error::Error;
use std::sync::Arc;

/// A cart on a rail with viscous drag: `x = (position, velocity)`, `u = (force)`,
/// `x⁺ = (s + Δt·v, v + Δt·(u − c·v)/m)`, cost `½ q (s − s*)² + ½ r u²`.
pub struct Cart {
    state: Arc<dyn StateManifold>,
    dt: f64,
    mass: f64,
    drag: f64,
    target: f64,
    q: f64,
    r: f64,
    bounds: Option<ControlBounds>,
}

/// Model-specific buffers live in the data, never in the model.
struct CartWorkspace {
    accel: f64,
}

impl Cart {
    pub fn new(target: f64) -> Self {
        Self {
            state: Arc::new(VectorState::new(2)),
            dt: 0.05,
            mass: 2.0,
            drag: 0.5,
            target,
            q: 10.0,
            r: 0.01,
            bounds: None,
        }
    }
}

impl ActionModel for Cart {
    fn state(&self) -> &Arc<dyn StateManifold> {
        &self.state
    }
    fn nu(&self) -> usize {
        1
    }
    fn control_bounds(&self) -> Option<&ControlBounds> {
        self.bounds.as_ref()
    }
    fn name(&self) -> &str {
        "cart"
    }
    fn create_data(&self) -> ActionData {
        let mut d = ActionData::for_model(self).with_workspace(CartWorkspace { accel: 0.0 });
        // constant blocks are written once
        d.fx[(0, 0)] = 1.0;
        d.fx[(0, 1)] = self.dt;
        d.fx[(1, 1)] = 1.0 - self.dt * self.drag / self.mass;
        d.fu[(1, 0)] = self.dt / self.mass;
        d.l.lxx[(0, 0)] = self.q;
        d.l.luu[(0, 0)] = self.r;
        d
    }
    fn calc(&self, d: &mut ActionData, x: &[f64], u: &[f64]) {
        let ws = workspace::<CartWorkspace>(&mut d.workspace);
        ws.accel = (u[0] - self.drag * x[1]) / self.mass;
        d.xnext[0] = x[0] + self.dt * x[1];
        d.xnext[1] = x[1] + self.dt * ws.accel;
        d.cost = 0.5 * self.q * (x[0] - self.target).powi(2) + 0.5 * self.r * u[0] * u[0];
    }
    fn calc_diff(&self, d: &mut ActionData, x: &[f64], u: &[f64]) {
        d.l.lx[0] = self.q * (x[0] - self.target);
        d.l.lu[0] = self.r * u[0];
    }
}

/// Section 2: the derivative checker on the cart, as a model's own test would call it.
fn check_the_cart() -> Result<(), Box<dyn Error>> {
    let cart = Cart::new(1.0);
    let report = check_action_model(&cart, &[0.2, -0.1], &[0.5], &CheckOptions::default())?;
    report.assert_passed();
    check_terminal_model(&cart, &[0.2, -0.1], &CheckOptions::default())?.assert_passed();
    Ok(())
}

/// Section 3: sixty cart nodes, solved by FDDP with the verbose log on.
fn solve_the_cart() -> Result<(DdpSolver, Arc<dyn ActionModel>), Box<dyn Error>> {
    let model: Arc<dyn ActionModel> = Arc::new(Cart::new(1.0));
    let x0 = DVector::from_vec(vec![0.0, 0.0]);
    let problem = ShootingProblem::new(x0, vec![model.clone(); 60], model.clone())?;
    let mut solver = DdpSolver::fddp(problem);
    solver.add_callback(Box::new(VerboseCallback::default()));
    let status = solver.solve(SolveArgs::cold().max_iter(50))?;
    assert_eq!(status, SolveStatus::Converged);
    let end = solver.xs().last().expect("non-empty");
    println!("cart: {status:?} in {} iterations, ends at s = {:.3} m", solver.iterations(), end[0]);
    // the MPC cycles below run quietly
    solver.take_callbacks();
    Ok((solver, model))
}

/// Section 4: ten MPC cycles warm-started from the shifted solution.
fn run_mpc_cycles(solver: &mut DdpSolver, model: &Arc<dyn ActionModel>) -> Result<(), Box<dyn Error>> {
    for _ in 0..10 {
        // apply the first control (here: perfect model), shift, warm-start from the shifted solution
        let x1 = solver.xs()[1].clone();
        let mut xs = solver.xs()[1..].to_vec();
        xs.push(xs.last().expect("non-empty").clone());
        let mut us = solver.us()[1..].to_vec();
        us.push(us.last().expect("non-empty").clone());
        solver.problem_mut().circular_append(model.clone())?;
        solver.problem_mut().set_x0(x1.as_slice())?;
        let status = solver.solve(SolveArgs::from_guess(&xs, &us).max_iter(5))?;
        assert!(status.converged() && solver.iterations() <= 3);
    }
    Ok(())
}

/// The same cart whose target `p = (s*)` is a static parameter of the state `y = (x, p)`.
pub struct CartToTarget {
    cart: Cart,
}

impl ParametricActionModel for CartToTarget {
    fn state(&self) -> &Arc<dyn StateManifold> {
        &self.cart.state
    }
    fn np(&self) -> usize {
        1
    }
    fn nu(&self) -> usize {
        1
    }
    fn create_data(&self) -> ParametricData {
        ParametricData::for_model(self)
    }
    fn calc(&self, d: &mut ParametricData, x: &[f64], p: &[f64], u: &[f64]) {
        let c = &self.cart;
        d.xnext[0] = x[0] + c.dt * x[1];
        d.xnext[1] = x[1] + c.dt * (u[0] - c.drag * x[1]) / c.mass;
        d.cost = 0.5 * c.q * (x[0] - p[0]).powi(2) + 0.5 * c.r * u[0] * u[0];
    }
    fn calc_diff(&self, d: &mut ParametricData, x: &[f64], p: &[f64], u: &[f64]) {
        let c = &self.cart;
        d.fx[(0, 0)] = 1.0;
        d.fx[(0, 1)] = c.dt;
        d.fx[(1, 1)] = 1.0 - c.dt * c.drag / c.mass;
        d.fu[(1, 0)] = c.dt / c.mass;
        d.l.lx[0] = c.q * (x[0] - p[0]);
        d.lp[0] = -c.q * (x[0] - p[0]);
        d.l.lu[0] = c.r * u[0];
        d.l.lxx[(0, 0)] = c.q;
        d.lxp[(0, 0)] = -c.q;
        d.lpp[(0, 0)] = c.q;
        d.l.luu[(0, 0)] = c.r;
    }
}

/// Section 5: the target chosen by a bounded parameter-update node.
fn choose_the_target() -> Result<(), Box<dyn Error>> {
    // y = (s, v, s*): one bounded update node chooses the target s* ∈ [0.5, 0.8], 60 hold nodes
    // keep it. Staying near the start is cheapest, so the optimum is the lower bound; the guess
    // u = 0 lies outside the box and the box solver projects it in first.
    let hold: Arc<dyn ActionModel> = Arc::new(HoldNode::new(Arc::new(CartToTarget { cart: Cart::new(0.0) })));
    let choose: Arc<dyn ActionModel> = Arc::new(
        ParameterUpdateNode::new(Arc::new(VectorState::new(2)), 1, ParameterUpdate::Assign(vec![0]))?
            .with_bounds(ControlBounds::new(DVector::from_element(1, 0.5), DVector::from_element(1, 0.8))?)?,
    );
    let mut running = vec![choose];
    running.extend(std::iter::repeat_n(hold.clone(), 60));
    let problem = ShootingProblem::new(DVector::from_vec(vec![0.0, 0.0, 0.0]), running, hold)?;
    let mut solver = DdpSolver::box_fddp(problem);
    let status = solver.solve(SolveArgs::cold().max_iter(100))?;
    let target = solver.xs()[1][2];
    println!("augmented cart: {status:?}, chose s* = {target:.3} (bounds [0.5, 0.8])");
    assert!((0.5..=0.8).contains(&target));
    Ok(())
}

pub fn main() -> Result<(), Box<dyn Error>> {
    check_the_cart()?;
    let (mut solver, model) = solve_the_cart()?;
    run_mpc_cycles(&mut solver, &model)?;
    choose_the_target()
}
