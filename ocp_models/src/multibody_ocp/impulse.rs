//! Impulse dynamics at touchdown as a discrete action model (Crocoddyl's
//! `ActionModelImpulseFwdDynamics`).

use super::costs::{MultibodyCosts, MultibodyCostsData};
use super::point::{MultibodyPoint, Requirements};
use crate::multibody::{
    impulse_dynamics, impulse_dynamics_derivatives, kinematics_derivatives, ContactData, ContactDerivatives,
    ContactSet, Model, MultibodyState,
};
use ocp_core::{
    workspace, ActionData, ActionModel, CheckOptions, CheckReport, Location, OcpError, Result, StateManifold,
};
use std::sync::Arc;

/// The instantaneous velocity change of an impact on the contacts of a [`ContactSet`] with
/// restitution `e`: `x⁺ = (q, v⁺)`, `M(v⁺ − v⁻) = JᵀΛ`, `J v⁺ = −e J v⁻` ([`impulse_dynamics`]);
/// no control (`nu = 0`); cost `ℓ(x)` from a [`MultibodyCosts`] evaluated at the pre-impact
/// state, whose force residuals read the impulses `Λ`. Derivatives:
/// `Fx = [[I, 0], [∂v⁺/∂q, ∂v⁺/∂v⁻]]` from [`impulse_dynamics_derivatives`].
pub struct ImpulseDynamics {
    model: Arc<Model>,
    state: Arc<dyn StateManifold>,
    contacts: ContactSet,
    restitution: f64,
    costs: MultibodyCosts,
    needs: Requirements,
}

struct ImpulseWorkspace {
    point: MultibodyPoint,
    contact: ContactData,
    derivatives: ContactDerivatives,
    costs: MultibodyCostsData,
}

impl ImpulseDynamics {
    /// The impact of `state`'s model on `contacts` with restitution `restitution ∈ [0, 1]`, and
    /// `costs` (on `state`, `nu = 0`).
    pub fn new(
        state: Arc<MultibodyState>,
        contacts: ContactSet,
        restitution: f64,
        costs: MultibodyCosts,
    ) -> Result<Self> {
        let location = Location::Item("the impulse model");
        if !(0.0..=1.0).contains(&restitution) {
            return Err(OcpError::InvalidArgument(format!("restitution {restitution} is not in [0, 1]")));
        }
        if costs.nu() != 0 {
            return Err(OcpError::Dimension { what: "cost nu", location, expected: 0, found: costs.nu() });
        }
        if costs.state().ndx() != state.ndx() {
            return Err(OcpError::Dimension {
                what: "cost state ndx",
                location,
                expected: state.ndx(),
                found: costs.state().ndx(),
            });
        }
        let model = state.model().clone();
        let needs = costs.requirements();
        let state: Arc<dyn StateManifold> = state;
        Ok(Self { model, state, contacts, restitution, costs, needs })
    }
    /// The contacts.
    pub fn contacts(&self) -> &ContactSet {
        &self.contacts
    }
    /// The costs.
    pub fn costs(&self) -> &MultibodyCosts {
        &self.costs
    }

    /// Checks the Jacobians of cost `name`'s residual at `(x, u)` against central differences
    /// through this model's evaluation: columns `[r(x ⊕ h eⱼ) − r(x ⊕ −h eⱼ)] / 2h`, the step and
    /// tolerance of [`ocp_core::check`].
    pub fn check_residual(&self, name: &str, x: &[f64], u: &[f64], options: &CheckOptions) -> Result<CheckReport> {
        let residual = self
            .costs
            .residual(name)
            .ok_or_else(|| OcpError::InvalidArgument(format!("the model has no cost named '{name}'")))?;
        let mut data = self.create_data();
        let mut point_at = |x: &[f64], _u: &[f64], diff: bool, k: &mut dyn FnMut(&MultibodyPoint)| {
            self.eval(&mut data, x, false);
            if diff {
                self.eval(&mut data, x, true);
            }
            k(&workspace::<ImpulseWorkspace>(&mut data.workspace).point);
        };
        super::check::check_residual(name, residual.as_ref(), x, u, options, &mut point_at)
    }

    /// `(name, unweighted value)` of every cost item after the last `calc` on `data` (a data of
    /// this model; inactive items read 0), e.g. to report a solution's cost terms.
    pub fn cost_terms<'a>(&'a self, data: &'a ActionData) -> impl Iterator<Item = (&'a str, f64)> + 'a {
        let ws = data.workspace.as_ref().and_then(|w| w.downcast_ref::<ImpulseWorkspace>());
        let values = ws.map(|w| w.costs.values.as_slice()).unwrap_or(&[]);
        self.costs.items().zip(values).map(|((name, _, _), &v)| (name, v))
    }

    fn eval(&self, data: &mut ActionData, x: &[f64], diff: bool) {
        let model: &Model = &self.model;
        let ws = workspace::<ImpulseWorkspace>(&mut data.workspace);
        let (q, v) = x.split_at(model.nq);
        let (p, c, e) = (&mut ws.point, &self.contacts, self.restitution);
        let ok = if diff {
            impulse_dynamics_derivatives(model, &mut p.data, c, &mut ws.contact, &mut ws.derivatives, q, v, e)
        } else {
            impulse_dynamics(model, &mut p.data, c, &mut ws.contact, q, v, e)
        };
        if ok.is_err() {
            if diff {
                data.fx.fill(f64::NAN);
            } else {
                data.xnext.fill(f64::NAN);
                data.cost = f64::NAN;
            }
            return;
        }
        p.acceleration.copy_from(&ws.contact.solution);
        p.force.copy_from(&ws.contact.force);
        let nv = model.nv;
        if diff {
            let d = &ws.derivatives;
            data.fx.fill(0.0);
            data.fx.view_mut((0, 0), (nv, nv)).fill_with_identity();
            data.fx.view_mut((nv, 0), (nv, nv)).copy_from(&d.da_dq);
            data.fx.view_mut((nv, nv), (nv, nv)).copy_from(&d.da_dv);
            let nc = c.nc();
            p.force_dx.view_mut((0, 0), (nc, nv)).copy_from(&d.df_dq);
            p.force_dx.view_mut((0, nv), (nc, nv)).copy_from(&d.df_dv);
            if self.needs.velocities {
                // Residuals read the pre-impact twists: the frame derivatives at (q, v⁻, 0).
                p.acceleration.fill(0.0);
                let _ = kinematics_derivatives(model, &mut p.data, q, v, p.acceleration.as_slice());
                p.acceleration.copy_from(&ws.contact.solution);
            }
            p.complete_calc_diff(model, self.needs);
            self.costs.calc_diff(&mut ws.costs, p, x, &[], 1.0, &mut data.l);
        } else {
            data.xnext.as_mut_slice()[..model.nq].copy_from_slice(q);
            data.xnext.as_mut_slice()[model.nq..].copy_from_slice(p.acceleration.as_slice());
            p.complete_calc(model, self.needs, v);
            data.cost = self.costs.calc(&mut ws.costs, p, x, &[]);
        }
    }
}

impl ActionModel for ImpulseDynamics {
    fn state(&self) -> &Arc<dyn StateManifold> {
        &self.state
    }
    fn nu(&self) -> usize {
        0
    }
    fn name(&self) -> &str {
        "impulse dynamics"
    }
    fn create_data(&self) -> ActionData {
        let (m, c) = (&self.model, &self.contacts);
        let ws = ImpulseWorkspace {
            point: MultibodyPoint::new(m, c.nc(), 0),
            contact: ContactData::new(m, c),
            derivatives: ContactDerivatives::new(m, c),
            costs: self.costs.create_data(),
        };
        ActionData::for_model(self).with_workspace(ws)
    }
    fn calc(&self, data: &mut ActionData, x: &[f64], _u: &[f64]) {
        self.eval(data, x, false);
    }
    fn calc_diff(&self, data: &mut ActionData, x: &[f64], _u: &[f64]) {
        self.eval(data, x, true);
    }
}
