//! # ocp_models — reusable models for `ocp_core`
//!
//! Discrete [`ocp_core::ActionModel`]s ready to put in a [`ocp_core::ShootingProblem`], and the
//! pieces to build more (all follow the model/data split: models describe, datas created by
//! `create_data` hold every buffer, and `calc`/`calc_diff` never allocate). Book:
//! `docs/architecture.md` (the traits these implement) and `docs/tutorial.md` (writing a model
//! of your own, checking its derivatives, solving it).
//!
//! | concept | file | items |
//! |---|---|---|
//! | linear-quadratic regulator `x⁺ = Ax + Bu + f`, quadratic cost | `lqr.rs` | [`LqrModel`] |
//! | Crocoddyl's unicycle | `unicycle.rs` | [`Unicycle`] |
//! | finite-difference derivatives of any model | `numdiff.rs` | [`NumDiffActionModel`] |
//! | activations `a(r)` | `activation/` | [`Activation`], [`QuadraticActivation`], [`WeightedQuadraticActivation`], [`QuadraticBarrierActivation`], [`SmoothAbsActivation`] |
//! | residuals `r(x, u)` and the structure of their Jacobians | `residual/` | [`Residual`], [`ResidualData`], [`JacobianBlock`], [`StateResidual`], [`ControlResidual`], [`LinearResidual`] |
//! | costs, `ℓ = a(r(x, u))`, accumulated into an [`ocp_core::CostDerivatives`] | `cost.rs` | [`Cost`], [`CostData`], [`ResidualCost`] |
//! | the Gauss–Newton products `Rᵀa_r`, `RaᵀA_rr Rb` of a residual cost | `gauss_newton.rs` | |
//! | weighted sums of named costs; running + terminal pair | `cost_sum.rs` | [`CostSum`], [`StageCosts`] |
//! | diagonal quadratics of a shifted state or control, evaluated by a cost sum without the layers | `diagonal_quadratic.rs` | [`DiagonalQuadratic`], [`ShiftedIdentity`], [`DiagonalWeights`] |
//! | rigid-body kinematics and dynamics of kinematic trees (FK, Jacobians, RNEA, CRBA, CoM, centroidal momentum) | `multibody/` | [`multibody::Model`], [`multibody::ModelBuilder`], [`multibody::Data`] |
//! | action models and costs on rigid-body dynamics (free, contact, impulse dynamics; frame, CoM, force, friction-cone residuals) | `multibody_ocp/` | [`multibody_ocp::FreeForwardDynamics`], [`multibody_ocp::ContactForwardDynamics`], [`multibody_ocp::ImpulseDynamics`], [`multibody_ocp::MultibodyCosts`] |
//! | continuous-time models and integrators | `integrator/` | [`DifferentialActionModel`], [`DifferentialData`], [`SemiImplicitEuler`], [`Rk4`], [`Pendulum`], [`CartPole`] |
//!
//! Building a model from costs: put [`ResidualCost`]s in a [`CostSum`] (running) and another
//! (terminal), pair them in [`StageCosts`], and give that to [`Unicycle::with_costs`],
//! [`Pendulum::with_costs`] or [`CartPole::with_costs`] — or evaluate it from your own model's
//! `calc`/`calc_diff` straight into its data's derivatives (the field `l`, borrowed apart from the
//! workspace that holds the [`StageCostsData`]):
//! `costs.calc_diff(workspace::<StageCostsData>(&mut data.workspace), x, u, 1.0, &mut data.l)`.
//!
//! ```
//! use ocp_core::{check_action_model, CheckOptions};
//! use ocp_models::{Pendulum, PendulumParams, Rk4};
//! use std::sync::Arc;
//! let model = Rk4::new(Arc::new(Pendulum::new(PendulumParams::default()).unwrap()), 0.05).unwrap();
//! check_action_model(&model, &[0.3, -0.2], &[0.5], &CheckOptions::default()).unwrap().assert_passed();
//! ```

#![deny(missing_docs)]

pub mod activation;
pub mod cost;
pub mod cost_sum;
pub mod diagonal_quadratic;
mod gauss_newton;
pub mod integrator;
pub mod lqr;
pub mod multibody;
pub mod multibody_ocp;
pub mod numdiff;
pub mod residual;
pub mod unicycle;
mod util;

pub use activation::{
    Activation, QuadraticActivation, QuadraticBarrierActivation, SmoothAbsActivation, WeightedQuadraticActivation,
};
pub use cost::{Cost, CostData, ResidualCost};
pub use cost_sum::{CostSum, StageCosts, StageCostsData};
pub use diagonal_quadratic::{DiagonalQuadratic, DiagonalWeights, ShiftedIdentity, Variable};
pub use integrator::{
    CartPole, CartPoleParams, DifferentialActionModel, DifferentialData, Pendulum, PendulumParams, Rk4,
    SemiImplicitEuler,
};
pub use lqr::LqrModel;
pub use numdiff::NumDiffActionModel;
pub use residual::{ControlResidual, JacobianBlock, LinearResidual, Residual, ResidualData, StateResidual};
pub use unicycle::Unicycle;
