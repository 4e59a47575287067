//! The classical fourth-order Runge–Kutta integrator.

use super::{DifferentialActionModel, DifferentialData, IntegratorBase};
use ocp_core::{workspace, ActionData, ActionModel, ControlBounds, DMatrix, DVector, Result, StateManifold};
use std::sync::Arc;

/// Classical RK4 on `ẋ = F(x, u) = (v, a(q, v, u))` with step `dt` (zero-order hold on `u`):
///
/// ```text
/// k₁ = F(x),  k₂ = F(x + dt/2·k₁),  k₃ = F(x + dt/2·k₂),  k₄ = F(x + dt·k₃)
/// x⁺ = x + dt/6·(k₁ + 2k₂ + 2k₃ + k₄)
/// ```
///
/// The discrete cost is `dt·ℓ(x, u)`, the cost rate evaluated at the **start point** only (a
/// rectangle rule, as Crocoddyl's RK4 with its default option); terminal cost `ℓ_T(x)` without
/// `dt`.
///
/// Derivatives are the exact derivatives of this discrete map, chained through the stages: with
/// `Jₛ = ∂F/∂x = [[0, I], [∂a/∂x]]` and `Gₛ = ∂F/∂u = [0; ∂a/∂u]` at stage point `yₛ`,
///
/// ```text
/// ∂k₁/∂x = J₁,                       ∂k₁/∂u = G₁
/// ∂kₛ/∂x = Jₛ (I + cₛ ∂kₛ₋₁/∂x),      ∂kₛ/∂u = Jₛ cₛ ∂kₛ₋₁/∂u + Gₛ     (c₂ = c₃ = dt/2, c₄ = dt)
/// Fx = I + dt/6 Σ bₛ ∂kₛ/∂x,          Fu = dt/6 Σ bₛ ∂kₛ/∂u            (b = 1, 2, 2, 1)
/// ```
pub struct Rk4 {
    base: IntegratorBase,
}

struct Rk4Workspace {
    /// The differential model's data at each stage point.
    stages: Vec<DifferentialData>,
    /// Stage points `yₛ` and slopes `kₛ`.
    ys: Vec<DVector<f64>>,
    ks: Vec<DVector<f64>>,
    /// `∂kₛ/∂x`, `∂kₛ/∂u` of the current stage and `∂yₛ/∂x`, `∂yₛ/∂u`.
    dk_x: DMatrix<f64>,
    dk_u: DMatrix<f64>,
    dy_x: DMatrix<f64>,
    dy_u: DMatrix<f64>,
}

const B: [f64; 4] = [1.0, 2.0, 2.0, 1.0];

impl Rk4 {
    /// Integrates `model` with step `dt > 0`; the state must be Euclidean (`nq = nv`, no state
    /// manifold): the stage sums `x + c·k` are vector sums. Use [`super::SemiImplicitEuler`] on a
    /// manifold.
    pub fn new(model: Arc<dyn DifferentialActionModel>, dt: f64) -> Result<Self> {
        let base = IntegratorBase::new(model, dt, "rk4")?;
        if !base.state.is_vector_space() {
            return Err(ocp_core::OcpError::InvalidArgument(format!(
                "Rk4 integrates Euclidean states only; `{}` has a state manifold (use SemiImplicitEuler)",
                base.model.name()
            )));
        }
        Ok(Self { base })
    }
    /// The time step.
    pub fn dt(&self) -> f64 {
        self.base.dt
    }
    /// The differential model.
    pub fn model(&self) -> &Arc<dyn DifferentialActionModel> {
        &self.base.model
    }
    /// Stage offsets `c = (0, dt/2, dt/2, dt)`.
    fn c(&self) -> [f64; 4] {
        let dt = self.base.dt;
        [0.0, 0.5 * dt, 0.5 * dt, dt]
    }
}

impl ActionModel for Rk4 {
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
    /// Allocates the data; the workspace holds four differential datas (one per stage) — the
    /// first one doubles as the terminal data.
    fn create_data(&self) -> ActionData {
        let m = &self.base.model;
        let (n, nu) = (m.nq() + m.nv(), m.nu());
        let ws = Rk4Workspace {
            stages: (0..4).map(|_| m.create_data()).collect(),
            ys: vec![DVector::zeros(n); 4],
            ks: vec![DVector::zeros(n); 4],
            dk_x: DMatrix::zeros(n, n),
            dk_u: DMatrix::zeros(n, nu),
            dy_x: DMatrix::zeros(n, n),
            dy_u: DMatrix::zeros(n, nu),
        };
        ActionData::for_model(self).with_workspace(ws)
    }
    fn calc(&self, data: &mut ActionData, x: &[f64], u: &[f64]) {
        let ws = workspace::<Rk4Workspace>(&mut data.workspace);
        let (nv, dt, c) = (self.base.model.nv(), self.base.dt, self.c());
        ws.ys[0].as_mut_slice().copy_from_slice(x);
        for (s, &cs) in c.iter().enumerate() {
            if s > 0 {
                let y = &mut ws.ys[s];
                y.as_mut_slice().copy_from_slice(x);
                y.axpy(cs, &ws.ks[s - 1], 1.0);
            }
            self.base.model.calc(&mut ws.stages[s], ws.ys[s].as_slice(), u);
            let (y, k) = (&ws.ys[s], &mut ws.ks[s]);
            k.rows_mut(0, nv).copy_from(&y.rows(nv, nv));
            k.rows_mut(nv, nv).copy_from(&ws.stages[s].a);
        }
        data.xnext.as_mut_slice().copy_from_slice(x);
        for (b, k) in B.iter().zip(&ws.ks) {
            data.xnext.axpy(dt / 6.0 * b, k, 1.0);
        }
        data.cost = dt * ws.stages[0].cost;
    }
    fn calc_diff(&self, data: &mut ActionData, _x: &[f64], u: &[f64]) {
        let ws = workspace::<Rk4Workspace>(&mut data.workspace);
        let (nv, dt, c) = (self.base.model.nv(), self.base.dt, self.c());
        data.fx.fill_with_identity();
        data.fu.as_mut_slice().fill(0.0);
        for s in 0..4 {
            let st = &mut ws.stages[s];
            self.base.model.calc_diff(st, ws.ys[s].as_slice(), u);
            if s == 0 {
                // ∂k₁/∂x = J₁, ∂k₁/∂u = G₁.
                ws.dk_x.as_mut_slice().fill(0.0);
                ws.dk_x.view_mut((0, nv), (nv, nv)).fill_with_identity();
                ws.dk_x.rows_mut(nv, nv).copy_from(&st.ax);
                ws.dk_u.rows_mut(0, nv).fill(0.0);
                ws.dk_u.rows_mut(nv, nv).copy_from(&st.au);
            } else {
                // ∂yₛ = cₛ ∂kₛ₋₁ (+ I for x), then ∂kₛ = Jₛ ∂yₛ (+ Gₛ for u), using the
                // structure of Jₛ: top rows copy the velocity rows of ∂yₛ, bottom rows ∂a/∂x·∂yₛ.
                ws.dy_x.copy_from(&ws.dk_x);
                ws.dy_x *= c[s];
                for i in 0..2 * nv {
                    ws.dy_x[(i, i)] += 1.0;
                }
                ws.dy_u.copy_from(&ws.dk_u);
                ws.dy_u *= c[s];
                ws.dk_x.rows_mut(0, nv).copy_from(&ws.dy_x.rows(nv, nv));
                ws.dk_x.rows_mut(nv, nv).gemm(1.0, &st.ax, &ws.dy_x, 0.0);
                ws.dk_u.rows_mut(0, nv).copy_from(&ws.dy_u.rows(nv, nv));
                ws.dk_u.rows_mut(nv, nv).copy_from(&st.au);
                ws.dk_u.rows_mut(nv, nv).gemm(1.0, &st.ax, &ws.dy_u, 1.0);
            }
            let w = dt / 6.0 * B[s];
            data.fx.zip_apply(&ws.dk_x, |y, d| *y += w * d);
            data.fu.zip_apply(&ws.dk_u, |y, d| *y += w * d);
        }
        data.l.copy_scaled(&ws.stages[0].l, dt);
    }
    fn calc_terminal(&self, data: &mut ActionData, x: &[f64]) {
        let ws = workspace::<Rk4Workspace>(&mut data.workspace);
        self.base.calc_terminal(&mut ws.stages[0], &mut data.cost, &mut data.xnext, x);
    }
    fn calc_diff_terminal(&self, data: &mut ActionData, x: &[f64]) {
        let ws = workspace::<Rk4Workspace>(&mut data.workspace);
        self.base.calc_diff_terminal(&mut ws.stages[0], &mut data.l, x);
    }
}
