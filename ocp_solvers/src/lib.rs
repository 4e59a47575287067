//! # ocp_solvers — DDP, FDDP, box-DDP, box-FDDP and a dense KKT reference
//!
//! Solvers for [`ocp_core::ShootingProblem`]s (book: `docs/solvers.md`).
//!
//! | item | what it is |
//! |---|---|
//! | [`Solver`], [`SolveStatus`] | the interface: warm-started solve, trajectory, gains, measures |
//! | [`DdpSolver`], [`SolverKind`] | the DDP family (DDP, FDDP, box-DDP, box-FDDP) on one engine |
//! | [`riccati`] | the linear-quadratic layer: one knot's backward and forward step (tuned and reference), fixed shapes |
//! | [`BoxQp`] | projected-Newton box QP, the per-node subproblem of the box solvers |
//! | [`KktSolver`] | dense whole-trajectory Newton step, the reference of the tests |
//! | [`Callback`], [`VerboseCallback`], [`SolverLog`] | per-iteration reporting |
//! | [`SolverOptions`] | thresholds and schedules |

#![deny(missing_docs)]

mod box_qp;
mod callback;
mod ddp;
mod finite;
mod kernels;
mod kkt;
mod options;
pub mod riccati;
mod solve_args;
mod solver;

pub use box_qp::{BoxQp, BoxQpInfo};
pub use callback::{format_row, Callback, IterationInfo, SolverLog, VerboseCallback, VERBOSE_HEADER};
pub use ddp::{DdpSolver, SolverKind};
pub use kkt::KktSolver;
pub use ocp_core::cholesky::NotPositiveDefinite;
pub use options::SolverOptions;
pub use solve_args::{SolveArgs, DEFAULT_MAX_ITER};
pub use solver::{NonFiniteQuantity, SolveStatus, Solver};
