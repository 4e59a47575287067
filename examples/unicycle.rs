//! Builds a unicycle problem, checks its derivatives, solves it with FDDP (verbose table), then
//! runs a few MPC cycles warm-started from the shifted solution.
//!
//! `cargo run --release --example unicycle`

use ocp::core::{check_action_model, ActionModel, CheckOptions, DVector, ShootingProblem};
use ocp::models::Unicycle;
use ocp::solvers::{DdpSolver, SolveArgs, Solver, VerboseCallback};
use std::sync::Arc;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    // 1. A model, shared by every node of a 100-node horizon.
    let model: Arc<dyn ActionModel> = Arc::new(Unicycle::new());
    let report = check_action_model(model.as_ref(), &[0.3, -0.2, 0.5], &[0.4, 0.1], &CheckOptions::default())?;
    println!("{report}");
    let x0 = DVector::from_vec(vec![-1.0, -1.0, 1.0]);
    let problem = ShootingProblem::new(x0, vec![model.clone(); 100], model.clone())?;

    // 2. Solve from a cold start.
    let mut solver = DdpSolver::fddp(problem);
    solver.add_callback(Box::new(VerboseCallback::default()));
    let status = solver.solve(SolveArgs::cold().max_iter(100))?;
    let xt = solver.xs().last().expect("horizon is not empty");
    println!(
        "{status:?} after {} iterations: cost {:.6}, final state ({:.4}, {:.4}, {:.4})",
        solver.iterations(),
        solver.cost(),
        xt[0],
        xt[1],
        xt[2]
    );
    solver.take_callbacks();

    // 3. MPC: apply the first control, shift the horizon, warm-start with the shifted guess.
    for cycle in 0..5 {
        let x1 = solver.xs()[1].clone();
        let mut xs = solver.xs()[1..].to_vec();
        xs.push(xs.last().expect("non-empty").clone());
        let mut us = solver.us()[1..].to_vec();
        us.push(us.last().expect("non-empty").clone());
        solver.problem_mut().circular_append(model.clone())?;
        solver.problem_mut().set_x0(x1.as_slice())?;
        let status = solver.solve(SolveArgs::from_guess(&xs, &us).max_iter(10))?;
        println!("MPC cycle {cycle}: {status:?} in {} iterations, cost {:.6}", solver.iterations(), solver.cost());
    }
    Ok(())
}
