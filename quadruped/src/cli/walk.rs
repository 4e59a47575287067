//! `quadruped walk`: one closed-loop run in the built-in simulator, with a progress bar, a human
//! summary (or JSON), a CSV log and PNG plots written atomically to the output folder.

use super::args::{LINEAR_VELOCITY, WALK_DURATION, YAW_RATE};
use super::output::Outputs;
use super::plots::{write_plots, WalkTrace};
use crate::closed_loop::{base_motion, run_observed, GaitPreset, LoopMetrics, LoopSample};
use crate::mpc::OcpKind;
use crate::planning::BaseVelocity;
use crate::sim::{SimKind, MUJOCO_MISSING};
use serde::Serialize;
use std::fmt::Write as _;
use std::path::PathBuf;
use std::time::Instant;

/// What `walk` runs.
#[derive(Debug, Clone)]
pub struct WalkOptions {
    /// The OCP.
    pub ocp: OcpKind,
    /// The gait, with the settings it walks with.
    pub gait: GaitPreset,
    /// Command after the ramp `(vx, vy, ωz)`.
    pub command: [f64; 3],
    /// Simulated seconds.
    pub duration: f64,
    /// Output folder (created if missing).
    pub out: PathBuf,
    /// The simulator.
    pub sim: SimKind,
}

/// The summary (also the `--json` output).
#[derive(Debug, Clone, Serialize)]
pub struct WalkSummary {
    /// OCP name.
    pub ocp: &'static str,
    /// Simulator name (`builtin` or `mujoco`).
    pub sim: &'static str,
    /// Gait name.
    pub gait: &'static str,
    /// Command `(vx, vy, ωz)`.
    pub command: [f64; 3],
    /// Simulated time reached (s).
    pub duration_s: f64,
    /// Whether the robot fell (or the controller failed).
    pub fell: bool,
    /// Why the controller stopped early, if it did (e.g. an infeasible whole-body QP).
    pub failure: Option<String>,
    /// Mean |v − v_cmd| after the ramp (m/s), horizontal base velocity.
    pub vel_err_mean: f64,
    /// Mean |ω_z − ω_z,cmd| after the ramp (rad/s).
    pub yaw_rate_err_mean: f64,
    /// Mean base velocity `(vx, vy, ωz)` after the ramp, heading frame (m/s, rad/s).
    pub velocity_mean: [f64; 3],
    /// Mean MPC cycle (ms).
    pub mpc_ms_mean: f64,
    /// Largest MPC cycle (ms).
    pub mpc_ms_max: f64,
    /// Mean WBC tick (ms).
    pub wbc_ms_mean: f64,
    /// Wall time (s).
    pub wall_s: f64,
}

/// The files `walk` writes into its output folder.
pub const WALK_FILES: [&str; 6] =
    ["walk.csv", "summary.json", "velocity.png", "orientation.png", "feet.png", "forces.png"];

const CSV_EVERY: usize = 10;

fn csv_header() -> String {
    let mut h = String::from("time,x,y,z,qx,qy,qz,qw,vx,vy,vz,wx,wy,wz");
    for leg in ["FL", "FR", "HL", "HR"] {
        for j in ["HAA", "HFE", "KFE"] {
            let _ = write!(h, ",q_{leg}_{j}");
        }
    }
    for leg in ["FL", "FR", "HL", "HR"] {
        for j in ["HAA", "HFE", "KFE"] {
            let _ = write!(h, ",dq_{leg}_{j}");
        }
    }
    for leg in ["FL", "FR", "HL", "HR"] {
        for j in ["HAA", "HFE", "KFE"] {
            let _ = write!(h, ",tau_{leg}_{j}");
        }
    }
    for leg in ["FL", "FR", "HL", "HR"] {
        let _ = write!(h, ",stance_{leg},fx_{leg},fy_{leg},fz_{leg},plan_fx_{leg},plan_fy_{leg},plan_fz_{leg}");
    }
    h.push_str(",cmd_vx,cmd_vy,cmd_wz\n");
    h
}

fn csv_row(out: &mut String, s: &LoopSample) {
    let _ = write!(out, "{:.4}", s.time);
    for v in s.q[..7].iter().chain(&s.v[..6]) {
        let _ = write!(out, ",{v:.6}");
    }
    for v in s.q[7..].iter().chain(&s.v[6..]).chain(s.tau) {
        let _ = write!(out, ",{v:.6}");
    }
    for i in 0..4 {
        let (f, p) = (s.contact_forces[i], s.planned_forces[i]);
        let _ = write!(
            out,
            ",{},{:.4},{:.4},{:.4},{:.4},{:.4},{:.4}",
            s.contacts[i] as u8, f[0], f[1], f[2], p[0], p[1], p[2]
        );
    }
    let _ = writeln!(out, ",{:.4},{:.4},{:.4}", s.command[0], s.command[1], s.command[2]);
}

/// The walk's progress bar on stderr (drawn only on a terminal), in simulated milliseconds; hidden
/// unless `show`.
fn progress_bar(show: bool, duration: f64) -> indicatif::ProgressBar {
    if !show {
        return indicatif::ProgressBar::hidden();
    }
    let bar = indicatif::ProgressBar::new((duration * 1000.0).round() as u64);
    if let Ok(style) =
        indicatif::ProgressStyle::with_template("walk [{bar:40}] {msg}, {elapsed} elapsed, about {eta} left")
    {
        bar.set_style(style.progress_chars("=> "));
    }
    bar
}

/// Runs the walk; writes `out/walk.csv`, `out/summary.json` and the plots of [`write_plots`], all
/// or none: the targets are checked before the run, and nothing is left behind on an error.
///
/// `progress` shows a progress bar on stderr when it is a terminal.
pub fn walk(opts: &WalkOptions, progress: bool) -> Result<WalkSummary, Box<dyn std::error::Error>> {
    WALK_DURATION.check("--duration", opts.duration, &opts.duration.to_string())?;
    let bounds = [("--vx", LINEAR_VELOCITY), ("--vy", LINEAR_VELOCITY), ("--wz", YAW_RATE)];
    for ((option, b), v) in bounds.into_iter().zip(opts.command) {
        b.check(option, v, &v.to_string())?;
    }
    if !opts.sim.available() {
        return Err(MUJOCO_MISSING.into());
    }
    let mut out = Outputs::prepare(&opts.out, &WALK_FILES)?;
    let command = BaseVelocity::new(opts.command[0], opts.command[1], opts.command[2]);
    let mut config = opts.gait.config(opts.ocp, command, opts.duration)?;
    config.simulator = opts.sim;
    let bar = progress_bar(progress, opts.duration);
    let mut csv = csv_header();
    let mut trace = WalkTrace::default();
    let mut k = 0usize;
    let t0 = Instant::now();
    let metrics: LoopMetrics = run_observed(&config, &mut |s| {
        if k.is_multiple_of(CSV_EVERY) {
            csv_row(&mut csv, s);
            let (rpy, vel) = base_motion(s.q, s.v);
            trace.t.push(s.time);
            trace.vel.push(vel);
            trace.cmd.push(s.command);
            trace.rpy.push(rpy);
            trace.foot_z.push(std::array::from_fn(|i| s.foot_positions[i][2]));
            trace.stance.push(s.contacts);
            trace.fz.push(std::array::from_fn(|i| s.contact_forces[i][2]));
            trace.plan_fz.push(std::array::from_fn(|i| s.planned_forces[i][2]));
        }
        k += 1;
        if k.is_multiple_of(100) {
            bar.set_position(k as u64);
            bar.set_message(format!("{:.1} of {:.1} s simulated", k as f64 * 1e-3, opts.duration));
        }
    })?;
    bar.finish_and_clear();
    let summary = WalkSummary {
        ocp: opts.ocp.name(),
        sim: opts.sim.name(),
        gait: opts.gait.name(),
        command: opts.command,
        duration_s: metrics.time,
        fell: metrics.fell,
        failure: metrics.failure.clone(),
        vel_err_mean: metrics.vel_err_mean,
        yaw_rate_err_mean: metrics.yaw_rate_err_mean,
        velocity_mean: [metrics.vx_mean, metrics.vy_mean, metrics.wz_mean],
        mpc_ms_mean: metrics.mpc_ms_mean,
        mpc_ms_max: metrics.mpc_ms_max,
        wbc_ms_mean: metrics.wbc_ms_mean,
        wall_s: t0.elapsed().as_secs_f64(),
    };
    out.write("walk.csv", csv.as_bytes())?;
    out.write("summary.json", serde_json::to_string_pretty(&summary)?.as_bytes())?;
    write_plots(&mut out, &trace)?;
    out.commit()?;
    Ok(summary)
}
