//! # ocp_core — the framework's foundation
//!
//! The vocabulary of optimal control on shooting problems, shared by every model and solver
//! (book: `docs/architecture.md`):
//!
//! | concept | items |
//! |---|---|
//! | state manifolds (`⊕`, `⊖` and their Jacobians) | [`StateManifold`], [`VectorState`], [`ProductState`] |
//! | discrete action models and their data | [`ActionModel`], [`ActionData`], [`ControlBounds`] |
//! | the derivatives of a cost `ℓ(x, u)` (gradient and Hessian blocks) | [`CostDerivatives`] |
//! | the shooting problem, its nodes updated in place | [`ShootingProblem`], [`Node`], [`downcast::AsAnyMut`] |
//! | a horizon moved in place from one solve to the next (MPC) | [`RecedingHorizon`], [`HorizonNode`] |
//! | static parameters in the state | [`ParametricActionModel`], [`HoldNode`], [`ParameterUpdateNode`] |
//! | the derivative checker | [`check_action_model`], [`check_terminal_model`], [`check_state`] |
//! | errors | [`OcpError`], [`Location`] |
//! | proving hot paths allocation-free in tests | [`alloc_count`] |
//! | run-time AVX2/FMA selection and 4-lane arithmetic for vectorised kernels | [`simd`] |
//! | the dense Cholesky factorisation and its triangular solves, in place | [`cholesky`] |
//!
//! Linear algebra: nalgebra's dynamic, column-major [`DVector`]/[`DMatrix`] in every data, so
//! the solvers' kernels work on their contiguous slices without copying.

#![deny(missing_docs)]

pub mod action;
pub mod alloc_count;
pub mod check;
pub mod cholesky;
pub mod cost_derivatives;
#[doc(hidden)]
pub mod doc_support;
pub mod downcast;
pub mod error;
pub mod linalg;
pub mod parametric;
pub mod problem;
pub mod receding_horizon;
pub mod simd;
pub mod state;

pub use action::{check_point, workspace, ActionData, ActionModel, ControlBounds, DataBlock, DataShape};
pub use check::{check_action_model, check_state, check_terminal_model, BlockReport, CheckOptions, CheckReport};
pub use cost_derivatives::CostDerivatives;
pub use error::{Location, OcpError, Result};
pub use linalg::{Argument, AssignOp, DMatrix, DVector};
pub use parametric::{
    HoldNode, ParameterUpdate, ParameterUpdateNode, ParametricActionModel, ParametricCost, ParametricData,
    ParametricShape,
};
pub use problem::{Node, ShootingProblem};
pub use receding_horizon::{HorizonNode, RecedingHorizon};
pub use state::{ProductState, StateManifold, VectorState};
