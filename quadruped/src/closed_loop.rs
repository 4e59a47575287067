//! The closed loop of the paper's Fig. 2: gait scheduler → footstep heuristic → MPC (50 Hz) →
//! whole-body controller (1 kHz) → simulator, with the state fed back from the simulator
//! (perfect estimation; [`centroidal_state`] is the seam for an estimator).

use crate::mpc::{targets_from_plan, Mpc, MpcInput, MpcSettings, OcpKind};
use crate::planning::{
    BaseVelocity, Foot, FootstepInput, FootstepParams, FootstepPlanner, Gait, RampParams, ReferenceParams,
    ReferenceTrajectory, VelocityCommand,
};
use crate::robot::solo12::q0_standing;
use crate::robot::{center_of_mass, Data, Model};
use crate::sim::{BaseWrench, BuiltinSimulator, SimConfig, Simulator};
use crate::wbc::{
    BaseReference, SwingParams, SwingSample, SwingTrajectory, WbcInput, WbcSettings, WholeBodyController,
};
use nalgebra::{Rotation3, UnitQuaternion, Vector3};
use std::time::Instant;

/// One run's settings.
#[derive(Debug, Clone)]
pub struct LoopConfig {
    /// The MPC's settings (which OCP, weights, iterations); [`MpcSettings::new`] gives the defaults.
    pub mpc: MpcSettings,
    /// The gait.
    pub gait: Gait,
    /// Commanded base velocity after the ramp.
    pub command: BaseVelocity,
    /// Ramp of the command (the original's: from 0.96 s at 0.1 m/s² and 0.4 rad/s²).
    pub ramp: RampParams,
    /// Simulated time (s).
    pub duration: f64,
    /// An external push on the base, in the base frame (the paper's Figs. 5–6: −165 N lateral for
    /// 11 ms).
    pub push: Option<BaseWrench>,
    /// Gain `g ∈ (0, 1]` of the executed gait timing under the Δt OCP: each MPC cycle the clock
    /// rate moves toward the latest optimum, `rate ← rate + g·(dt/Δt* − rate)`. `1` executes each
    /// cycle's optimum at once; see [`TIMING_GAIN`].
    pub timing_gain: f64,
}

/// Default [`LoopConfig::timing_gain`]: a time constant of about three MPC cycles (60 ms). The Δt
/// OCP's phase duration jumps between its bounds from one cycle to the next; executed at once
/// (gain 1), those jumps made the trot oscillate and drift (docs/closed-loop.md).
pub const TIMING_GAIN: f64 = 0.3;

impl LoopConfig {
    /// A run of `gait` under `command` for `duration` seconds with the default settings of `ocp`
    /// and the original's ramp.
    pub fn new(ocp: OcpKind, gait: Gait, command: BaseVelocity, duration: f64) -> Self {
        Self {
            mpc: MpcSettings::new(ocp),
            gait,
            command,
            ramp: RampParams::default(),
            duration,
            push: None,
            timing_gain: TIMING_GAIN,
        }
    }

    /// A trot of period 0.32 s at `vx` for `duration` seconds with the given OCP.
    pub fn trot(ocp: OcpKind, vx: f64, duration: f64) -> Result<Self, LoopError> {
        let gait = Gait::trot(0.32, 0.02).map_err(|e| LoopError(e.to_string()))?;
        Ok(Self::new(ocp, gait, BaseVelocity::new(vx, 0.0, 0.0), duration))
    }

    /// The time (s) from which the metrics average: the end of the slowest ramp plus
    /// [`SETTLING_TIME`].
    pub fn steady_from(&self) -> Result<f64, LoopError> {
        let command = VelocityCommand::new(self.command, self.ramp).map_err(err)?;
        Ok(command.ramp_durations().iter().fold(0.0f64, |m, d| m.max(*d)) + self.ramp.start_time + SETTLING_TIME)
    }
}

/// Seconds after the end of the ramp before the metrics start averaging.
pub const SETTLING_TIME: f64 = 0.5;

/// What a run measured.
#[derive(Debug, Clone, PartialEq)]
pub struct LoopMetrics {
    /// Whether the robot fell (simulator fall criteria) or the controller failed.
    pub fell: bool,
    /// Why the controller stopped the run early (e.g. an infeasible whole-body QP), if it did.
    pub failure: Option<String>,
    /// Simulated time reached (s).
    pub time: f64,
    /// Mean |v_xy − v_cmd| (m/s) after the ramp ended (and [`SETTLING_TIME`]), instantaneous
    /// base velocity in the heading frame (yaw only), so it includes the trot's oscillation within
    /// each step.
    pub vel_err_mean: f64,
    /// Mean forward base velocity over the same window, heading frame (m/s).
    pub vx_mean: f64,
    /// Mean lateral base velocity over the same window, heading frame (m/s).
    pub vy_mean: f64,
    /// Mean yaw rate over the same window (rad/s).
    pub wz_mean: f64,
    /// Seconds of the averaging window actually simulated (0 if the run ended before it).
    pub steady_time: f64,
    /// Mean |ω_z − ω_z,cmd| over the same window (rad/s).
    pub yaw_rate_err_mean: f64,
    /// Largest distance of the base from where it started, after the first second (m) — the
    /// drift of a standing run.
    pub base_drift: f64,
    /// Mean and largest MPC cycle time (ms).
    pub mpc_ms_mean: f64,
    /// Largest MPC cycle time (ms).
    pub mpc_ms_max: f64,
    /// Mean WBC tick time (ms).
    pub wbc_ms_mean: f64,
}

/// A failure of one of the layers.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("closed loop: {0}")]
pub struct LoopError(pub String);

fn err(e: impl std::fmt::Display) -> LoopError {
    LoopError(e.to_string())
}

/// The centroidal state `[p, rpy, v, ω]` in the local frame L (origin at the base xy, rotated by
/// the base yaw) and the yaw rotation, from the simulator's configuration and velocity.
pub fn centroidal_state(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    v: &[f64],
) -> Result<([f64; 12], Rotation3<f64>), LoopError> {
    let rot = UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(q[6], q[3], q[4], q[5]));
    let (roll, pitch, yaw) = rot.euler_angles();
    let rz = Rotation3::from_axis_angle(&Vector3::z_axis(), yaw);
    let com = center_of_mass(model, data, q).map_err(err)?;
    let p = rz.inverse() * Vector3::new(com[0] - q[0], com[1] - q[1], com[2]);
    let lin = rz.inverse() * (rot * Vector3::new(v[0], v[1], v[2]));
    let ang = rz.inverse() * (rot * Vector3::new(v[3], v[4], v[5]));
    Ok(([p[0], p[1], p[2], roll, pitch, 0.0, lin[0], lin[1], lin[2], ang[0], ang[1], ang[2]], rz))
}

/// Base orientation `[roll, pitch, yaw]` and base velocity `[vx, vy, ωz]` of `(q, v)`: the
/// horizontal velocity in the heading frame (yaw only) and the world yaw rate — the frame the
/// velocity commands are given in.
pub fn base_motion(q: &[f64], v: &[f64]) -> ([f64; 3], [f64; 3]) {
    let rot = UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(q[6], q[3], q[4], q[5]));
    let (roll, pitch, yaw) = rot.euler_angles();
    let heading = Rotation3::from_axis_angle(&Vector3::z_axis(), yaw);
    let lin = heading.inverse() * (rot * Vector3::new(v[0], v[1], v[2]));
    let wz = (rot * Vector3::new(v[3], v[4], v[5]))[2];
    ([roll, pitch, yaw], [lin[0], lin[1], wz])
}

/// What the loop reports to an observer after every tick.
#[derive(Debug, Clone, Copy)]
pub struct LoopSample<'a> {
    /// Time after the tick (s).
    pub time: f64,
    /// Configuration after the tick.
    pub q: &'a [f64],
    /// Velocity after the tick.
    pub v: &'a [f64],
    /// Applied joint torques.
    pub tau: &'a [f64],
    /// Planned stance flags of the tick.
    pub contacts: [bool; 4],
    /// MPC forces of the tick (world axes).
    pub planned_forces: [Vector3<f64>; 4],
    /// Simulated contact forces (world axes).
    pub contact_forces: [Vector3<f64>; 4],
    /// Foot contact-point positions (world).
    pub foot_positions: [Vector3<f64>; 4],
    /// Commanded base velocity `(vx, vy, ωz)`.
    pub command: [f64; 3],
}

/// Runs the loop from the standing pose.
pub fn run(config: &LoopConfig) -> Result<LoopMetrics, LoopError> {
    run_observed(config, &mut |_| {})
}

/// [`run`], calling `observer` after every tick (logging, progress).
pub fn run_observed(config: &LoopConfig, observer: &mut dyn FnMut(&LoopSample)) -> Result<LoopMetrics, LoopError> {
    let mut sim = BuiltinSimulator::solo12(SimConfig::default()).map_err(err)?;
    sim.reset(&q0_standing(), &[0.0; 18]).map_err(err)?;
    if let Some(push) = config.push {
        sim.apply_base_wrench(push).map_err(err)?;
    }
    let mut wbc = WholeBodyController::solo12(WbcSettings::default()).map_err(err)?;
    let model = wbc.model().clone();
    let mut data = Data::new(&model);
    let settings = config.mpc.clone();
    let (n, dt) = (settings.nodes, settings.dt);
    let ticks_per_node = (dt / sim.control_period()).round() as usize;
    let mut mpc = Mpc::new(settings).map_err(err)?;
    let mut gait = config.gait.clone();
    let command = VelocityCommand::new(config.command, config.ramp).map_err(err)?;
    let planner = FootstepPlanner::new(FootstepParams::default()).map_err(err)?;
    let mut refs = ReferenceTrajectory::new(n, ReferenceParams { dt, ..ReferenceParams::default() }).map_err(err)?;
    let mut swings: [SwingTrajectory; 4] =
        std::array::from_fn(|_| SwingTrajectory::new(SwingParams::default(), 0.16).expect("valid defaults"));
    // swing time of each foot in nominal seconds (it runs at `rate` × real time)
    let mut swing_time = [0.0f64; 4];
    let mut swing_sample =
        [SwingSample { position: Vector3::zeros(), velocity: Vector3::zeros(), acceleration: Vector3::zeros() }; 4];
    let mut swing_ref = swing_sample;
    // nominal node time per real time: 1, or dt / Δt* for the current phase under the Δt OCP
    let (mut rate, mut clock) = (1.0f64, 0.0f64);
    // the robot starts standing on its four feet: the feet that the gait has in swing at t = 0
    // lift off at the first cycle (their swings start there, from where they stand)
    let mut contacts = [true; 4];
    let mut forces_w = [Vector3::zeros(); 4];
    let mut landing_w = [[0.0; 2]; 4];
    let (mut mpc_ms, mut mpc_max, mut mpc_count, mut wbc_ms) = (0.0, 0.0f64, 0usize, 0.0);
    let (mut err_sum, mut err_n, mut wz_err) = (0.0, 0usize, 0.0);
    let mut vel_sum = [0.0; 3];
    let steady_from = config.steady_from()?;
    let gain = config.timing_gain;
    if !(gain > 0.0 && gain <= 1.0) {
        return Err(LoopError(format!("the timing gain must be in (0, 1], got {gain}")));
    }
    let total = (config.duration / sim.control_period()).round() as usize;
    let mut fell = false;
    let mut base_drift = 0.0f64;
    let mut base_ref: Option<[f64; 3]> = None;
    // a layer failing mid-run (an infeasible whole-body QP, a solver error) ends the run as a
    // controller failure: the metrics so far are returned, with the reason
    let mut failure: Option<String> = None;
    macro_rules! attempt {
        ($e:expr) => {
            match $e {
                Ok(v) => v,
                Err(e) => {
                    failure = Some(format!("t = {:.3} s: {}", sim.time(), e));
                    break;
                }
            }
        };
    }
    for tick in 0..total {
        let (q, v) = (sim.q().to_vec(), sim.v().to_vec());
        let t = tick as f64 * sim.control_period();
        if tick % ticks_per_node == 0 {
            if tick > 0 {
                // the gait advances in nominal nodes: one per cycle, or `rate` when the Δt OCP
                // re-timed the current phase
                clock += rate;
                while clock >= 1.0 - 1e-9 {
                    gait.roll();
                    clock -= 1.0;
                }
            }
            let new_contacts = gait.contacts(0);
            let (state, rz) = attempt!(centroidal_state(&model, &mut data, &q, &v));
            let feet_l: [[f64; 2]; 4] = std::array::from_fn(|i| {
                let p = sim.contacts()[i].position;
                let l = rz.inverse() * Vector3::new(p[0] - q[0], p[1] - q[1], 0.0);
                [l[0], l[1]]
            });
            let cmd = command.value_at(t);
            attempt!(refs.update(&state, cmd));
            let plan = attempt!(planner.plan(
                &gait,
                &FootstepInput {
                    feet: feet_l.map(|f| Vector3::new(f[0], f[1], 0.0)),
                    velocity: Vector3::new(state[6], state[7], 0.0),
                    velocity_ref: Vector3::new(cmd.vx, cmd.vy, 0.0),
                    angular_velocity_ref: Vector3::new(0.0, 0.0, cmd.wz),
                    com_height: state[2],
                },
            ));
            let targets = targets_from_plan(&plan, n, &feet_l);
            // a foot already flying continues its swing trajectory: its velocity and acceleration
            // (real time) in L, for the Δt OCP's speed penalty; zero for one lifting off now
            let in_l = |w: Vector3<f64>| {
                let l = rz.inverse() * Vector3::new(w[0], w[1], 0.0);
                [l[0], l[1]]
            };
            let flying = |i: usize| !contacts[i] && !new_contacts[i];
            let foot_velocity = std::array::from_fn(|i| if flying(i) { in_l(swing_ref[i].velocity) } else { [0.0; 2] });
            let foot_acceleration =
                std::array::from_fn(|i| if flying(i) { in_l(swing_ref[i].acceleration) } else { [0.0; 2] });
            let t0 = Instant::now();
            let out = attempt!(mpc.solve(&MpcInput {
                state,
                feet: feet_l,
                foot_velocity,
                foot_acceleration,
                gait: &gait,
                references: refs.states(),
                targets: &targets,
            }));
            let ms = t0.elapsed().as_secs_f64() * 1e3;
            (mpc_ms, mpc_max, mpc_count) = (mpc_ms + ms, mpc_max.max(ms), mpc_count + 1);
            if let Some(d) = out.phase_dt.filter(|d| d.is_finite() && *d > 0.0) {
                rate += gain * (dt / d - rate);
            }
            forces_w = std::array::from_fn(|i| {
                rz * Vector3::new(out.forces[3 * i], out.forces[3 * i + 1], out.forces[3 * i + 2])
            });
            for foot in Foot::ALL {
                let i = foot.index();
                let target = if new_contacts[i] { feet_l[i] } else { out.footholds[i] };
                let w = rz * Vector3::new(target[0], target[1], 0.0);
                landing_w[i] = [w[0] + q[0], w[1] + q[1]];
                if contacts[i] && !new_contacts[i] {
                    // lift-off: a new swing lasting until the next touchdown
                    let duration = gait.time_to_touchdown(foot).unwrap_or(gait.swing_duration(foot)).max(dt);
                    attempt!(swings[i].restart(duration));
                    swing_time[i] = 0.0;
                    let p = sim.contacts()[i].position;
                    swing_sample[i] =
                        SwingSample { position: p, velocity: Vector3::zeros(), acceleration: Vector3::zeros() };
                }
            }
            contacts = new_contacts;
        }
        for i in 0..4 {
            if !contacts[i] {
                let ts = swing_time[i];
                let s = swing_sample[i];
                let _ = swings[i].replan(
                    ts.min(swings[i].duration() - 1e-6),
                    [s.position[0], s.position[1]],
                    [s.velocity[0], s.velocity[1]],
                    [s.acceleration[0], s.acceleration[1]],
                    landing_w[i],
                );
                swing_time[i] += sim.control_period() * rate;
                swing_sample[i] = swings[i].sample(swing_time[i]);
                // derivatives in real time
                let s = swing_sample[i];
                swing_ref[i] = SwingSample {
                    position: s.position,
                    velocity: s.velocity * rate,
                    acceleration: s.acceleration * (rate * rate),
                };
            }
        }
        let t1 = Instant::now();
        let out = attempt!(wbc.step(&WbcInput {
            q: &q,
            v: &v,
            contacts,
            forces: forces_w,
            swing: swing_ref,
            base: BaseReference::default(),
        }));
        let tau = out.tau;
        wbc_ms += t1.elapsed().as_secs_f64() * 1e3;
        attempt!(sim.step(&tau));
        let cmd = command.value_at(t);
        observer(&LoopSample {
            time: sim.time(),
            q: sim.q(),
            v: sim.v(),
            tau: &tau,
            contacts,
            planned_forces: forces_w,
            contact_forces: std::array::from_fn(|i| sim.contacts()[i].force),
            foot_positions: std::array::from_fn(|i| sim.contacts()[i].position),
            command: [cmd.vx, cmd.vy, cmd.wz],
        });
        if t >= steady_from {
            let cmd = command.value_at(t);
            let (_, [vx, vy, wz]) = base_motion(&q, &v);
            err_sum += ((vx - cmd.vx).powi(2) + (vy - cmd.vy).powi(2)).sqrt();
            wz_err += (wz - cmd.wz).abs();
            vel_sum = [vel_sum[0] + vx, vel_sum[1] + vy, vel_sum[2] + wz];
            err_n += 1;
        }
        if t >= 1.0 {
            let b = base_ref.get_or_insert([q[0], q[1], q[2]]);
            base_drift = base_drift.max(((q[0] - b[0]).powi(2) + (q[1] - b[1]).powi(2) + (q[2] - b[2]).powi(2)).sqrt());
        }
        if sim.has_fallen() {
            fell = true;
            break;
        }
    }
    Ok(LoopMetrics {
        fell: fell || failure.is_some(),
        failure,
        time: sim.time(),
        vel_err_mean: if err_n > 0 { err_sum / err_n as f64 } else { f64::NAN },
        vx_mean: if err_n > 0 { vel_sum[0] / err_n as f64 } else { f64::NAN },
        vy_mean: if err_n > 0 { vel_sum[1] / err_n as f64 } else { f64::NAN },
        wz_mean: if err_n > 0 { vel_sum[2] / err_n as f64 } else { f64::NAN },
        steady_time: err_n as f64 * sim.control_period(),
        yaw_rate_err_mean: if err_n > 0 { wz_err / err_n as f64 } else { f64::NAN },
        base_drift,
        mpc_ms_mean: mpc_ms / mpc_count.max(1) as f64,
        mpc_ms_max: mpc_max,
        wbc_ms_mean: wbc_ms / total.max(1) as f64,
    })
}
