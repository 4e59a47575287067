//! Free forward dynamics `v̇ = ABA(q, v, τ(u))` as a differential action model (Crocoddyl's
//! `DifferentialActionModelFreeFwdDynamics`).

use super::actuation::Actuation;
use super::costs::{MultibodyCosts, MultibodyCostsData};
use super::point::MultibodyPoint;
use super::shared::{poison, terminal_point, MultibodyBase};
use crate::integrator::{DifferentialActionModel, DifferentialData};
use crate::multibody::{aba, aba_derivatives, kinematics_derivatives, Model, MultibodyState};
use ocp_core::{workspace, CheckOptions, CheckReport, ControlBounds, DVector, OcpError, Result, StateManifold};
use std::sync::Arc;

/// `v̇ = M(q)⁻¹(τ − h(q, v))` with `τ = S·u` (an [`Actuation`]), cost rate `ℓ(x, u)` from a
/// [`MultibodyCosts`]; derivatives `∂v̇/∂q`, `∂v̇/∂v` from [`aba_derivatives`] and
/// `∂v̇/∂u = M⁻¹S`. The terminal evaluation (Crocoddyl's `calc(x)`) computes the kinematics only
/// (no dynamics) and the same costs at `u = 0`.
pub struct FreeForwardDynamics {
    base: MultibodyBase,
}

/// Workspace: the shared point, the costs' data, `τ` and a zero control.
struct FreeWorkspace {
    point: MultibodyPoint,
    costs: MultibodyCostsData,
    tau: DVector<f64>,
    zero_u: DVector<f64>,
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
        let residual = self
            .base
            .costs
            .residual(name)
            .ok_or_else(|| OcpError::InvalidArgument(format!("the model has no cost named '{name}'")))?;
        let mut data = self.create_data();
        let mut point_at = |x: &[f64], u: &[f64], diff: bool, k: &mut dyn FnMut(&MultibodyPoint)| {
            self.eval(&mut data, x, Some(u), false);
            if diff {
                self.eval(&mut data, x, Some(u), true);
            }
            k(&workspace::<FreeWorkspace>(&mut data.workspace).point);
        };
        super::check::check_residual(name, residual.as_ref(), x, u, options, &mut point_at)
    }

    /// `(name, unweighted value)` of every cost item after the last `calc` on `data` (a data of
    /// this model; inactive items read 0), e.g. to report a solution's cost terms.
    pub fn cost_terms<'a>(&'a self, data: &'a DifferentialData) -> impl Iterator<Item = (&'a str, f64)> + 'a {
        let ws = data.workspace.as_ref().and_then(|w| w.downcast_ref::<FreeWorkspace>());
        let values = ws.map(|w| w.costs.values.as_slice()).unwrap_or(&[]);
        self.base.costs.items().zip(values).map(|((name, _, _), &v)| (name, v))
    }

    fn eval(&self, data: &mut DifferentialData, x: &[f64], u: Option<&[f64]>, diff: bool) {
        let b = &self.base;
        let model: &Model = &b.model;
        let ws = workspace::<FreeWorkspace>(&mut data.workspace);
        let (q, v) = x.split_at(model.nq);
        let Some(u) = u else {
            // Terminal: kinematics and costs at u = 0, no dynamics.
            let zero_u = ws.zero_u.as_slice();
            if !terminal_point(model, &mut ws.point, b.needs, (q, v), diff) {
                poison(data, diff);
            } else if diff {
                b.costs.calc_diff(&mut ws.costs, &ws.point, x, zero_u, 1.0, &mut data.l);
            } else {
                data.cost = b.costs.calc(&mut ws.costs, &ws.point, x, zero_u);
            }
            return;
        };
        b.actuation.apply(model, u, ws.tau.as_mut_slice());
        let p = &mut ws.point;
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
                let a = std::mem::take(&mut p.acceleration);
                let _ = kinematics_derivatives(model, &mut p.data, q, v, a.as_slice());
                p.acceleration = a;
            }
            p.complete_calc_diff(model, needs);
            b.costs.calc_diff(&mut ws.costs, p, x, u, 1.0, &mut data.l);
        } else {
            p.complete_calc(model, needs, v);
            data.cost = b.costs.calc(&mut ws.costs, p, x, u);
        }
    }
}

impl DifferentialActionModel for FreeForwardDynamics {
    fn nq(&self) -> usize {
        self.base.model.nq
    }
    fn nv(&self) -> usize {
        self.base.model.nv
    }
    fn nu(&self) -> usize {
        self.base.nu
    }
    fn name(&self) -> &str {
        &self.base.name
    }
    fn state(&self) -> Option<&Arc<dyn StateManifold>> {
        Some(&self.base.state)
    }
    fn control_bounds(&self) -> Option<&ControlBounds> {
        self.base.bounds.as_ref()
    }
    fn create_data(&self) -> DifferentialData {
        let b = &self.base;
        let ws = FreeWorkspace {
            point: MultibodyPoint::new(&b.model, 0, b.nu),
            costs: b.costs.create_data(),
            tau: DVector::zeros(b.model.nv),
            zero_u: DVector::zeros(b.nu),
        };
        DifferentialData::new(b.model.nv, b.nu).with_workspace(ws)
    }
    fn calc(&self, data: &mut DifferentialData, x: &[f64], u: &[f64]) {
        self.eval(data, x, Some(u), false);
    }
    fn calc_diff(&self, data: &mut DifferentialData, x: &[f64], u: &[f64]) {
        self.eval(data, x, Some(u), true);
    }
    fn calc_terminal(&self, data: &mut DifferentialData, x: &[f64]) {
        self.eval(data, x, None, false);
    }
    fn calc_diff_terminal(&self, data: &mut DifferentialData, x: &[f64]) {
        self.eval(data, x, None, true);
    }
}
