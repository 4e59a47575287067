//! `quadruped`: the Solo-12 study's command line.

use clap::{Parser, Subcommand, ValueEnum};
use quadruped::cli::args::{
    RampArg, Real, Whole, GRID, LINEAR_VELOCITY, PUSH_DURATION, PUSH_FORCE, TRIALS, WALK_DURATION, YAW_RATE,
};
use quadruped::mpc::OcpKind;
use quadruped::sim::SimKind;
use quadruped::study::{bench_ocp, Ramp, RegionSettings, Success};
use std::io::IsTerminal as _;
use std::path::PathBuf;
use std::process::ExitCode;

/// `println!` for the results: a reader that closed the pipe early (`quadruped bench --json |
/// head -1`) is not an error, and the rest of the command (its files and plots) still runs; any
/// other write error is returned.
macro_rules! say {
    ($($arg:tt)*) => {{
        use std::io::Write;
        match writeln!(std::io::stdout().lock(), $($arg)*) {
            Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => {}
            r => r?,
        }
    }};
}

#[derive(Parser)]
#[command(name = "quadruped", about = "Solo-12 predictive-control study (Corbères et al., ICRA 2021)")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum RegionAction {
    /// Joins the part files of a sharded sweep (all N of them, any order) into the CSVs, PNGs and
    /// counts of the unsharded run.
    Merge {
        /// The part files, region.part-K-of-N.jsonl.
        #[arg(required = true)]
        parts: Vec<PathBuf>,
        /// Output folder.
        #[arg(long, default_value = "out/region")]
        out: PathBuf,
        /// Print `[{"ocp", "plane", "grid", "viable", "total"}]` instead of text.
        #[arg(long)]
        json: bool,
    },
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

#[derive(Clone, Copy, ValueEnum)]
enum OneOcp {
    Linear,
    Nonlinear,
    Footstep,
    DtOptim,
}

#[derive(Clone, Copy, ValueEnum)]
enum GaitArg {
    /// Diagonal pairs, period 0.32 s (the paper's gait).
    Trot,
    /// One foot at a time, period 0.64 s.
    Walk,
    /// Lateral pairs, period 0.24 s, feet 5 cm from the midline.
    Pace,
    /// Front and hind pairs, period 0.24 s, feet 8 cm before and behind the centre.
    Bound,
}

#[derive(Clone, Copy, ValueEnum)]
enum PlaneArg {
    VxVy,
    VxWz,
    Both,
}

#[derive(Clone, Copy, ValueEnum)]
enum SimArg {
    /// The built-in simulator (the default; needs nothing else).
    Builtin,
    /// MuJoCo 3.17.0 (a build with `--features mujoco`, after `eval "$(scripts/mujoco_setup.sh)"`).
    Mujoco,
}

impl SimArg {
    fn kind(self) -> SimKind {
        match self {
            SimArg::Builtin => SimKind::Builtin,
            SimArg::Mujoco => SimKind::Mujoco,
        }
    }
}

#[derive(Clone, Copy, ValueEnum)]
enum SuccessArg {
    /// This project's: the robot does not fall and its mean velocity over the steady window is
    /// within 0.1 m/s and 0.2 rad/s of the command (the default).
    Strict,
    /// The original code's: the run reaches its last tick (no fall, no controller failure); the
    /// velocity is not checked.
    Original,
}

impl SuccessArg {
    fn success(self) -> Success {
        match self {
            SuccessArg::Strict => Success::Strict,
            SuccessArg::Original => Success::Original,
        }
    }
}

#[derive(Clone, Copy, ValueEnum)]
enum PushOcp {
    Footstep,
    DtOptim,
    All,
}

#[derive(Subcommand)]
enum Command {
    /// Walk in the built-in simulator or MuJoCo (closed loop: gait, footsteps, MPC, WBC); prints a
    /// summary, writes a CSV log, summary.json and four plots to --out.
    Walk {
        /// Which OCP the MPC solves.
        #[arg(long, value_enum, default_value = "footstep")]
        ocp: OneOcp,
        /// Which simulator.
        #[arg(long, value_enum, default_value = "builtin")]
        sim: SimArg,
        #[arg(long, default_value_t = 0.3, allow_negative_numbers = true, value_parser = Real(LINEAR_VELOCITY),
              help = LINEAR_VELOCITY.help("Forward velocity command"))]
        vx: f64,
        #[arg(long, default_value_t = 0.0, allow_negative_numbers = true, value_parser = Real(LINEAR_VELOCITY),
              help = LINEAR_VELOCITY.help("Lateral velocity command"))]
        vy: f64,
        #[arg(long, default_value_t = 0.0, allow_negative_numbers = true, value_parser = Real(YAW_RATE),
              help = YAW_RATE.help("Yaw-rate command"))]
        wz: f64,
        /// Gait.
        #[arg(long, value_enum, default_value = "trot")]
        gait: GaitArg,
        #[arg(long, default_value_t = 10.0, allow_negative_numbers = true, value_parser = Real(WALK_DURATION),
              help = WALK_DURATION.help("Simulated seconds"))]
        duration: f64,
        /// Output folder.
        #[arg(long, default_value = "out/walk")]
        out: PathBuf,
        /// Print the summary as JSON.
        #[arg(long)]
        json: bool,
    },
    /// Table I: time one DDP iteration of each OCP (16 force nodes, dt 0.02 s, trot, vx* = 0.3 m/s).
    Bench {
        /// Which OCP.
        #[arg(long, value_enum, default_value = "all")]
        ocp: OcpArg,
        #[arg(long, default_value_t = 5000, allow_negative_numbers = true, value_parser = Whole(TRIALS), help = TRIALS.help("Number of timed iterations"))]
        trials: u64,
        /// Print one JSON object per OCP instead of a table.
        #[arg(long)]
        json: bool,
    },
    /// §IX-A: force RMSE between the linear DDP OCP (cone penalty) and the convex-MPC QP (hard
    /// friction cone, clarabel) on the same horizon.
    QpCompare {
        #[arg(long, default_value_t = 0.3, allow_negative_numbers = true, value_parser = Real(LINEAR_VELOCITY),
              help = LINEAR_VELOCITY.help("Commanded forward velocity"))]
        vx: f64,
        /// Print a JSON object instead of text.
        #[arg(long)]
        json: bool,
    },
    /// Figs. 3–4: the viable operating region over a grid of velocity commands (parallel runs);
    /// writes region_vx-vy.csv and .png, region_vx-wz.csv and .png (the planes chosen) to --out.
    /// With --shard K/N, runs one deterministic part and writes it as region.part-K-of-N.jsonl;
    /// `region merge` joins the parts into the files of the unsharded run, byte for byte.
    #[command(args_conflicts_with_subcommands = true)]
    Region {
        #[command(subcommand)]
        action: Option<RegionAction>,
        /// Which plane of commands.
        #[arg(long, value_enum, default_value = "both")]
        plane: PlaneArg,
        /// Which OCP.
        #[arg(long, value_enum, default_value = "all")]
        ocp: OcpArg,
        /// Which simulator.
        #[arg(long, value_enum, default_value = "builtin")]
        sim: SimArg,
        #[arg(long, default_value_t = 29, allow_negative_numbers = true, value_parser = Whole(GRID),
              help = GRID.help("Points per axis (the original: 29)"))]
        grid: u64,
        /// Output folder.
        #[arg(long, default_value = "out/region")]
        out: PathBuf,
        /// Print `[{"ocp", "plane", "grid", "viable", "total"}]` instead of text.
        #[arg(long)]
        json: bool,
        /// Run only part K of N (1 ≤ K ≤ N) of the sweep: the cells whose index in the sweep's
        /// order is K − 1 modulo N.
        #[arg(long, value_name = "K/N")]
        shard: Option<String>,
        /// Which test makes a cell viable (the counts, the figures, the CSVs' viable column).
        #[arg(long, value_enum, default_value = "strict")]
        success: SuccessArg,
        #[arg(long, default_value = "default", value_parser = RampArg, value_name = "default|original|M/S²",
              help = RampArg::help())]
        ramp: Ramp,
    },
    /// Figs. 5–6: a lateral push while trotting in place; plots of base angles, velocities and the
    /// stance diagram, and the largest push each controller survives (bisection).
    Perturb {
        /// Which controller.
        #[arg(long, value_enum, default_value = "all")]
        ocp: PushOcp,
        /// Which simulator.
        #[arg(long, value_enum, default_value = "builtin")]
        sim: SimArg,
        #[arg(long, default_value_t = -165.0, allow_negative_numbers = true, value_parser = Real(PUSH_FORCE),
              help = PUSH_FORCE.help("Lateral force on the base, base frame"))]
        force: f64,
        #[arg(long, default_value_t = 0.011, allow_negative_numbers = true, value_parser = Real(PUSH_DURATION),
              help = PUSH_DURATION.help("Push duration"))]
        duration: f64,
        /// Output folder.
        #[arg(long, default_value = "out/perturb")]
        out: PathBuf,
        /// Print JSON instead of text.
        #[arg(long)]
        json: bool,
    },
    /// The whole study (Table I, QP comparison, both regions for the four OCPs, the push) with
    /// DIR/report.md.
    Study {
        /// Output folder of the report and its figures.
        #[arg(long, default_value = "out/study")]
        out: PathBuf,
        /// Coarse version (3×3 grids, few trials): a smoke test.
        #[arg(long)]
        quick: bool,
        /// The simulator of the closed-loop runs (regions, pushes).
        #[arg(long, value_enum, default_value = "builtin")]
        sim: SimArg,
        /// Which test the region figures and the CSVs' viable column follow (the report counts both).
        #[arg(long, value_enum, default_value = "strict")]
        success: SuccessArg,
        #[arg(long, default_value = "default", value_parser = RampArg, value_name = "default|original|M/S²",
              help = RampArg::help())]
        ramp: Ramp,
    },
}

type Res = Result<(), Box<dyn std::error::Error>>;

fn run(cli: Cli) -> Res {
    // progress bars only where someone watches: never on a pipe, a file or in the tests
    let progress = std::io::stderr().is_terminal();
    match cli.command {
        Command::Walk { ocp, sim, vx, vy, wz, gait, duration, out, json } => {
            run_walk(ocp, sim.kind(), [vx, vy, wz], gait, duration, out, json, progress)
        }
        Command::Bench { ocp, trials, json } => run_bench(ocp, trials, json),
        Command::QpCompare { vx, json } => run_qp_compare(vx, json),
        Command::Region { action: Some(RegionAction::Merge { parts, out, json }), .. } => {
            run_region_merge(&parts, out, json)
        }
        Command::Region { action: None, plane, ocp, sim, grid, out, json, shard, success, ramp } => {
            let settings = RegionSettings {
                grid: grid as usize,
                simulator: sim.kind(),
                success: success.success(),
                ..RegionSettings::default()
            };
            run_region(plane, ocp, settings.with_ramp(ramp), out, json, shard.as_deref(), progress)
        }
        Command::Perturb { ocp, sim, force, duration, out, json } => {
            run_perturb(ocp, sim.kind(), force, duration, out, json, progress)
        }
        Command::Study { out, quick, sim, success, ramp } => {
            use quadruped::cli::study::{study, StudyOptions};
            // the study prints its stages on stderr in any case: a 20-minute run logs where it is
            let opts = StudyOptions { out: out.clone(), quick, sim: sim.kind(), success: success.success(), ramp };
            study(&opts, true)?;
            say!("report: {}/report.md", out.display());
            Ok(())
        }
    }
}

fn run_walk(
    ocp: OneOcp,
    sim: SimKind,
    [vx, vy, wz]: [f64; 3],
    gait: GaitArg,
    duration: f64,
    out: PathBuf,
    json: bool,
    progress: bool,
) -> Res {
    use quadruped::cli::walk::{walk, WalkOptions};
    use quadruped::closed_loop::GaitPreset;
    let ocp = match ocp {
        OneOcp::Linear => OcpKind::Linear,
        OneOcp::Nonlinear => OcpKind::NonLinear,
        OneOcp::Footstep => OcpKind::Footstep,
        OneOcp::DtOptim => OcpKind::DtOptim,
    };
    let gait = match gait {
        GaitArg::Trot => GaitPreset::Trot,
        GaitArg::Walk => GaitPreset::Walk,
        GaitArg::Pace => GaitPreset::Pace,
        GaitArg::Bound => GaitPreset::Bound,
    };
    let opts = WalkOptions { ocp, gait, command: [vx, vy, wz], duration, out: out.clone(), sim };
    let s = walk(&opts, progress)?;
    if json {
        say!("{}", serde_json::to_string(&s)?);
    } else {
        say!(
            "{} OCP, {} at ({:.2}, {:.2}, {:.2}) in {}: {} {:.2} s; {}; MPC {:.3} ms mean, {:.3} ms max; WBC {:.4} ms mean; wall {:.1} s",
            s.ocp,
            s.gait,
            s.command[0],
            s.command[1],
            s.command[2],
            s.sim,
            if s.fell { "FELL after" } else { "did not fall in" },
            s.duration_s,
            if s.vel_err_mean.is_finite() {
                format!(
                    "mean |v − v_cmd| {:.3} m/s, |ωz − ωz_cmd| {:.3} rad/s",
                    s.vel_err_mean, s.yaw_rate_err_mean
                )
            } else {
                "no tracking error: the run ended before the ramp and 0.5 s of settling were over".to_string()
            },
            s.mpc_ms_mean,
            s.mpc_ms_max,
            s.wbc_ms_mean,
            s.wall_s
        );
        if let Some(f) = &s.failure {
            say!("the controller stopped the run: {f}");
        }
        let d = out.display();
        say!("log: {d}/walk.csv, summary: {d}/summary.json");
        say!("plots: {d}/velocity.png, {d}/orientation.png, {d}/feet.png, {d}/forces.png");
    }
    Ok(())
}

fn run_bench(ocp: OcpArg, trials: u64, json: bool) -> Res {
    if !json {
        say!(
            "{:<10} {:>6} {:>4} {:>9} {:>7} {:>10} {:>10} {:>10}",
            "ocp",
            "nodes",
            "nx",
            "solver",
            "trials",
            "mean ms",
            "min ms",
            "max ms"
        );
    }
    for kind in ocp.kinds() {
        let row = bench_ocp(kind, trials as usize)?;
        if json {
            say!("{}", serde_json::to_string(&row)?);
        } else {
            say!(
                "{:<10} {:>6} {:>4} {:>9} {:>7} {:>10.4} {:>10.4} {:>10.4}",
                row.ocp,
                row.nodes,
                row.nx,
                row.solver,
                row.trials,
                row.mean_ms,
                row.min_ms,
                row.max_ms
            );
        }
    }
    Ok(())
}

fn run_qp_compare(vx: f64, json: bool) -> Res {
    let c = quadruped::baseline::compare_with_ddp(vx)?;
    if json {
        say!("{}", serde_json::to_string(&c)?);
    } else {
        say!(
            "vx = {:.3} m/s, {} nodes: force RMSE DDP vs QP = {:.3e} N (max {:.3e} N), DDP iterations {}",
            c.vx,
            c.nodes,
            c.rmse_n,
            c.max_abs_n,
            c.ddp_iters
        );
    }
    Ok(())
}

fn run_region(
    plane: PlaneArg,
    ocp: OcpArg,
    settings: RegionSettings,
    out: PathBuf,
    json: bool,
    shard: Option<&str>,
    progress: bool,
) -> Res {
    use quadruped::cli::region::{region, region_shard, RegionOptions};
    use quadruped::study::{Plane, Shard};
    let planes = match plane {
        PlaneArg::VxVy => vec![Plane::VxVy],
        PlaneArg::VxWz => vec![Plane::VxWz],
        PlaneArg::Both => Plane::ALL.to_vec(),
    };
    let grid = settings.grid as u64;
    let opts = RegionOptions { planes, ocps: ocp.kinds(), settings, out: out.clone() };
    if let Some(shard) = shard {
        let file = region_shard(&opts, Shard::parse(shard)?, progress)?;
        say!("part: {}", file.display());
        return Ok(());
    }
    let r = region(&opts, progress)?;
    if json {
        say!("{}", serde_json::to_string(&r.counts)?);
    } else {
        say_counts(&r.counts, r.success)?;
        for (k, w) in opts.ocps.iter().zip(&r.wall_s) {
            say!("{:<10} {} runs in {w:.1} s", k.name(), grid * grid * opts.planes.len() as u64);
        }
        let list = |ext: &str| {
            let files = r.files.iter().filter(|f| f.extension().is_some_and(|e| e == ext));
            files.map(|f| f.display().to_string()).collect::<Vec<_>>().join(", ")
        };
        say!("cells: {}; plots: {}", list("csv"), list("png"));
    }
    Ok(())
}

/// One line per count; the strict test's lines as they always were, the original test's saying so.
fn say_counts(counts: &[quadruped::study::RegionCount], success: Success) -> Res {
    let test = if success == Success::Original { " (original test: reached the last tick)" } else { "" };
    for c in counts {
        say!("{:<10} {}: {} / {} viable{test}", c.ocp, c.plane, c.viable, c.total);
    }
    Ok(())
}

fn run_region_merge(parts: &[PathBuf], out: PathBuf, json: bool) -> Res {
    let r = quadruped::cli::region::region_merge(parts, &out)?;
    if json {
        say!("{}", serde_json::to_string(&r.counts)?);
    } else {
        say_counts(&r.counts, r.success)?;
        let files = r.files.iter().map(|f| f.display().to_string()).collect::<Vec<_>>();
        say!("files: {}", files.join(", "));
    }
    Ok(())
}

fn run_perturb(ocp: PushOcp, sim: SimKind, force: f64, duration: f64, out: PathBuf, json: bool, progress: bool) -> Res {
    use quadruped::cli::perturb::perturb_all;
    use quadruped::study::PerturbSettings;
    let ocps = match ocp {
        PushOcp::Footstep => vec![OcpKind::Footstep],
        PushOcp::DtOptim => vec![OcpKind::DtOptim],
        PushOcp::All => vec![OcpKind::Footstep, OcpKind::DtOptim],
    };
    let settings = PerturbSettings { force, duration, simulator: sim, ..PerturbSettings::default() };
    let spinner = spinner(progress, "perturb: the push and the bisection of the largest push survived");
    let runs = perturb_all(&ocps, &settings, &out)?;
    spinner.finish_and_clear();
    if json {
        say!("{}", serde_json::to_string(&runs)?);
    } else {
        for r in &runs {
            say!(
                "{:<10} push {force:.0} N × {:.0} ms: {}; peak |vy| {:.3} m/s; longest stance after the push {:.3} s (nominal {:.3}); largest push survived {:.0} ± {:.0} N (Δv {:.2} m/s)",
                r.ocp,
                duration * 1e3,
                if r.fell { "FELL" } else { "recovered" },
                r.peak_lateral_velocity,
                r.longest_stance_after_push,
                r.nominal_stance,
                r.max_survived,
                r.resolution,
                r.max_survived_dv
            );
        }
        let d = out.display();
        say!("plots: {d}/perturb_angles.png, {d}/perturb_velocity.png, {d}/perturb_stance.png");
    }
    Ok(())
}

/// A spinner with `message` on stderr while a run without a known length goes on; hidden unless
/// `show`.
fn spinner(show: bool, message: &'static str) -> indicatif::ProgressBar {
    if !show {
        return indicatif::ProgressBar::hidden();
    }
    let s = indicatif::ProgressBar::new_spinner().with_message(message);
    s.enable_steady_tick(std::time::Duration::from_millis(120));
    s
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
