//! Action models and costs on rigid-body dynamics (Crocoddyl's multibody layer): free and
//! contact forward dynamics as [`crate::DifferentialActionModel`]s (integrated by
//! [`crate::SemiImplicitEuler`] on the [`crate::multibody::MultibodyState`] manifold), impulse
//! dynamics as an [`ocp_core::ActionModel`], and the residuals of whole-body OCPs.
//!
//! | concept | file | items |
//! |---|---|---|
//! | `τ = S·u` | `actuation.rs` | [`Actuation`] |
//! | what a model computed at `(x, u)`, read by residuals | `point.rs` | [`MultibodyPoint`], [`Requirements`] |
//! | residuals reading the point; every plain residual is one | `residual.rs` | [`MultibodyResidual`] |
//! | frame placement, translation, velocity | `frame.rs` | [`FramePlacementResidual`], [`FrameTranslationResidual`], [`FrameVelocityResidual`] |
//! | centre of mass | `com.rs` | [`ComPositionResidual`] |
//! | contact force tracking and the friction cone | `contact_force.rs` | [`ContactForceResidual`], [`FrictionCone`], [`FrictionConeResidual`] |
//! | joint limits as a barrier cost | `state_bounds.rs` | [`joint_limits`] |
//! | weighted sums of named residual costs | `costs.rs` | [`MultibodyCosts`], [`MultibodyCostsData`] |
//! | free forward dynamics | `free_forward.rs` | [`FreeForwardDynamics`] |
//! | contact forward dynamics | `contact_forward.rs` | [`ContactForwardDynamics`] |
//! | impulse dynamics | `impulse.rs` | [`ImpulseDynamics`] |
//! | the shared fields of the models | `shared.rs` | (internal) |
//! | the differential-model plumbing the free and contact models share | `dynamics.rs` | (internal) |
//! | finite-difference check of a residual through its model | `check.rs` | `check_residual` methods of the models |
//!
//! Every model keeps Crocoddyl's conventions: tangent `(δq, δv)` with Pinocchio's `q ⊕ δq`,
//! contact forces in the contact's axes, Gauss–Newton cost Hessians, and a terminal evaluation
//! (`calc_terminal`, Crocoddyl's `calc(x)`) of the kinematics and the costs at `u = 0`, without
//! dynamics (accelerations and contact forces read as zero).

mod actuation;
mod check;
mod com;
mod contact_force;
mod contact_forward;
mod costs;
mod dynamics;
mod frame;
mod free_forward;
mod impulse;
mod point;
mod residual;
mod shared;
mod state_bounds;

pub use actuation::Actuation;
pub use com::ComPositionResidual;
pub use contact_force::{ContactForceResidual, FrictionCone, FrictionConeResidual};
pub use contact_forward::ContactForwardDynamics;
pub use costs::{MultibodyCosts, MultibodyCostsData};
pub use frame::{FramePlacementResidual, FrameTranslationResidual, FrameVelocityResidual};
pub use free_forward::FreeForwardDynamics;
pub use impulse::ImpulseDynamics;
pub use point::{MultibodyPoint, Requirements};
pub use residual::MultibodyResidual;
pub use state_bounds::joint_limits;
