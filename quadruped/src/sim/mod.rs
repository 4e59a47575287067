//! Physics simulation of a floating-base robot with point feet.
//!
//! [`Simulator`] is the backend-neutral interface used by controllers and experiments (reset, step with
//! joint torques at the control period, external base wrenches over time windows, state, contact forces,
//! fall detection). [`BuiltinSimulator`] is the embedded default, built on [`crate::robot`];
//! `MujocoSimulator` (feature `mujoco`) steps the same robot, written as MJCF by [`mjcf()`], in MuJoCo.
//!
//! States use the [`crate::robot`] conventions: `q = [p, quat (x,y,z,w), joints]`,
//! `v = [v_B, ω_B (base frame), q̇]`.

// Index loops mirror the algorithms' equations (rows, columns, bodies); iterator chains would hide them.
#![allow(clippy::needless_range_loop)]

mod builtin;
mod config;
mod contact;
mod error;
mod kind;
pub mod mjcf;
#[cfg(feature = "mujoco")]
pub mod mujoco;
mod wrench;

pub use builtin::BuiltinSimulator;
pub use config::{ContactParams, FallCriteria, SimConfig};
pub use contact::{solve_pgs, solve_pgs_with_limits, PgsReport};
pub use error::SimError;
pub use kind::{mujoco_settings, SimKind, MUJOCO_MISSING};
pub use mjcf::{mjcf, Cone, Integrator, MujocoParams};
#[cfg(feature = "mujoco")]
pub use mujoco::MujocoSimulator;

use nalgebra::Vector3;

/// Axes in which an external wrench is given.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum WrenchFrame {
    /// World axes (force and torque about the base origin).
    World,
    /// Base-link axes (PyBullet's `LINK_FRAME`), about the base origin.
    Base,
}

/// An external wrench applied to the base origin during `[start, start + duration)` (simulated time).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BaseWrench {
    /// Force (N).
    pub force: Vector3<f64>,
    /// Torque about the base origin (N·m).
    pub torque: Vector3<f64>,
    /// Axes of `force` and `torque`.
    pub frame: WrenchFrame,
    /// Start time (s).
    pub start: f64,
    /// Duration (s), > 0.
    pub duration: f64,
}

/// State of one foot contact after a step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactState {
    /// Foot frame index in the model.
    pub frame: usize,
    /// World position of the foot-sphere centre.
    pub position: Vector3<f64>,
    /// Ground reaction force (world axes, N), averaged over the last control period.
    pub force: Vector3<f64>,
    /// Whether the ground pushed on the foot during the last substep.
    pub active: bool,
    /// Signed gap between the sphere and the ground (m), negative when penetrating.
    pub gap: f64,
    /// Velocity of the material contact point (lowest point of the sphere) after the last substep, world
    /// axes (m/s); its `x, y` part is the slip velocity. Zero when the foot was not in the contact problem.
    pub contact_velocity: Vector3<f64>,
}

/// A physics backend stepping a torque-controlled floating-base robot.
pub trait Simulator {
    /// Configuration size.
    fn nq(&self) -> usize;
    /// Velocity size.
    fn nv(&self) -> usize;
    /// Number of actuated joints (length of the torque vector).
    fn nu(&self) -> usize;
    /// Control period (s) advanced by one [`Simulator::step`].
    fn control_period(&self) -> f64;
    /// Resets the time to 0 and the state to `(q, v)`; clears wrenches and the fall flag.
    fn reset(&mut self, q: &[f64], v: &[f64]) -> Result<(), SimError>;
    /// Advances one control period with the joint torques `tau` (length [`Simulator::nu`]) held,
    /// after clipping to the torque limit.
    fn step(&mut self, tau: &[f64]) -> Result<(), SimError>;
    /// Schedules an external wrench on the base.
    fn apply_base_wrench(&mut self, wrench: BaseWrench) -> Result<(), SimError>;
    /// Removes all scheduled wrenches.
    fn clear_wrenches(&mut self);
    /// Simulated time (s).
    fn time(&self) -> f64;
    /// Current configuration.
    fn q(&self) -> &[f64];
    /// Current velocity.
    fn v(&self) -> &[f64];
    /// Joint torques actually applied during the last step (after clipping).
    fn applied_torques(&self) -> &[f64];
    /// Contact states, one per foot in the model's foot order.
    fn contacts(&self) -> &[ContactState];
    /// Whether the robot has fallen since the last reset (see [`FallCriteria`]).
    fn has_fallen(&self) -> bool;
}
