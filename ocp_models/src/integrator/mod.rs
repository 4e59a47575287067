//! Continuous-time second-order dynamics and the integrators that turn them into discrete
//! [`ocp_core::ActionModel`]s.
//!
//! | item | what |
//! |---|---|
//! | [`DifferentialActionModel`], [`DifferentialData`] | `a = f(q, v, u)`, cost rate `ℓ(x, u)` |
//! | [`SemiImplicitEuler`] | `v⁺ = v + dt·a`, `q⁺ = q + dt·v⁺`, cost `dt·ℓ` |
//! | [`Rk4`] | classical Runge–Kutta 4 on `ẋ = (v, a)`, cost `dt·ℓ(x, u)` |
//! | [`Pendulum`], [`CartPole`] | example differential models |

mod cartpole;
mod euler;
mod pendulum;
mod rk4;

pub use cartpole::{CartPole, CartPoleParams};
pub use euler::SemiImplicitEuler;
pub use pendulum::{Pendulum, PendulumParams};
pub use rk4::Rk4;

use ocp_core::{
    ControlBounds, CostDerivatives, DMatrix, DVector, Location, OcpError, Result, StateManifold, VectorState,
};
use std::any::Any;
use std::sync::Arc;

/// Buffers of a [`DifferentialActionModel`] on `x = (q, v)` (tangent `(δq, δv) ∈ ℝ^{2nv}`) with
/// `nu` controls.
#[derive(Debug)]
pub struct DifferentialData {
    /// Cost rate `ℓ(x, u)`.
    pub cost: f64,
    /// Acceleration `a = f(q, v, u)`, size `nv`.
    pub a: DVector<f64>,
    /// `∂a/∂x = [∂a/∂q ∂a/∂v]`, `nv × 2nv` (`∂/∂q` along the tangent of the configuration).
    pub ax: DMatrix<f64>,
    /// `∂a/∂u`, `nv × nu`.
    pub au: DMatrix<f64>,
    /// The derivatives of `ℓ` (of the cost rate; `Lx` has size `2nv`, the tangent of `x`).
    pub l: CostDerivatives,
    /// Model-specific buffers (e.g. the datas of its cost sums).
    pub workspace: Option<Box<dyn Any + Send + Sync>>,
}

impl DifferentialData {
    /// Zeroed buffers.
    pub fn new(nv: usize, nu: usize) -> Self {
        let nx = 2 * nv;
        Self {
            cost: 0.0,
            a: DVector::zeros(nv),
            ax: DMatrix::zeros(nv, nx),
            au: DMatrix::zeros(nv, nu),
            l: CostDerivatives::zeros(nx, nu),
            workspace: None,
        }
    }
    /// Attaches a model-specific workspace.
    pub fn with_workspace<W: Any + Send + Sync>(mut self, w: W) -> Self {
        self.workspace = Some(Box::new(w));
        self
    }
}

/// Continuous-time second-order dynamics on `x = (q, v)`: acceleration `a = f(q, v, u)` and
/// cost rate `ℓ(x, u)`, plus a terminal cost `ℓ_T(x)`. `x` lives in ℝ^{nq+nv} (`nq = nv`) unless
/// [`DifferentialActionModel::state`] names a manifold: then `q` lies on a configuration manifold
/// whose tangent has size `nv` (e.g. a floating base, [`crate::multibody::MultibodyState`]) and
/// derivatives are taken along the tangent `(δq, δv)`.
/// Same contract as [`ocp_core::ActionModel`] (model/data split, `calc_diff` after `calc` at the
/// same point, sizes assumed valid, no allocation).
pub trait DifferentialActionModel: Send + Sync {
    /// Size of the configuration `q`.
    fn nq(&self) -> usize;
    /// Size of the velocity `v`.
    fn nv(&self) -> usize;
    /// Number of controls.
    fn nu(&self) -> usize;
    /// Short name for reports.
    fn name(&self) -> &str {
        "differential model"
    }
    /// The state manifold of `x = (q, v)`, the product of the configuration manifold (tangent size
    /// `nv`) and ℝ^nv, tangent `(δq, δv)`. `None` (the default): ℝ^{nq+nv}, requiring `nq = nv`.
    fn state(&self) -> Option<&Arc<dyn StateManifold>> {
        None
    }
    /// Control bounds, passed on by the integrators.
    fn control_bounds(&self) -> Option<&ControlBounds> {
        None
    }
    /// Allocates every buffer.
    fn create_data(&self) -> DifferentialData;
    /// `data.a = f(q, v, u)`, `data.cost = ℓ(x, u)`.
    fn calc(&self, data: &mut DifferentialData, x: &[f64], u: &[f64]);
    /// `data.ax`, `data.au` and the cost derivatives at `(x, u)`.
    fn calc_diff(&self, data: &mut DifferentialData, x: &[f64], u: &[f64]);
    /// `data.cost = ℓ_T(x)`.
    fn calc_terminal(&self, data: &mut DifferentialData, x: &[f64]);
    /// `data.l.lx`, `data.l.lxx` of `ℓ_T` at `x`.
    fn calc_diff_terminal(&self, data: &mut DifferentialData, x: &[f64]);
}

/// What the integrators share: the differential model, the state `ℝ^{2nv}`, the step and the
/// terminal evaluation (`ℓ_T(x)` without `dt`, Crocoddyl's convention).
struct IntegratorBase {
    model: Arc<dyn DifferentialActionModel>,
    state: Arc<dyn StateManifold>,
    dt: f64,
    name: String,
}

impl IntegratorBase {
    fn new(model: Arc<dyn DifferentialActionModel>, dt: f64, scheme: &str) -> Result<Self> {
        let location = Location::Item("the integrator");
        crate::util::check_positive("dt", &location, dt)?;
        let (nq, nv) = (model.nq(), model.nv());
        let state: Arc<dyn StateManifold> = match model.state() {
            Some(state) => {
                for (what, expected, found) in
                    [("state nx (nq + nv)", nq + nv, state.nx()), ("state ndx (2 nv)", 2 * nv, state.ndx())]
                {
                    if expected != found {
                        return Err(OcpError::Dimension { what, location, expected, found });
                    }
                }
                state.clone()
            }
            None if nq != nv => {
                return Err(OcpError::Dimension {
                    what: "nq (a model without a state manifold is Euclidean: nq = nv)",
                    location,
                    expected: nv,
                    found: nq,
                })
            }
            None => Arc::new(VectorState::new(nq + nv)),
        };
        let name = format!("{scheme}({})", model.name());
        Ok(Self { model, state, dt, name })
    }

    /// `cost = ℓ_T(x)`, `xnext = x`, evaluated in `diff`.
    fn calc_terminal(&self, diff: &mut DifferentialData, cost: &mut f64, xnext: &mut DVector<f64>, x: &[f64]) {
        self.model.calc_terminal(diff, x);
        *cost = diff.cost;
        xnext.as_mut_slice().copy_from_slice(x);
    }

    /// `Lx, Lxx` of `ℓ_T` (no `dt`) into `out`, evaluated in `diff`.
    fn calc_diff_terminal(&self, diff: &mut DifferentialData, out: &mut CostDerivatives, x: &[f64]) {
        self.model.calc_diff_terminal(diff, x);
        out.lx.copy_from(&diff.l.lx);
        out.lxx.copy_from(&diff.l.lxx);
    }
}
