//! # ocp — optimal control on shooting problems
//!
//! Facade over the framework crates; see the book in `docs/` (start at `docs/README.md`).
//!
//! - [`core`]: state manifolds, action models and their data, shooting problems, parametric
//!   augmentation, the finite-difference derivative checker.
//! - [`models`]: reusable models (LQR, unicycle, costs and activations, integrators, numerical
//!   differentiation).
//! - [`solvers`]: DDP, FDDP, box-DDP, box-FDDP and a dense KKT reference.

pub use ocp_core as core;
pub use ocp_models as models;
pub use ocp_solvers as solvers;
