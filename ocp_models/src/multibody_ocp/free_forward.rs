//! Free forward dynamics `v̇ = ABA(q, v, τ(u))` as a differential action model (Crocoddyl's
//! `DifferentialActionModelFreeFwdDynamics`).

use super::actuation::Actuation;
use super::costs::MultibodyCosts;
use super::dynamics::{check_named_residual, cost_terms, Common, MultibodyDynamics};
use super::shared::{poison, MultibodyBase};
use crate::integrator::DifferentialData;
use crate::multibody::{aba, aba_derivatives, kinematics_derivatives, Model, MultibodyState};
use ocp_core::{workspace, CheckOptions, CheckReport, ControlBounds, DVector, Result};
use std::sync::Arc;

/// `v̇ = M(q)⁻¹(τ − h(q, v))` with `τ = S·u` (an [`Actuation`]), cost rate `ℓ(x, u)` from a
/// [`MultibodyCosts`]; derivatives `∂v̇/∂q`, `∂v̇/∂v` from [`aba_derivatives`] and
/// `∂v̇/∂u = M⁻¹S`. The terminal evaluation (Crocoddyl's `calc(x)`) computes the kinematics only
/// (no dynamics) and the same costs at `u = 0`.
pub struct FreeForwardDynamics {
    base: MultibodyBase,
}

/// Workspace: the common part and `τ`.
pub(crate) struct FreeWorkspace {
    common: Common,
    tau: DVector<f64>,
}

impl FreeForwardDynamics {
    /// The free dynamics of `state`'s model under `actuation`, with `costs` (on `state`, with the
    /// actuation's `nu`).
    pub fn new(state: Arc<MultibodyState>, actuation: Actuation, costs: MultibodyCosts) -> Result<Self> {
        Ok(Self { base: MultibodyBase::new(state, actuation, costs, "free forward dynamics")? })
    }
    /// Adds control bounds (e.g. torque limits), passed on by the integrators.
    pub fn with_control_bounds(mut self, bounds: ControlBounds) -> Result<Self> {
        self.base.set_bounds(bounds)?;
        Ok(self)
    }
    /// The costs.
    pub fn costs(&self) -> &MultibodyCosts {
        &self.base.costs
    }
    /// The quasi-static controls at the configuration of `x` (the least-squares controls against
    /// gravity, Crocoddyl's `quasiStatic`), for initial guesses.
    pub fn quasi_static(&self, x: &[f64]) -> Result<DVector<f64>> {
        let model: &Model = &self.base.model;
        if x.len() != model.nq + model.nv {
            return Err(ocp_core::OcpError::InvalidArgument(format!(
                "quasi-static controls: x has {} entries, expected {}",
                x.len(),
                model.nq + model.nv
            )));
        }
        let none = nalgebra::DMatrix::zeros(0, model.nv);
        super::shared::quasi_static(model, self.base.actuation, &none, &x[..model.nq])
    }

    /// Checks the Jacobians of cost `name`'s residual at `(x, u)` against central differences
    /// through this model's evaluation: columns `[r(x ⊕ h eⱼ) − r(x ⊕ −h eⱼ)] / 2h`, the step and
    /// tolerance of [`ocp_core::check`].
    pub fn check_residual(&self, name: &str, x: &[f64], u: &[f64], options: &CheckOptions) -> Result<CheckReport> {
        check_named_residual(self, name, x, u, options)
    }

    /// `(name, unweighted value)` of every cost item after the last `calc` on `data` (a data of
    /// this model; inactive items read 0), e.g. to report a solution's cost terms.
    pub fn cost_terms<'a>(&'a self, data: &'a DifferentialData) -> impl Iterator<Item = (&'a str, f64)> + 'a {
        cost_terms(self, data)
    }
}

impl MultibodyDynamics for FreeForwardDynamics {
    type Workspace = FreeWorkspace;
    fn base(&self) -> &MultibodyBase {
        &self.base
    }
    fn new_workspace(&self) -> FreeWorkspace {
        FreeWorkspace { common: Common::new(&self.base, 0), tau: DVector::zeros(self.base.model.nv) }
    }
    fn common(ws: &mut FreeWorkspace) -> &mut Common {
        &mut ws.common
    }
    fn common_ref(ws: &FreeWorkspace) -> &Common {
        &ws.common
    }
    fn eval_running(&self, data: &mut DifferentialData, x: &[f64], u: &[f64], diff: bool) {
        let b = &self.base;
        let model: &Model = &b.model;
        let ws = workspace::<FreeWorkspace>(&mut data.workspace);
        let (q, v) = x.split_at(model.nq);
        b.actuation.apply(model, u, ws.tau.as_mut_slice());
        let c = &mut ws.common;
        let p = &mut c.point;
        let ok = if diff {
            aba_derivatives(model, &mut p.data, q, v, ws.tau.as_slice()).is_ok()
        } else {
            aba(model, &mut p.data, q, v, ws.tau.as_slice()).is_ok()
        };
        if !ok {
            poison(data, diff);
            return;
        }
        p.acceleration.copy_from(&p.data.ddq);
        data.a.copy_from(&p.acceleration);
        let needs = b.needs;
        if diff {
            let nv = model.nv;
            data.ax.view_mut((0, 0), (nv, nv)).copy_from(&p.data.ddq_dq);
            data.ax.view_mut((0, nv), (nv, nv)).copy_from(&p.data.ddq_dv);
            let o = b.actuation.offset(model);
            data.au.copy_from(&p.data.minv.columns(o, data.au.ncols()));
            if needs.velocities {
                let _ = kinematics_derivatives(model, &mut p.data, q, v, p.acceleration.as_slice());
            }
            p.complete_calc_diff(model, needs);
            b.costs.calc_diff(&mut c.costs, p, x, u, 1.0, &mut data.l);
        } else {
            p.complete_calc(model, needs, v);
            data.cost = b.costs.calc(&mut c.costs, p, x, u);
        }
    }
}
