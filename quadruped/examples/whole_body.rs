//! Whole-body trot and jump of Solo-12 on the full rigid-body dynamics: Crocoddyl's quadruped gait
//! example (`quadrupedal_gaits_fwddyn.py`, 3.2.1) built with `ocp_models::multibody_ocp` and
//! solved by FDDP or box-FDDP. Prints the solver's verbose log and a summary per gait, writes the
//! trajectory (CSV), plots of the base, the feet and the torques, and `summary.json`.
//!
//! ```text
//! cargo run --release -p quadruped --example whole_body -- [--gait trot|jump|both]
//!     [--solver fddp|box-fddp] [--torque-limit NM] [--repeat N] [--out DIR] [--quiet]
//! ```

use clap::{Parser, ValueEnum};
use ocp_core::DVector;
use ocp_solvers::{DdpSolver, SolveArgs, SolveStatus, Solver, VerboseCallback};
use quadruped::cli::output::Outputs;
use quadruped::cli::whole_body::{file_names, write_gait};
use quadruped::whole_body::{solo12_gaits, GaitProblem, JumpParams, Trajectory, TrotParams};
use std::path::PathBuf;
use std::time::Instant;

#[derive(Clone, Copy, PartialEq, ValueEnum)]
enum Gait {
    Trot,
    Jump,
    Both,
}

#[derive(Clone, Copy, ValueEnum)]
enum SolverArg {
    Fddp,
    BoxFddp,
}

#[derive(Parser)]
#[command(about = "Whole-body Solo-12 trot and jump (Crocoddyl's quadruped gait example)")]
struct Args {
    /// Which gait to solve.
    #[arg(long, value_enum, default_value = "both")]
    gait: Gait,
    /// FDDP (Crocoddyl's example) or box-FDDP with the torque limits as control bounds.
    #[arg(long, value_enum, default_value = "fddp")]
    solver: SolverArg,
    /// Torque bounds ±NM (N·m) of the box solver; 1000 is the URDF's placeholder that
    /// Crocoddyl's model carries, the Solo-12 motors give 2.7.
    #[arg(long, default_value_t = 1000.0)]
    torque_limit: f64,
    /// Maximum iterations.
    #[arg(long, default_value_t = 100)]
    max_iter: usize,
    /// Solve this many more times from the same guess and report the median and the smallest time
    /// per iteration.
    #[arg(long, default_value_t = 0)]
    repeat: usize,
    /// Output folder.
    #[arg(long, default_value = "out/whole_body")]
    out: PathBuf,
    /// No per-iteration log.
    #[arg(long)]
    quiet: bool,
}

/// One gait's results.
struct Report {
    gait: &'static str,
    nodes: usize,
    initial_cost: f64,
    status: SolveStatus,
    iterations: usize,
    cost: f64,
    stop: f64,
    ms_per_iteration: f64,
    median_ms_per_iteration: Option<f64>,
    min_ms_per_iteration: Option<f64>,
}

fn new_solver(kind: SolverArg, gp: GaitProblem) -> DdpSolver {
    match kind {
        SolverArg::Fddp => DdpSolver::fddp(gp.problem),
        SolverArg::BoxFddp => DdpSolver::box_fddp(gp.problem),
    }
}

/// Builds, solves and reports one gait; returns its trajectory too.
fn run(args: &Args, gait: &'static str) -> Result<(Report, Trajectory), Box<dyn std::error::Error>> {
    let builder = solo12_gaits(args.torque_limit)?;
    let build = || match gait {
        "trot" => builder.trot(TrotParams::default()),
        _ => builder.jump(JumpParams::default()),
    };
    let mut gp = build()?;
    let (nodes, us0) = (gp.nodes.clone(), gp.initial_controls.clone());
    let xs0: Vec<DVector<f64>> = vec![gp.problem.x0().clone(); gp.problem.horizon() + 1];
    let initial_cost = gp.problem.calc(&xs0, &us0)?;
    println!("== {gait}: {} running nodes + terminal, initial cost {initial_cost:.12e}", gp.problem.horizon());
    let mut solver = new_solver(args.solver, gp);
    if !args.quiet {
        solver.add_callback(Box::new(VerboseCallback::default()));
    }
    let guess = || SolveArgs::from_guess(&xs0, &us0).max_iter(args.max_iter);
    let start = Instant::now();
    let status = solver.solve(guess())?;
    let elapsed = start.elapsed().as_secs_f64();
    // Crocoddyl's count: the index of the converged iteration, so iterations run = count + 1.
    let run_iterations = if status.converged() { solver.iterations() + 1 } else { solver.iterations() };
    let mut per_iteration = Vec::new();
    solver.take_callbacks();
    for _ in 0..args.repeat {
        let t = Instant::now();
        solver.solve(guess())?;
        per_iteration.push(t.elapsed().as_secs_f64() / run_iterations as f64);
    }
    per_iteration.sort_by(f64::total_cmp);
    let report = Report {
        gait,
        nodes: nodes.len(),
        initial_cost,
        status,
        iterations: solver.iterations(),
        cost: solver.cost(),
        stop: solver.stop(),
        ms_per_iteration: 1e3 * elapsed / run_iterations as f64,
        median_ms_per_iteration: per_iteration.get(per_iteration.len() / 2).map(|s| 1e3 * s),
        min_ms_per_iteration: per_iteration.first().map(|s| 1e3 * s),
    };
    let tr = Trajectory::new(&builder, &nodes, solver.xs(), solver.us())?;
    Ok((report, tr))
}

fn summary_json(r: &Report) -> serde_json::Value {
    serde_json::json!({
        "gait": r.gait,
        "nodes": r.nodes,
        "initial_cost": r.initial_cost,
        "status": format!("{:?}", r.status),
        "iterations": r.iterations,
        "cost": r.cost,
        "stop": r.stop,
        "ms_per_iteration_first_solve": r.ms_per_iteration,
        "median_ms_per_iteration": r.median_ms_per_iteration,
        "min_ms_per_iteration": r.min_ms_per_iteration,
    })
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args = Args::parse();
    if !(args.torque_limit.is_finite() && args.torque_limit > 0.0) {
        return Err(format!("--torque-limit must be a positive number of N·m, got {}", args.torque_limit).into());
    }
    let gaits: Vec<&'static str> = match args.gait {
        Gait::Trot => vec!["trot"],
        Gait::Jump => vec!["jump"],
        Gait::Both => vec!["trot", "jump"],
    };
    let mut names: Vec<String> = gaits.iter().flat_map(|g| file_names(g)).collect();
    names.push("summary.json".into());
    std::fs::create_dir_all(&args.out)?;
    let name_refs: Vec<&str> = names.iter().map(String::as_str).collect();
    let mut out = Outputs::prepare(&args.out, &name_refs)?;
    let mut summaries = Vec::new();
    for gait in gaits {
        let (r, tr) = run(&args, gait)?;
        let timing = match r.median_ms_per_iteration {
            Some(m) => format!(
                "{m:.3} ms/iteration (median of {} solves; fastest {:.3})",
                args.repeat,
                r.min_ms_per_iteration.unwrap_or(m)
            ),
            None => format!("{:.3} ms/iteration (first solve)", r.ms_per_iteration),
        };
        println!(
            "== {gait}: {:?} after {} iterations (Crocoddyl's count), cost {:.12e}, stop {:.3e}, {timing}",
            r.status, r.iterations, r.cost, r.stop
        );
        write_gait(&mut out, gait, &tr)?;
        summaries.push(summary_json(&r));
    }
    out.write("summary.json", serde_json::to_string_pretty(&summaries)?.as_bytes())?;
    for path in out.commit()? {
        println!("wrote {}", path.display());
    }
    Ok(())
}
