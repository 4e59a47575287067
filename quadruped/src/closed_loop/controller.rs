//! The locomotion controller of the paper's Fig. 2 as one object: gait clock → footstep
//! heuristic → MPC (every `dt`) → swing feet and whole-body controller (every tick).

use super::config::LoopConfig;
use super::error::{ControlError, LoopError};
use super::gait_clock::GaitClock;
use super::metrics::Timings;
use super::state::centroidal_state;
use super::velocity_integral::VelocityIntegral;
use crate::mpc::{footholds_from_plan_into, Mpc, MpcInput, MpcOutput};
use crate::planning::{
    Foot, FootstepInput, FootstepPlanner, Gait, ReferenceParams, ReferenceTrajectory, VelocityCommand,
};
use crate::robot::{Data, Model};
use crate::wbc::{BaseReference, SwingFeet, WbcInput, WholeBodyController};
use nalgebra::{Rotation3, Vector3};
use std::time::Instant;

/// What the controller reads each tick: the robot's state, e.g. from a simulator or an estimator.
#[derive(Debug, Clone, Copy)]
pub struct Measurement<'a> {
    /// Configuration `[p, quat (x,y,z,w), joints]` (19).
    pub q: &'a [f64],
    /// Velocity `[v_B, ω_B (base frame), q̇]` (18).
    pub v: &'a [f64],
    /// World positions of the four foot contact points (FL, FR, HL, HR).
    pub feet: [Vector3<f64>; 4],
}

/// What one tick commands.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TickOutput {
    /// Joint torques to apply for the next control period (N·m).
    pub tau: [f64; 12],
    /// Planned stance flags of the tick.
    pub contacts: [bool; 4],
    /// The MPC's forces of the tick (world axes, N).
    pub planned_forces: [Vector3<f64>; 4],
}

/// The Solo-12 locomotion controller: owns the gait and its clock, the velocity command, the
/// footstep planner, the reference trajectory, the MPC, the swing feet and the whole-body
/// controller. Call [`Self::tick`] once per control period.
///
/// Driving it from one's own loop (a real robot's 1 kHz loop, another simulator):
///
/// ```
/// use quadruped::closed_loop::{LocomotionController, LoopConfig, Measurement};
/// use quadruped::mpc::OcpKind;
/// use quadruped::robot::solo12::q0_standing;
/// use quadruped::sim::{BuiltinSimulator, SimConfig, Simulator};
///
/// let config = LoopConfig::trot(OcpKind::Linear, 0.2, 0.1)?;
/// let mut sim = BuiltinSimulator::solo12(SimConfig::default())?;
/// sim.reset(&q0_standing(), &[0.0; 18])?;
/// let mut controller = LocomotionController::new(&config, sim.control_period())?;
/// for _ in 0..50 {
///     let feet = std::array::from_fn(|i| sim.contacts()[i].position);
///     let out = controller.tick(&Measurement { q: sim.q(), v: sim.v(), feet })?;
///     sim.step(&out.tau)?;
/// }
/// assert!(!sim.has_fallen());
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub struct LocomotionController {
    model: Model,
    data: Data,
    gait: Gait,
    clock: GaitClock,
    timing_gain: f64,
    command: VelocityCommand,
    integral: VelocityIntegral,
    planner: FootstepPlanner,
    references: ReferenceTrajectory,
    mpc: Mpc,
    /// The last cycle's output, rewritten in place by the next ([`Mpc::solve_into`]).
    mpc_out: Option<MpcOutput>,
    /// Per-node footholds of the MPC's input, `n + 1` entries, rewritten each cycle.
    footholds: Vec<[[f64; 2]; 4]>,
    swings: SwingFeet,
    wbc: WholeBodyController,
    /// Control period (s) and MPC period in ticks.
    period: f64,
    ticks_per_node: usize,
    /// Ticks done.
    tick: usize,
    /// Planned stance of the current cycle: the robot starts on its four feet, so the feet the
    /// gait has in swing at t = 0 lift off at the first cycle, from where they stand.
    contacts: [bool; 4],
    /// The MPC's forces of the current cycle (world axes).
    forces: [Vector3<f64>; 4],
    timings: Timings,
}

impl LocomotionController {
    /// A controller for the run `config` ticking every `period` seconds (the MPC's `dt` a whole
    /// number of ticks).
    pub fn new(config: &LoopConfig, period: f64) -> Result<Self, LoopError> {
        let wbc = WholeBodyController::solo12(config.wbc.clone()).map_err(LoopError::from_display)?;
        let model = wbc.model().clone();
        let data = Data::new(&model);
        let settings = config.mpc.clone();
        let (n, dt) = (settings.nodes, settings.dt);
        let ticks_per_node = (dt / period).round() as usize;
        if !(period > 0.0 && period.is_finite()) || ticks_per_node == 0 {
            return Err(LoopError(format!("the control period {period} s must be positive and at most the MPC's dt")));
        }
        let mpc = Mpc::new(settings).map_err(LoopError::from_display)?;
        let command = VelocityCommand::new(config.command, config.ramp).map_err(LoopError::from_display)?;
        let integral = VelocityIntegral::new(config.velocity_integral)?;
        let planner = FootstepPlanner::new(config.footsteps).map_err(LoopError::from_display)?;
        let references = ReferenceTrajectory::new(n, ReferenceParams { dt, ..ReferenceParams::default() })
            .map_err(LoopError::from_display)?;
        let swings = SwingFeet::new(config.swing, 0.16).map_err(LoopError::from_display)?;
        let gain = config.timing_gain;
        if !(gain > 0.0 && gain <= 1.0) {
            return Err(LoopError(format!("the timing gain must be in (0, 1], got {gain}")));
        }
        Ok(Self {
            model,
            data,
            gait: config.gait.clone(),
            clock: GaitClock::default(),
            timing_gain: gain,
            command,
            integral,
            planner,
            references,
            mpc,
            mpc_out: None,
            footholds: Vec::with_capacity(n + 1),
            swings,
            wbc,
            period,
            ticks_per_node,
            tick: 0,
            contacts: [true; 4],
            forces: [Vector3::zeros(); 4],
            timings: Timings::default(),
        })
    }

    /// The velocity command the controller follows.
    pub fn command(&self) -> &VelocityCommand {
        &self.command
    }

    /// The whole-body controller (its last output: [`WholeBodyController::output`]).
    pub fn whole_body(&self) -> &WholeBodyController {
        &self.wbc
    }

    /// Time spent in the MPC and the WBC so far.
    pub fn timings(&self) -> &Timings {
        &self.timings
    }

    /// One control period: at every `dt` (the first tick included) an MPC cycle, then the swing
    /// feet and the whole-body controller.
    pub fn tick(&mut self, m: &Measurement) -> Result<TickOutput, ControlError> {
        let (nq, nv) = (self.model.nq, self.model.nv);
        if m.q.len() != nq || m.v.len() != nv {
            return Err(LoopError(format!(
                "the measurement needs q of size {nq} and v of size {nv}, got {} and {}",
                m.q.len(),
                m.v.len()
            ))
            .into());
        }
        if self.tick.is_multiple_of(self.ticks_per_node) {
            self.mpc_cycle(m)?;
        }
        self.swings.advance(self.contacts, self.period, self.clock.rate());
        let t1 = Instant::now();
        let out = self.wbc.step(&WbcInput {
            q: m.q,
            v: m.v,
            contacts: self.contacts,
            forces: self.forces,
            swing: self.swings.references(),
            base: BaseReference::default(),
        })?;
        let tau = out.tau;
        self.timings.wbc_ms += t1.elapsed().as_secs_f64() * 1e3;
        self.tick += 1;
        Ok(TickOutput { tau, contacts: self.contacts, planned_forces: self.forces })
    }

    /// One MPC cycle: rolls the gait, plans the footholds, solves, and starts the swings of the
    /// feet lifting off.
    fn mpc_cycle(&mut self, m: &Measurement) -> Result<(), ControlError> {
        let (q, v) = (m.q, m.v);
        let t = self.tick as f64 * self.period;
        if self.tick > 0 {
            self.clock.advance(&mut self.gait);
        }
        let new_contacts = self.gait.contacts(0);
        let (state, rz) = centroidal_state(&self.model, &mut self.data, q, v)?;
        let feet_l: [[f64; 2]; 4] = std::array::from_fn(|i| {
            let p = m.feet[i];
            let l = rz.inverse() * Vector3::new(p[0] - q[0], p[1] - q[1], 0.0);
            [l[0], l[1]]
        });
        let cmd = self.command.value_at(t);
        let dt = self.mpc.settings().dt;
        let cmd_mpc = self.integral.update(cmd, [state[6], state[7]], dt);
        self.references.update(&state, cmd_mpc)?;
        let plan = self.planner.plan(
            &self.gait,
            &FootstepInput {
                feet: feet_l.map(|f| Vector3::new(f[0], f[1], 0.0)),
                velocity: Vector3::new(state[6], state[7], 0.0),
                velocity_ref: Vector3::new(cmd.vx, cmd.vy, 0.0),
                angular_velocity_ref: Vector3::new(0.0, 0.0, cmd.wz),
                com_height: state[2],
            },
        )?;
        let n = self.mpc.settings().nodes;
        footholds_from_plan_into(&plan, n, &feet_l, &mut self.footholds);
        // a foot already flying continues its swing trajectory: its velocity and acceleration
        // (real time) in L, for the Δt OCP's speed penalty; zero for one lifting off now
        let swing_ref = self.swings.references();
        let in_l = |w: Vector3<f64>| {
            let l = rz.inverse() * Vector3::new(w[0], w[1], 0.0);
            [l[0], l[1]]
        };
        let flying = |i: usize| !self.contacts[i] && !new_contacts[i];
        let foot_velocity = std::array::from_fn(|i| if flying(i) { in_l(swing_ref[i].velocity) } else { [0.0; 2] });
        let foot_acceleration =
            std::array::from_fn(|i| if flying(i) { in_l(swing_ref[i].acceleration) } else { [0.0; 2] });
        let t0 = Instant::now();
        let input = MpcInput {
            state,
            feet: feet_l,
            foot_velocity,
            foot_acceleration,
            gait: &self.gait,
            references: self.references.states(),
            footholds: &self.footholds,
        };
        let out = match &mut self.mpc_out {
            Some(out) => {
                self.mpc.solve_into(&input, out)?;
                out
            }
            None => self.mpc_out.insert(self.mpc.solve(&input)?),
        };
        self.timings.add_mpc(t0.elapsed().as_secs_f64() * 1e3);
        if let Some(d) = out.phase_dt {
            self.clock.retime(self.timing_gain, dt, d);
        }
        self.forces =
            std::array::from_fn(|i| rz * Vector3::new(out.forces[3 * i], out.forces[3 * i + 1], out.forces[3 * i + 2]));
        for foot in Foot::ALL {
            let i = foot.index();
            let target = if new_contacts[i] { feet_l[i] } else { out.footholds[i] };
            self.swings.set_landing(i, landing_in_world(rz, target, q));
            if self.contacts[i] && !new_contacts[i] {
                // lift-off: a new swing lasting until the next touchdown
                let duration = self.gait.time_to_touchdown(foot).unwrap_or(self.gait.swing_duration(foot)).max(dt);
                self.swings.lift_off(i, duration, m.feet[i])?;
            }
        }
        self.contacts = new_contacts;
        Ok(())
    }
}

/// A foothold of the local frame L in world xy.
fn landing_in_world(rz: Rotation3<f64>, target: [f64; 2], q: &[f64]) -> [f64; 2] {
    let w = rz * Vector3::new(target[0], target[1], 0.0);
    [w[0] + q[0], w[1] + q[1]]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mpc::OcpKind;

    #[test]
    fn a_measurement_of_the_wrong_size_is_an_error_and_not_a_panic() {
        let config = LoopConfig::trot(OcpKind::Linear, 0.0, 1.0).unwrap();
        let mut c = LocomotionController::new(&config, 1e-3).unwrap();
        let e = c.tick(&Measurement { q: &[0.0; 7], v: &[0.0; 18], feet: [Vector3::zeros(); 4] }).unwrap_err();
        assert!(e.to_string().contains("q of size 19"), "{e}");
    }

    #[test]
    fn a_control_period_longer_than_the_mpc_step_is_refused() {
        let config = LoopConfig::trot(OcpKind::Linear, 0.0, 1.0).unwrap();
        for period in [0.05, 0.0, f64::NAN] {
            assert!(LocomotionController::new(&config, period).is_err(), "{period}");
        }
    }
}
