//! The semi-implicit (symplectic) Euler integrator.

use super::{DifferentialActionModel, DifferentialData, IntegratorBase};
use ocp_core::{workspace, ActionData, ActionModel, ControlBounds, Result, StateManifold};
use std::sync::Arc;

/// Semi-implicit Euler discretisation of a [`DifferentialActionModel`] with step `dt`:
///
/// ```text
/// v⁺ = v + dt·a(q, v, u),   q⁺ = q + dt·v⁺ = q + dt·v + dt²·a
/// cost dt·ℓ(x, u);          terminal cost ℓ_T(x) (no dt, Crocoddyl's convention)
/// ```
///
/// Derivatives, with `A = ∂a/∂x = [A_q A_v]` and `A_u = ∂a/∂u`:
/// `Fx = [[I + dt²A_q, dt·I + dt²A_v], [dt·A_q, I + dt·A_v]]`, `Fu = [dt²A_u; dt·A_u]`, and
/// every cost block is `dt` times the cost rate's.
pub struct SemiImplicitEuler {
    base: IntegratorBase,
}

impl SemiImplicitEuler {
    /// Integrates `model` with step `dt > 0` (requires `nq = nv`).
    pub fn new(model: Arc<dyn DifferentialActionModel>, dt: f64) -> Result<Self> {
        Ok(Self { base: IntegratorBase::new(model, dt, "euler")? })
    }
    /// The time step.
    pub fn dt(&self) -> f64 {
        self.base.dt
    }
    /// The differential model.
    pub fn model(&self) -> &Arc<dyn DifferentialActionModel> {
        &self.base.model
    }
}

impl ActionModel for SemiImplicitEuler {
    fn state(&self) -> &Arc<dyn StateManifold> {
        &self.base.state
    }
    fn nu(&self) -> usize {
        self.base.model.nu()
    }
    fn control_bounds(&self) -> Option<&ControlBounds> {
        self.base.model.control_bounds()
    }
    fn name(&self) -> &str {
        &self.base.name
    }
    fn create_data(&self) -> ActionData {
        ActionData::for_model(self).with_workspace(self.base.model.create_data())
    }
    fn calc(&self, data: &mut ActionData, x: &[f64], u: &[f64]) {
        let diff = workspace::<DifferentialData>(&mut data.workspace);
        self.base.model.calc(diff, x, u);
        let (nv, dt) = (self.base.model.nv(), self.base.dt);
        let xn = data.xnext.as_mut_slice();
        for i in 0..nv {
            let v_next = x[nv + i] + dt * diff.a[i];
            xn[nv + i] = v_next;
            xn[i] = x[i] + dt * v_next;
        }
        data.cost = dt * diff.cost;
    }
    fn calc_diff(&self, data: &mut ActionData, x: &[f64], u: &[f64]) {
        let diff = workspace::<DifferentialData>(&mut data.workspace);
        self.base.model.calc_diff(diff, x, u);
        let (nv, dt) = (self.base.model.nv(), self.base.dt);
        let nu = diff.au.ncols();
        let mut fv = data.fx.view_mut((nv, 0), (nv, 2 * nv));
        fv.copy_from(&diff.ax);
        fv *= dt;
        let mut fq = data.fx.view_mut((0, 0), (nv, 2 * nv));
        fq.copy_from(&diff.ax);
        fq *= dt * dt;
        for i in 0..nv {
            data.fx[(i, i)] += 1.0;
            data.fx[(i, nv + i)] += dt;
            data.fx[(nv + i, nv + i)] += 1.0;
        }
        let mut fuv = data.fu.view_mut((nv, 0), (nv, nu));
        fuv.copy_from(&diff.au);
        fuv *= dt;
        let mut fuq = data.fu.view_mut((0, 0), (nv, nu));
        fuq.copy_from(&diff.au);
        fuq *= dt * dt;
        data.l.copy_scaled(&diff.l, dt);
    }
    fn calc_terminal(&self, data: &mut ActionData, x: &[f64]) {
        let diff = workspace::<DifferentialData>(&mut data.workspace);
        self.base.calc_terminal(diff, &mut data.cost, &mut data.xnext, x);
    }
    fn calc_diff_terminal(&self, data: &mut ActionData, x: &[f64]) {
        let diff = workspace::<DifferentialData>(&mut data.workspace);
        self.base.calc_diff_terminal(diff, &mut data.l, x);
    }
}
