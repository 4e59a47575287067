//! Table I of the paper (the `quadruped bench` command) — one DDP iteration of each OCP on the paper's setup.

use crate::mpc::{Mpc, MpcSettings, OcpKind, Scenario};
use crate::planning::BaseVelocity;
use ocp_solvers::{SolveArgs, Solver};
use serde::Serialize;
use std::time::Instant;

/// One row of Table I.
#[derive(Debug, Clone, Serialize)]
pub struct BenchRow {
    /// OCP name.
    pub ocp: &'static str,
    /// Nodes of the horizon (force, step and time nodes).
    pub nodes: usize,
    /// State size of the (augmented) problem.
    pub nx: usize,
    /// Solver used.
    pub solver: &'static str,
    /// Number of timed iterations.
    pub trials: usize,
    /// Mean time of one iteration (ms).
    pub mean_ms: f64,
    /// Fastest iteration (ms).
    pub min_ms: f64,
    /// Slowest iteration (ms).
    pub max_ms: f64,
}

/// Times `trials` single DDP iterations of `kind` on the Table I scenario (trot, 16 force nodes
/// of 0.02 s, vx* = 0.3 m/s), warm-started as in an MPC cycle: one full MPC cycle is solved first,
/// then the gait rolls by one node, the horizon is shifted in place and one iteration is timed
/// repeatedly from that cycle's shifted warm start.
pub fn bench_ocp(kind: OcpKind, trials: usize) -> Result<BenchRow, Box<dyn std::error::Error>> {
    let sc = Scenario::table_one(0.3)?;
    let mut mpc = Mpc::new(MpcSettings::new(kind))?;
    mpc.solve(&sc.input())?;
    // the next cycle: gait rolled by one node, horizon shifted in place, shifted warm start
    let mut gait = sc.gait.clone();
    gait.roll();
    let next = Scenario::new(gait, 16, 0.02, [0.3, 0.0], BaseVelocity::new(0.3, 0.0, 0.0))?;
    mpc.prepare(&next.input())?;
    let (solver, xs, us) = mpc.prepared().ok_or("bench: the MPC did not prepare the timed cycle")?;
    let solver_name = if kind == OcpKind::DtOptim { "box-fddp" } else { "fddp" };
    solver.solve(SolveArgs::from_guess(xs, us).max_iter(1))?;
    let mut times = Vec::with_capacity(trials);
    for _ in 0..trials {
        let t = Instant::now();
        std::hint::black_box(solver.solve(SolveArgs::from_guess(xs, us).max_iter(1))?);
        times.push(t.elapsed().as_secs_f64() * 1e3);
    }
    let mean = times.iter().sum::<f64>() / trials.max(1) as f64;
    Ok(BenchRow {
        ocp: kind.name(),
        nodes: solver.problem().horizon(),
        nx: solver.problem().nx(),
        solver: solver_name,
        trials,
        mean_ms: mean,
        min_ms: times.iter().copied().fold(f64::INFINITY, f64::min),
        max_ms: times.iter().copied().fold(0.0, f64::max),
    })
}
