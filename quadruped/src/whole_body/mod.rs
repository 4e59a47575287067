//! Whole-body optimal control of Solo-12: trot and jump problems on the full rigid-body dynamics
//! (18 velocities, contact and impulse dynamics), built as Crocoddyl's quadruped gait example
//! builds them, so that both solve the same problem (book: `docs/whole-body.md`).
//!
//! | concept | file | items |
//! |---|---|---|
//! | the gait problems: node sequence, references, initial guess | `gaits.rs` | [`GaitBuilder`], [`GaitProblem`], [`GaitNode`], [`TrotParams`], [`JumpParams`] |
//! | the cost terms and their weights | `costs.rs` | [`FRICTION`] |
//! | the solution as time series (base, feet, torques, forces) | `trajectory.rs` | [`Trajectory`] |

mod costs;
mod gaits;
mod trajectory;

pub use costs::FRICTION;
pub use gaits::{GaitBuilder, GaitNode, GaitProblem, JumpParams, TrotParams, LEGS};
pub use trajectory::Trajectory;

use crate::robot::{solo12, solo12::FOOT_FRAMES};
use nalgebra::DVector;
use ocp_core::Result;
use std::sync::Arc;

/// The standing state of example-robot-data's Solo-12 (its SRDF's `standing` configuration,
/// zero velocity): base at 0.235 m, hips at ±0.1 rad, thighs ±0.8, knees ∓1.6.
pub fn solo12_standing() -> DVector<f64> {
    let q = [0.0, 0.0, 0.235, 0.0, 0.0, 0.0, 1.0, 0.1, 0.8, -1.6, -0.1, 0.8, -1.6, 0.1, -0.8, 1.6, -0.1, -0.8, 1.6];
    let mut x = DVector::zeros(19 + 18);
    x.as_mut_slice()[..19].copy_from_slice(&q);
    x
}

/// The gait builder of Solo-12 from [`solo12_standing`], with torque bounds `±torque_limit` N·m
/// for the box solvers (Crocoddyl's model carries its URDF's 1000 N·m; the motors give 2.7).
pub fn solo12_gaits(torque_limit: f64) -> Result<GaitBuilder> {
    GaitBuilder::new(Arc::new(solo12()), FOOT_FRAMES, solo12_standing(), torque_limit)
}
