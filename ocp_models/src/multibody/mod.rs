//! Rigid-body kinematics and dynamics of kinematic trees (Featherstone's algorithms, Pinocchio's
//! conventions), for any robot described by a [`Model`].
//!
//! # Conventions (Pinocchio's)
//! - A floating base contributes `q = [p (3), quaternion (x, y, z, w) (4)]` (base position and
//!   orientation in the world) and `v = [v_B (3), ω_B (3)]`, the base linear and angular velocity
//!   **in the base frame** — the body twist of the base link, so `oṀ_B = oM_B [(v_B, ω_B)]^` and
//!   [`integrate`] uses the SE(3) exponential. A fixed base contributes nothing. The one-DoF joints
//!   (revolute, prismatic) follow, one coordinate each.
//! - Spatial vectors are stored linear part first: motions `(v, ω)`, forces `(f, n)`.
//! - Generalised forces are conjugate to `v`: with a floating base the first six entries are a base
//!   wrench in base axes about the base origin; the others joint torques or forces.
//! - Gravity is `model.gravity`, `(0, 0, −9.81)` by default (world `z` up).
//!
//! | concept | file | items |
//! |---|---|---|
//! | tree description: bodies, joints, limits, frames | `model.rs` | [`Model`], [`Body`], [`JointType`], [`JointLimits`], [`Frame`] |
//! | validating construction | `builder.rs` | [`ModelBuilder`], [`JointSpec`] |
//! | rigid transforms, SO(3) exp/log | `se3.rs` | [`Se3`], [`exp3`], [`log3`], [`skew`] |
//! | SE(3) tangent calculus: `log6`, `Jexp6`, `Jlog6`, adjoint | `se3_tangent.rs` | [`log6`], [`jexp6`], [`jlog6`], [`adjoint`] |
//! | the configuration manifold of `q` (SE(3) × ℝⁿ or ℝⁿ) | `configuration_space.rs` | [`ConfigurationSpace`] |
//! | the state manifold `x = (q, v)` | `state.rs` | [`MultibodyState`] |
//! | spatial motions and forces | `motion.rs` | [`Motion`], [`Force`] |
//! | spatial inertia | `inertia.rs` | [`SpatialInertia`] |
//! | preallocated workspace | `data.rs` | [`Data`] |
//! | root placement, neutral configuration, `q ⊕ v·dt` | `configuration.rs` | [`root_placement`], [`neutral`], [`integrate`], [`write_base`] |
//! | forward kinematics, frame velocities and accelerations | `kinematics.rs` | [`forward_kinematics`], [`frame_velocity`], [`frame_classical_acceleration`], [`ReferenceFrame`] |
//! | frame Jacobians | `jacobian.rs` | [`frame_jacobian_into`], [`shifted_point_jacobian`] |
//! | inverse dynamics (RNEA) | `rnea.rs` | [`rnea`], [`nonlinear_effects`], [`generalized_gravity`], [`coriolis_term`] |
//! | mass matrix (CRBA) | `crba.rs` | [`crba`] |
//! | forward dynamics, energies | `dynamics.rs` | [`forward_dynamics`], [`kinetic_energy`], [`potential_energy`] |
//! | forward dynamics by ABA (O(n)) | `aba.rs` | [`aba`] |
//! | `M(q)⁻¹` by the ABA recursions | `minverse.rs` | [`minverse`] |
//! | world-frame recursions of CRBA, ABA and the derivatives | `world.rs` | (internal) |
//! | 6×6 spatial operators | `spatial_matrix.rs` | (internal) |
//! | derivatives of inverse dynamics | `rnea_derivatives.rs` | [`rnea_derivatives`] |
//! | derivatives of forward dynamics | `aba_derivatives.rs` | [`aba_derivatives`] |
//! | frame velocity and acceleration derivatives | `kinematics_derivatives.rs` | [`kinematics_derivatives`], [`frame_velocity_derivatives`], [`frame_acceleration_derivatives`], [`frame_classical_acceleration_derivatives`], [`frame_acceleration`] |
//! | rigid contact dynamics (KKT by Schur complement, Baumgarte gains) and impulse dynamics | `contact_dynamics.rs` | [`ContactSet`], [`RigidContact`], [`ContactData`], [`contact_dynamics`], [`impulse_dynamics`] |
//! | derivatives of contact and impulse dynamics | `contact_derivatives.rs` | [`contact_dynamics_derivatives`], [`contact_derivatives_at_solution`], [`impulse_dynamics_derivatives`], [`ContactDerivatives`] |
//! | centre of mass, centroidal momentum | `momentum.rs` | [`center_of_mass`], [`com_jacobian_into`], [`centroidal_momentum`], [`centroidal_momentum_matrix_into`] |
//! | errors | `error.rs` | [`MultibodyError`] |
//! | models from URDF files | `urdf/` | [`model_from_urdf_str`], [`model_from_urdf_file`], [`RootJoint`], [`UrdfError`] |
//!
//! All algorithms write into a preallocated [`Data`] and return [`MultibodyError`] instead of
//! panicking.

// Index loops mirror the algorithms' equations (rows, columns, bodies); iterator chains would hide them.
#![allow(clippy::needless_range_loop)]

mod aba;
mod aba_derivatives;
mod builder;
mod configuration;
mod configuration_space;
mod contact_derivatives;
mod contact_dynamics;
mod crba;
mod data;
mod dynamics;
mod error;
mod inertia;
mod jacobian;
mod kinematics;
mod kinematics_derivatives;
mod minverse;
mod model;
mod momentum;
mod motion;
mod rnea;
mod rnea_derivatives;
mod se3;
mod se3_tangent;
mod spatial_matrix;
mod state;
pub mod urdf;
mod world;

pub use aba::aba;
pub use aba_derivatives::aba_derivatives;
pub use builder::{JointSpec, ModelBuilder};
pub use configuration::{integrate, neutral, root_placement, write_base};
pub use configuration_space::ConfigurationSpace;
pub use contact_derivatives::{
    contact_derivatives_at_solution, contact_dynamics_derivatives, impulse_dynamics_derivatives, ContactDerivatives,
};
pub use contact_dynamics::{contact_dynamics, impulse_dynamics, ContactData, ContactKind, ContactSet, RigidContact};
pub use crba::crba;
pub use data::Data;
pub use dynamics::{forward_dynamics, kinetic_energy, potential_energy};
pub use error::{MultibodyError, Result};
pub use inertia::SpatialInertia;
pub use jacobian::{frame_jacobian, frame_jacobian_into, shifted_point_jacobian};
pub use kinematics::{
    forward_kinematics, forward_kinematics_acc, forward_kinematics_vel, frame_acceleration_bias,
    frame_classical_acceleration, frame_placement, frame_velocity, ReferenceFrame,
};
pub use kinematics_derivatives::{
    frame_acceleration, frame_acceleration_derivatives, frame_classical_acceleration_derivatives,
    frame_velocity_derivatives, kinematics_derivatives,
};
pub use minverse::minverse;
pub use model::{Body, Frame, JointLimits, JointType, Model};
pub use momentum::{center_of_mass, centroidal_momentum, centroidal_momentum_matrix_into, com_jacobian_into};
pub use motion::{Force, Motion};
pub use rnea::{coriolis_term, generalized_gravity, nonlinear_effects, nonlinear_effects_same_q, rnea};
pub use rnea_derivatives::rnea_derivatives;
pub use se3::{exp3, log3, skew, Se3};
pub use se3_tangent::{adjoint, jexp3, jexp3_inverse, jexp6, jlog6, log6};
pub use state::MultibodyState;
pub use urdf::{model_from_urdf_file, model_from_urdf_str, RootJoint, UrdfError};

pub(crate) use kinematics::motion_pass;
pub(crate) use momentum::{com_jacobian_at_placements, subtree_coms};
