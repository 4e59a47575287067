//! Solo-12 client of the `ocp` framework: the controllers of Corbères et al. (ICRA 2021) and the
//! experiments of its results section. Book: `docs/overview.md`, one page per OCP
//! (`docs/ocp-*.md`), `docs/mpc.md`, `docs/closed-loop.md`, `docs/simulator.md`,
//! `docs/results.md`.
//!
//! - [`baseline`]: the convex-MPC QP of paper ref. \[13\] (clarabel, hard friction cone) against the linear DDP OCP.
//! - [`centroidal`]: the centroidal OCP models of the four controllers (linear, non-linear, footstep, Δt).
//! - [`closed_loop`]: gait → footsteps → MPC → WBC → simulator, with metrics.
//! - `cli` (feature `cli`, default): the subcommands of the `quadruped` binary.
//! - [`mpc`]: the model predictive controller over the four OCPs.
//! - [`robot`]: rigid-body model (kinematic tree, Solo-12 description), kinematics and dynamics.
//! - [`study`]: the paper's experiments (viable regions, push recovery) and the study report.
//! - [`sim`]: the [`sim::Simulator`] interface and the built-in point-foot physics simulator.
//! - [`wbc`]: the 1 kHz whole-body controller (swing trajectories, inverse-dynamics QP, joint PD).
//! - [`whole_body`]: whole-body trot and jump OCPs on the full rigid-body dynamics (Crocoddyl's gait example).

pub mod baseline;
pub mod centroidal;
#[cfg(feature = "cli")]
pub mod cli;
pub mod closed_loop;
pub mod mpc;
pub mod planning;
pub mod robot;
pub mod sim;
pub mod study;
pub mod wbc;
pub mod whole_body;
