//! Contact forward dynamics as a differential action model (Crocoddyl's
//! `DifferentialActionModelContactFwdDynamics`).

use super::actuation::Actuation;
use super::costs::MultibodyCosts;
use super::dynamics::{check_named_residual, cost_terms, Common, MultibodyDynamics};
use super::point::Requirements;
use super::shared::{poison, MultibodyBase};
use crate::integrator::{DifferentialActionModel, DifferentialData};
use crate::multibody::{
    contact_derivatives_at_solution, contact_dynamics, ContactData, ContactDerivatives, ContactSet, Model,
    MultibodyState,
};
use ocp_core::{workspace, CheckOptions, CheckReport, ControlBounds, DVector, OcpError, Result};
use std::sync::Arc;

/// The accelerations `v̇` and contact forces `λ` of rigid contacts (a [`ContactSet`]: the
/// contacts active at this node, with their Baumgarte gains) under `τ = S·u`,
/// `M v̇ = τ − h + Jᵀλ`, `J v̇ + a₀ = 0` ([`contact_dynamics`]), cost rate from a
/// [`MultibodyCosts`] whose force residuals read `λ`. Derivatives of `v̇` and `λ` from
/// [`crate::multibody::contact_derivatives_at_solution`] (reusing the factorisation of `calc`),
/// `∂/∂u = ∂/∂τ · S`. A gait switches contacts by giving each node the model of its own contact
/// set. Terminal evaluation (Crocoddyl's `calc(x)`): kinematics
/// and costs at `u = 0` without dynamics, the forces read as zero.
pub struct ContactForwardDynamics {
    base: MultibodyBase,
    contacts: ContactSet,
}

/// Workspace: the common part, the contact solver's buffers and `τ`.
pub(crate) struct ContactWorkspace {
    common: Common,
    contact: ContactData,
    derivatives: ContactDerivatives,
    tau: DVector<f64>,
}

impl ContactForwardDynamics {
    /// The dynamics of `state`'s model with `contacts` under `actuation`, with `costs` (on `state`,
    /// with the actuation's `nu`; force residuals built on this `contacts`).
    pub fn new(
        state: Arc<MultibodyState>,
        actuation: Actuation,
        contacts: ContactSet,
        costs: MultibodyCosts,
    ) -> Result<Self> {
        if contacts.nc() > state.model().nv {
            return Err(OcpError::InvalidArgument(format!(
                "{} contact rows exceed the model's {} degrees of freedom",
                contacts.nc(),
                state.model().nv
            )));
        }
        Ok(Self { base: MultibodyBase::new(state, actuation, costs, "contact forward dynamics")?, contacts })
    }
    /// Adds control bounds (e.g. torque limits), passed on by the integrators.
    pub fn with_control_bounds(mut self, bounds: ControlBounds) -> Result<Self> {
        self.base.set_bounds(bounds)?;
        Ok(self)
    }
    /// The contacts.
    pub fn contacts(&self) -> &ContactSet {
        &self.contacts
    }
    /// The costs.
    pub fn costs(&self) -> &MultibodyCosts {
        &self.base.costs
    }
    /// The quasi-static controls at the configuration of `x` (minimum-norm controls and contact
    /// forces balancing gravity; Crocoddyl's `quasiStatic`), for initial guesses.
    pub fn quasi_static(&self, x: &[f64]) -> Result<DVector<f64>> {
        let b = &self.base;
        let model: &Model = &b.model;
        if x.len() != model.nq + model.nv {
            return Err(OcpError::InvalidArgument(format!(
                "quasi-static controls: x has {} entries, expected {}",
                x.len(),
                model.nq + model.nv
            )));
        }
        let mut data = self.create_data();
        let ws = workspace::<ContactWorkspace>(&mut data.workspace);
        let zero = vec![0.0; model.nv];
        let point = &mut ws.common.point;
        contact_dynamics(model, &mut point.data, &self.contacts, &mut ws.contact, &x[..model.nq], &zero, &zero)
            .map_err(|e| OcpError::InvalidArgument(format!("quasi-static controls: {e}")))?;
        super::shared::quasi_static(model, b.actuation, &ws.contact.jacobian, &x[..model.nq])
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

impl MultibodyDynamics for ContactForwardDynamics {
    type Workspace = ContactWorkspace;
    fn base(&self) -> &MultibodyBase {
        &self.base
    }
    fn new_workspace(&self) -> ContactWorkspace {
        let (b, c) = (&self.base, &self.contacts);
        ContactWorkspace {
            common: Common::new(b, c.nc()),
            contact: ContactData::new(&b.model, c),
            derivatives: ContactDerivatives::new(&b.model, c),
            tau: DVector::zeros(b.model.nv),
        }
    }
    fn common(ws: &mut ContactWorkspace) -> &mut Common {
        &mut ws.common
    }
    fn common_ref(ws: &ContactWorkspace) -> &Common {
        &ws.common
    }
    fn eval_running(&self, data: &mut DifferentialData, x: &[f64], u: &[f64], diff: bool) {
        let b = &self.base;
        let model: &Model = &b.model;
        let ws = workspace::<ContactWorkspace>(&mut data.workspace);
        let (q, v) = x.split_at(model.nq);
        b.actuation.apply(model, u, ws.tau.as_mut_slice());
        let com = &mut ws.common;
        let p = &mut com.point;
        let (c, tau) = (&self.contacts, ws.tau.as_slice());
        let ok = if diff {
            // `calc` left the solution at this point in `ws.contact` (calc_diff follows calc).
            contact_derivatives_at_solution(model, &mut p.data, c, &ws.contact, &mut ws.derivatives, q, v)
        } else {
            contact_dynamics(model, &mut p.data, c, &mut ws.contact, q, v, tau)
        };
        if ok.is_err() {
            poison(data, diff);
            return;
        }
        p.acceleration.copy_from(&ws.contact.solution);
        p.force.copy_from(&ws.contact.force);
        data.a.copy_from(&p.acceleration);
        // The contact solver leaves the body twists (and, for the derivatives, the frame
        // derivative quantities) in the data.
        let needs = Requirements { velocities: false, ..b.needs };
        if diff {
            let (nv, nu, o) = (model.nv, b.nu, b.actuation.offset(model));
            let d = &ws.derivatives;
            data.ax.view_mut((0, 0), (nv, nv)).copy_from(&d.da_dq);
            data.ax.view_mut((0, nv), (nv, nv)).copy_from(&d.da_dv);
            data.au.copy_from(&d.da_dtau.columns(o, nu));
            let nc = c.nc();
            p.force_dx.view_mut((0, 0), (nc, nv)).copy_from(&d.df_dq);
            p.force_dx.view_mut((0, nv), (nc, nv)).copy_from(&d.df_dv);
            p.force_du.copy_from(&d.df_dtau.columns(o, nu));
            p.complete_calc_diff(model, needs);
            b.costs.calc_diff(&mut com.costs, p, x, u, 1.0, &mut data.l);
        } else {
            p.complete_calc(model, needs, v);
            data.cost = b.costs.calc(&mut com.costs, p, x, u);
        }
    }
}
