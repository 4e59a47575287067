//! The semi-implicit (symplectic) Euler integrator.

use super::{DifferentialActionModel, DifferentialData, IntegratorBase};
use ocp_core::linalg::mview_mut;
use ocp_core::{workspace, ActionData, ActionModel, Argument, AssignOp, ControlBounds, DVector, Result, StateManifold};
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
///
/// On a state manifold (Crocoddyl's `IntegratedActionModelEuler`): `x⁺ = x ⊕ δx` with
/// `δx = (dt·v⁺, dt·a)`, so `q⁺ = q ⊕ dt·v⁺`, and, with `J₁`, `J₂` the Jacobians of `x ⊕ δx` with
/// respect to `x` and `δx`, `Fx = J₁ + J₂·∂δx/∂x`, `Fu = J₂·∂δx/∂u`, where
/// `∂δx/∂x = [[dt²A_q, dt·I + dt²A_v], [dt·A_q, dt·A_v]]` and `∂δx/∂u = [dt²A_u; dt·A_u]`.
pub struct SemiImplicitEuler {
    base: IntegratorBase,
}

/// The differential model's data and the step `δx` (manifold case).
struct EulerWorkspace {
    diff: DifferentialData,
    dx: DVector<f64>,
}

impl SemiImplicitEuler {
    /// Integrates `model` with step `dt > 0` (on its state manifold, or ℝ^{2nv} when it has none).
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
        let ws = EulerWorkspace { diff: self.base.model.create_data(), dx: DVector::zeros(2 * self.base.model.nv()) };
        ActionData::for_model(self).with_workspace(ws)
    }
    fn calc(&self, data: &mut ActionData, x: &[f64], u: &[f64]) {
        let ws = workspace::<EulerWorkspace>(&mut data.workspace);
        self.base.model.calc(&mut ws.diff, x, u);
        let (nq, nv, dt) = (self.base.model.nq(), self.base.model.nv(), self.base.dt);
        if self.base.state.is_vector_space() {
            let xn = data.xnext.as_mut_slice();
            for i in 0..nv {
                let v_next = x[nv + i] + dt * ws.diff.a[i];
                xn[nv + i] = v_next;
                xn[i] = x[i] + dt * v_next;
            }
        } else {
            for i in 0..nv {
                let a = ws.diff.a[i];
                ws.dx[i] = dt * (x[nq + i] + dt * a);
                ws.dx[nv + i] = dt * a;
            }
            self.base.state.integrate(x, ws.dx.as_slice(), data.xnext.as_mut_slice());
        }
        data.cost = dt * ws.diff.cost;
    }
    fn calc_diff(&self, data: &mut ActionData, x: &[f64], u: &[f64]) {
        let ws = workspace::<EulerWorkspace>(&mut data.workspace);
        let diff = &mut ws.diff;
        self.base.model.calc_diff(diff, x, u);
        let (nv, dt) = (self.base.model.nv(), self.base.dt);
        let nu = diff.au.ncols();
        let euclidean = self.base.state.is_vector_space();
        let mut fv = data.fx.view_mut((nv, 0), (nv, 2 * nv));
        fv.copy_from(&diff.ax);
        fv *= dt;
        let mut fq = data.fx.view_mut((0, 0), (nv, 2 * nv));
        fq.copy_from(&diff.ax);
        fq *= dt * dt;
        let identity = if euclidean { 1.0 } else { 0.0 };
        for i in 0..nv {
            data.fx[(i, i)] += identity;
            data.fx[(i, nv + i)] += dt;
            data.fx[(nv + i, nv + i)] += identity;
        }
        let mut fuv = data.fu.view_mut((nv, 0), (nv, nu));
        fuv.copy_from(&diff.au);
        fuv *= dt;
        let mut fuq = data.fu.view_mut((0, 0), (nv, nu));
        fuq.copy_from(&diff.au);
        fuq *= dt * dt;
        if !euclidean {
            // Fx = J₂·∂δx/∂x + J₁, Fu = J₂·∂δx/∂u at the step δx of `calc`.
            let state = &self.base.state;
            let dx = ws.dx.as_slice();
            state.jintegrate_transport(x, dx, mview_mut(&mut data.fx), Argument::Second);
            state.jintegrate_transport(x, dx, mview_mut(&mut data.fu), Argument::Second);
            state.jintegrate(x, dx, Some(mview_mut(&mut data.fx)), None, AssignOp::Add);
        }
        data.l.copy_scaled(&diff.l, dt);
    }
    fn calc_terminal(&self, data: &mut ActionData, x: &[f64]) {
        let ws = workspace::<EulerWorkspace>(&mut data.workspace);
        self.base.calc_terminal(&mut ws.diff, &mut data.cost, &mut data.xnext, x);
    }
    fn calc_diff_terminal(&self, data: &mut ActionData, x: &[f64]) {
        let ws = workspace::<EulerWorkspace>(&mut data.workspace);
        self.base.calc_diff_terminal(&mut ws.diff, &mut data.l, x);
    }
}
