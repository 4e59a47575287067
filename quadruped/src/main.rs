//! `quadruped`: the Solo-12 study's command line.

use clap::{Parser, Subcommand, ValueEnum};
use quadruped::cli::bench::bench_ocp;
use quadruped::mpc::OcpKind;
use std::process::ExitCode;

#[derive(Parser)]
#[command(name = "quadruped", about = "Solo-12 predictive-control study (Corbères et al., ICRA 2021)")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Clone, Copy, ValueEnum)]
enum OcpArg {
    Linear,
    Nonlinear,
    Footstep,
    DtOptim,
    All,
}

impl OcpArg {
    fn kinds(self) -> Vec<OcpKind> {
        match self {
            OcpArg::Linear => vec![OcpKind::Linear],
            OcpArg::Nonlinear => vec![OcpKind::NonLinear],
            OcpArg::Footstep => vec![OcpKind::Footstep],
            OcpArg::DtOptim => vec![OcpKind::DtOptim],
            OcpArg::All => OcpKind::ALL.to_vec(),
        }
    }
}

#[derive(Subcommand)]
enum Command {
    /// Table I: time one DDP iteration of each OCP (16 force nodes, dt 0.02 s, trot, vx* = 0.3 m/s).
    Bench {
        /// Which OCP.
        #[arg(long, value_enum, default_value = "all")]
        ocp: OcpArg,
        /// Number of timed iterations.
        #[arg(long, default_value_t = 5000, value_parser = clap::value_parser!(u64).range(1..))]
        trials: u64,
        /// Print one JSON object per OCP instead of a table.
        #[arg(long)]
        json: bool,
    },
    /// §IX-A: force RMSE between the linear DDP OCP (cone penalty) and the convex-MPC QP (hard
    /// friction cone, clarabel) on the same horizon.
    QpCompare {
        /// Commanded forward velocity (m/s).
        #[arg(long, default_value_t = 0.3, allow_negative_numbers = true)]
        vx: f64,
        /// Print a JSON object instead of text.
        #[arg(long)]
        json: bool,
    },
}

fn run(cli: Cli) -> Result<(), Box<dyn std::error::Error>> {
    match cli.command {
        Command::Bench { ocp, trials, json } => {
            if !json {
                println!(
                    "{:<10} {:>6} {:>4} {:>9} {:>7} {:>10} {:>10} {:>10}",
                    "ocp", "nodes", "nx", "solver", "trials", "mean ms", "min ms", "max ms"
                );
            }
            for kind in ocp.kinds() {
                let row = bench_ocp(kind, trials as usize)?;
                if json {
                    println!("{}", serde_json::to_string(&row)?);
                } else {
                    println!(
                        "{:<10} {:>6} {:>4} {:>9} {:>7} {:>10.4} {:>10.4} {:>10.4}",
                        row.ocp, row.nodes, row.nx, row.solver, row.trials, row.mean_ms, row.min_ms, row.max_ms
                    );
                }
            }
        }
        Command::QpCompare { vx, json } => {
            if !vx.is_finite() {
                return Err(format!("--vx must be finite, got {vx}").into());
            }
            let c = quadruped::baseline::compare_with_ddp(vx)?;
            if json {
                println!("{}", serde_json::to_string(&c)?);
            } else {
                println!(
                    "vx = {:.3} m/s, {} nodes: force RMSE DDP vs QP = {:.3e} N (max {:.3e} N), DDP iterations {}",
                    c.vx, c.nodes, c.rmse_n, c.max_abs_n, c.ddp_iters
                );
            }
        }
    }
    Ok(())
}

fn main() -> ExitCode {
    match run(Cli::parse()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}
