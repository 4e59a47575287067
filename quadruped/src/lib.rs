//! Solo-12 client of the `ocp` framework.
//!
//! - [`robot`]: rigid-body model (kinematic tree, Solo-12 description), kinematics and dynamics.
//! - [`sim`]: the [`sim::Simulator`] interface and the built-in point-foot physics simulator.

pub mod robot;
pub mod sim;
