//! Whole-body controller (1 kHz): swing-foot trajectories, the inverse-dynamics QP and the joint
//! PD + feed-forward of the original TSID controller (paper Fig. 2, §VIII; `paper-code-facts.md` §4).
//!
//! One tick ([`WholeBodyController::step`]) at the measured state `(q, v)`:
//! 1. `M(q)` (CRBA), `h(q, v)` (RNEA), foot Jacobians and drifts `J̇v`;
//! 2. the QP over `x = [v̇; f]` ([`InverseDynamicsQp`]):
//!    `min ½Σ_k w_k‖A_k x − b_k‖² + ½ε‖x‖²` subject to
//!    `M_b v̇ + h_b = J_{c,b}ᵀ f` (unactuated dynamics), `J_c v̇ = a*_c − J̇_c v` (stance feet), and per
//!    stance foot `f_min ≤ f_z ≤ f_max`, `|f_x|, |f_y| ≤ μ' f_z`; tasks: swing feet (PD on
//!    [`SwingTrajectory`], w 1000), base roll/pitch (and height) (w 100), posture (w 1), forces close
//!    to the MPC's (w 1000). The equalities are eliminated by a null-space basis ([`NullSpace`]),
//!    leaving 12 variables solved by a dense Goldfarb–Idnani active-set method ([`DenseQp`]);
//! 3. `τ_ff = M_a v̇ + h_a − J_{c,a}ᵀ f`, then `τ = sat(τ_ff + P(q_des − q) + D(v_des − v))` ([`JointPd`];
//!    `P = D = 0` by default: on the measured state the original's gains amplify the swing).
//!
//! Nothing allocates per tick after construction.

// Index loops mirror the equations (rows, columns, joints); iterator chains would hide them.
#![allow(clippy::needless_range_loop)]

mod controller;
mod dense_qp;
mod error;
mod nullspace;
mod pd;
mod qp;
mod settings;
mod swing;
mod swing_feet;

pub use controller::{BaseReference, FootState, WbcInput, WbcOutput, WholeBodyController};
pub use dense_qp::{DenseQp, QpReport};
pub use error::WbcError;
pub use nullspace::NullSpace;
pub use pd::JointPd;
pub use qp::{ForceLimits, InverseDynamicsQp, ReducedQp, MAX_CONTACTS, MAX_TASK_ROWS};
pub use settings::{TaskGains, WbcSettings};
pub use swing::{bump, SwingLock, SwingParams, SwingSample, SwingTrajectory};
pub use swing_feet::SwingFeet;
