//! A closed-loop run: a [`LocomotionController`] driving a [`Simulator`] from the standing pose,
//! with an observer after every tick and the run's [`LoopMetrics`].

use super::config::LoopConfig;
use super::controller::{LocomotionController, Measurement};
use super::error::{ControlError, LoopError};
use super::metrics::{LoopMetrics, MetricsAccumulator};
use crate::robot::solo12::q0_standing;
use crate::sim::{BuiltinSimulator, SimConfig, SimKind, Simulator};
use nalgebra::Vector3;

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

/// Runs the loop from the standing pose in the simulator `config.simulator`.
pub fn run(config: &LoopConfig) -> Result<LoopMetrics, LoopError> {
    run_observed(config, &mut |_| {})
}

/// [`run`], calling `observer` after every tick (logging, progress). MuJoCo in a build without the
/// `mujoco` feature is an error that says how to enable it.
pub fn run_observed(config: &LoopConfig, observer: &mut dyn FnMut(&LoopSample)) -> Result<LoopMetrics, LoopError> {
    match config.simulator {
        SimKind::Builtin => {
            let mut sim = BuiltinSimulator::solo12(SimConfig::default()).map_err(LoopError::from_display)?;
            run_in(&mut sim, config, observer)
        }
        #[cfg(feature = "mujoco")]
        SimKind::Mujoco => {
            let (sim_config, params) = crate::sim::mujoco_settings();
            let mut sim = crate::sim::MujocoSimulator::solo12(sim_config, params).map_err(LoopError::from_display)?;
            run_in(&mut sim, config, observer)
        }
        #[cfg(not(feature = "mujoco"))]
        SimKind::Mujoco => Err(LoopError(crate::sim::MUJOCO_MISSING.into())),
    }
}

/// [`run_observed`] in any simulator of the Solo-12 (its feet in the order FL, FR, HL, HR): resets
/// it to the standing pose, schedules the push, and runs `config.duration` seconds or until the
/// robot falls. A layer failing mid-run (an infeasible whole-body QP, a solver error) ends the run
/// as a controller failure: the metrics so far are returned, with the reason.
pub fn run_in<S: Simulator>(
    sim: &mut S,
    config: &LoopConfig,
    observer: &mut dyn FnMut(&LoopSample),
) -> Result<LoopMetrics, LoopError> {
    sim.reset(&q0_standing(), &[0.0; 18]).map_err(LoopError::from_display)?;
    if let Some(push) = config.push {
        sim.apply_base_wrench(push).map_err(LoopError::from_display)?;
    }
    let mut controller = LocomotionController::new(config, sim.control_period())?;
    let mut metrics = MetricsAccumulator::new(config.steady_from()?);
    let total = (config.duration / sim.control_period()).round() as usize;
    let (fell, failure) = match ticks(sim, &mut controller, &mut metrics, total, observer) {
        Ok(fell) => (fell, None),
        Err(e) => (false, Some(format!("t = {:.3} s: {}", sim.time(), e))),
    };
    Ok(metrics.finish(fell, failure, sim.time(), sim.control_period(), total, controller.timings()))
}

/// Up to `total` ticks; whether the robot fell.
fn ticks<S: Simulator>(
    sim: &mut S,
    controller: &mut LocomotionController,
    metrics: &mut MetricsAccumulator,
    total: usize,
    observer: &mut dyn FnMut(&LoopSample),
) -> Result<bool, ControlError> {
    let (nq, nv) = (sim.nq(), sim.nv());
    let (mut q, mut v) = (vec![0.0; nq], vec![0.0; nv]);
    for tick in 0..total {
        q.copy_from_slice(sim.q());
        v.copy_from_slice(sim.v());
        let t = tick as f64 * sim.control_period();
        let feet = std::array::from_fn(|i| sim.contacts()[i].position);
        let out = controller.tick(&Measurement { q: &q, v: &v, feet })?;
        sim.step(&out.tau)?;
        let cmd = controller.command().value_at(t);
        observer(&LoopSample {
            time: sim.time(),
            q: sim.q(),
            v: sim.v(),
            tau: &out.tau,
            contacts: out.contacts,
            planned_forces: out.planned_forces,
            contact_forces: std::array::from_fn(|i| sim.contacts()[i].force),
            foot_positions: std::array::from_fn(|i| sim.contacts()[i].position),
            command: [cmd.vx, cmd.vy, cmd.wz],
        });
        metrics.record(t, cmd, &q, &v);
        if sim.has_fallen() {
            return Ok(true);
        }
    }
    Ok(false)
}
