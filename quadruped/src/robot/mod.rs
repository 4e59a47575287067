//! Rigid-body kinematics and dynamics of a floating-base kinematic tree, and the Solo-12 description.
//!
//! # Conventions (Pinocchio's free-flyer convention)
//! - `q = [p (3), quaternion (x, y, z, w) (4), q_1 … q_n]`: base position and orientation in the world,
//!   then the revolute joint angles. For Solo-12 the joints are FL, FR, HL, HR × HAA, HFE, KFE (`nq = 19`).
//! - `v = [v_B (3), ω_B (3), q̇_1 … q̇_n]`: base linear and angular velocity **in the base frame**, then
//!   joint velocities (`nv = 18`). The base twist is the body twist of the base link, so `q̇` of the
//!   base is `oṀ_B = oM_B [(v_B, ω_B)]^` and [`integrate`] uses the SE(3) exponential.
//! - Spatial vectors are stored linear part first: motions `(v, ω)`, forces `(f, n)`.
//! - Generalised forces conjugate to `v`: the first six entries are a base wrench in base axes about
//!   the base origin; the others joint torques.
//! - The world `z` axis points up; gravity is `model.gravity = (0, 0, −9.81)`.
//!
//! # Algorithms
//! Forward kinematics ([`forward_kinematics`], `_vel`, `_acc`), frame Jacobians
//! ([`frame_jacobian_into`], local or world-aligned), frame acceleration bias `J̇v`
//! ([`frame_acceleration_bias`]), RNEA ([`rnea`], [`nonlinear_effects`], [`generalized_gravity`]),
//! CRBA ([`crba`]), forward dynamics ([`forward_dynamics`]), energies, CoM and its Jacobian, centroidal
//! momentum and its matrix, and analytic leg IK ([`LegGeometry`]). All write into a preallocated
//! [`Data`] and return [`RobotError`] instead of panicking.

// Index loops mirror the algorithms' equations (rows, columns, bodies); iterator chains would hide them.
#![allow(clippy::needless_range_loop)]

mod configuration;
mod crba;
mod data;
mod dynamics;
mod error;
mod inertia;
mod jacobian;
mod kinematics;
mod leg_ik;
mod model;
mod momentum;
mod motion;
mod rnea;
mod se3;
pub mod solo12;

pub use configuration::{base_placement, integrate, neutral, write_base};
pub use crba::crba;
pub use data::Data;
pub use dynamics::{forward_dynamics, kinetic_energy, potential_energy};
pub use error::{Result, RobotError};
pub use inertia::SpatialInertia;
pub use jacobian::{frame_jacobian, frame_jacobian_into, shifted_point_jacobian};
pub use kinematics::{
    forward_kinematics, forward_kinematics_acc, forward_kinematics_vel, frame_acceleration_bias,
    frame_classical_acceleration, frame_placement, frame_velocity, ReferenceFrame,
};
pub use leg_ik::{KneeBend, LegGeometry};
pub use model::{Body, Frame, JointType, Model, ModelBuilder, RevoluteSpec};
pub use momentum::{center_of_mass, centroidal_momentum, centroidal_momentum_matrix_into, com_jacobian_into};
pub use motion::{Force, Motion};
pub(crate) use rnea::nonlinear_effects_same_q;
pub use rnea::{coriolis_term, generalized_gravity, nonlinear_effects, rnea};
pub use se3::{exp3, log3, skew, Se3};
pub use solo12::solo12;
