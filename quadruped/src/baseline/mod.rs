//! Convex-MPC QP baseline (paper §IX-A): the QP of Di Carlo et al. (paper ref. \[13\]) on the linear
//! OCP's data with hard friction constraints, solved by clarabel, and its comparison with the
//! linear DDP OCP (cone penalty, eq. 7).
//!
//! | piece | file |
//! |---|---|
//! | typed errors | `error.rs` |
//! | sparse QP assembly (`A_k, B_k, g_k` from [`crate::centroidal::CentroidalDynamics`]) | `qp_problem.rs` |
//! | the QP controller ([`ConvexMpcQp`]) | `convex_mpc.rs` |
//! | the paper's figures (the scenario is [`crate::mpc::Scenario::table_one`]) | `scenario.rs` |
//! | QP vs DDP force RMSE ([`compare_with_ddp`]) | `compare.rs` |

mod compare;
mod convex_mpc;
mod error;
mod qp_problem;
mod scenario;

pub use compare::{compare_on, compare_with_ddp, force_difference, QpComparison, DDP_MAX_ITERATIONS};
pub use convex_mpc::{ConvexMpcQp, QpSolution, QpStatus};
pub use error::QpError;
pub use scenario::{PAPER_DT, PAPER_NODES, PAPER_PERIOD};
