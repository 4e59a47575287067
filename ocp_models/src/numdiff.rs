//! Derivatives of any action model by finite differences on its state manifold.

use ocp_core::{workspace, ActionData, ActionModel, ControlBounds, DMatrix, StateManifold};
use std::sync::Arc;

/// Wraps an action model and replaces its derivatives by central finite differences
/// (for prototyping a model before writing its analytic derivatives; `O(n²)` evaluations).
///
/// `calc` is the wrapped model's. With tangent perturbations `δ = (δx, δu)`, the evaluation
/// point `z ⊕ δ = (x ⊕ δx, u + δu)` and unit vectors `eⱼ`, `calc_diff` computes
///
/// ```text
/// Fx[:, j] = [f(x ⊕ h eⱼ, u) ⊖ f(x ⊕ −h eⱼ, u)] / 2h     (⊖ measured at f(x, u))
/// Fu[:, j] = [f(x, u + h eⱼ) ⊖ f(x, u − h eⱼ)] / 2h
/// Lx[j], Lu[j] = [ℓ(z ⊕ h eⱼ) − ℓ(z ⊕ −h eⱼ)] / 2h
/// H[i, j] = [ℓ(z ⊕ (hᵢeᵢ + hⱼeⱼ)) − ℓ(z ⊕ (hᵢeᵢ − hⱼeⱼ)) − ℓ(z ⊕ (−hᵢeᵢ + hⱼeⱼ))
///            + ℓ(z ⊕ (−hᵢeᵢ − hⱼeⱼ))] / (4 hᵢ hⱼ)
/// ```
///
/// for the Hessian `H = [[Lxx, Lxu], [Lxuᵀ, Luu]]` (the diagonal `i = j` reduces to
/// `[ℓ(z ⊕ 2hᵢeᵢ) − 2ℓ(z) + ℓ(z ⊕ −2hᵢeᵢ)] / 4hᵢ²`). First derivatives use
/// `h = ε^{1/3}·max(1, |·|∞)` (ε the machine epsilon; error `O(h²) + O(ε/h)`), the Hessian
/// `h = ε^{1/4}·max(1, |·|∞)` (error `O(h²) + O(ε/h²)`, about `1e-8` relative), with the scale of
/// `x` for state directions and of `u` for control directions. `H` is the Hessian of
/// `δ ↦ ℓ(z ⊕ δ)` at `0`, the same quantity the derivative checker measures on manifolds.
///
/// Terminal use differentiates the wrapped model's `calc_terminal` (`Lx`, `Lxx`). All
/// perturbed points and the wrapped model's datas are preallocated in the data workspace:
/// `calc_diff` does not allocate.
pub struct NumDiffActionModel {
    inner: Arc<dyn ActionModel>,
    name: String,
    hessians: bool,
}

struct NumDiffWorkspace {
    /// The wrapped model evaluated at `(x, u)` (by `calc`).
    d0: ActionData,
    /// The wrapped model at a perturbed point.
    dp: ActionData,
    /// Tangent perturbation of the state.
    dx: Vec<f64>,
    /// Perturbed state and control.
    xp: Vec<f64>,
    up: Vec<f64>,
    /// `f(perturbed) ⊖ f(x, u)` for the `+` and `−` perturbations.
    tp: Vec<f64>,
    tm: Vec<f64>,
}

impl NumDiffActionModel {
    /// Finite-difference derivatives (including the cost Hessians) of `inner`.
    pub fn new(inner: Arc<dyn ActionModel>) -> Self {
        let name = format!("numdiff({})", inner.name());
        Self { inner, name, hessians: true }
    }
    /// Skips the cost Hessians (left at zero), which cost `O(n²)` evaluations; the gradient and
    /// Jacobians cost `O(n)`.
    pub fn without_hessians(mut self) -> Self {
        self.hessians = false;
        self
    }
    /// The wrapped model.
    pub fn inner(&self) -> &Arc<dyn ActionModel> {
        &self.inner
    }

    /// Cost of the wrapped model at `(x ⊕ δx, u + δu)` where `δ` has at most two non-zero
    /// entries `(i, si)` and `(j, sj)` in the joint tangent `(δx, δu)` (`u = None`: terminal).
    fn cost_at(&self, ws: &mut NumDiffWorkspace, x: &[f64], u: Option<&[f64]>, pert: [(usize, f64); 2]) -> f64 {
        let state = self.inner.state();
        let ndx = state.ndx();
        ws.dx.iter_mut().for_each(|a| *a = 0.0);
        if let Some(u) = u {
            ws.up.copy_from_slice(u);
        }
        for (k, s) in pert {
            if k < ndx {
                ws.dx[k] += s;
            } else {
                ws.up[k - ndx] += s;
            }
        }
        state.integrate(x, &ws.dx, &mut ws.xp);
        match u {
            Some(_) => self.inner.calc(&mut ws.dp, &ws.xp, &ws.up),
            None => self.inner.calc_terminal(&mut ws.dp, &ws.xp),
        }
        ws.dp.cost
    }

    fn diff(&self, data: &mut ActionData, x: &[f64], u: Option<&[f64]>) {
        let ws = workspace::<NumDiffWorkspace>(&mut data.workspace);
        let state = self.inner.state().clone();
        let ndx = state.ndx();
        let nu = u.map_or(0, |u| u.len());
        let inf = |v: &[f64]| v.iter().fold(1.0f64, |m, a| m.max(a.abs()));
        let (sx, su) = (inf(x), u.map_or(1.0, inf));
        let scale = |k: usize| if k < ndx { sx } else { su };
        let h1 = f64::EPSILON.cbrt();
        // Jacobians and gradient: central differences, one direction at a time.
        for k in 0..ndx + nu {
            let h = h1 * scale(k);
            let cp = self.cost_at(ws, x, u, [(k, h), (0, 0.0)]);
            if u.is_some() {
                state.diff(ws.d0.xnext.as_slice(), ws.dp.xnext.as_slice(), &mut ws.tp);
            }
            let cm = self.cost_at(ws, x, u, [(k, -h), (0, 0.0)]);
            let g = (cp - cm) / (2.0 * h);
            if k < ndx {
                data.l.lx[k] = g;
            } else {
                data.l.lu[k - ndx] = g;
            }
            if u.is_some() {
                state.diff(ws.d0.xnext.as_slice(), ws.dp.xnext.as_slice(), &mut ws.tm);
                let mut col = if k < ndx { data.fx.column_mut(k) } else { data.fu.column_mut(k - ndx) };
                for i in 0..ndx {
                    col[i] = (ws.tp[i] - ws.tm[i]) / (2.0 * h);
                }
            }
        }
        if !self.hessians {
            return;
        }
        // Hessian: second differences of the cost.
        let h2 = f64::EPSILON.powf(0.25);
        let c0 = ws.d0.cost;
        let n = ndx + nu;
        for i in 0..n {
            let hi = h2 * scale(i);
            let cpp = self.cost_at(ws, x, u, [(i, 2.0 * hi), (0, 0.0)]);
            let cmm = self.cost_at(ws, x, u, [(i, -2.0 * hi), (0, 0.0)]);
            let hii = (cpp - 2.0 * c0 + cmm) / (4.0 * hi * hi);
            for j in 0..i {
                let hj = h2 * scale(j);
                let pp = self.cost_at(ws, x, u, [(i, hi), (j, hj)]);
                let pm = self.cost_at(ws, x, u, [(i, hi), (j, -hj)]);
                let mp = self.cost_at(ws, x, u, [(i, -hi), (j, hj)]);
                let mm = self.cost_at(ws, x, u, [(i, -hi), (j, -hj)]);
                let hij = (pp - pm - mp + mm) / (4.0 * hi * hj);
                set_hessian([&mut data.l.lxx, &mut data.l.lxu, &mut data.l.luu], ndx, i, j, hij);
            }
            set_hessian([&mut data.l.lxx, &mut data.l.lxu, &mut data.l.luu], ndx, i, i, hii);
        }
    }
}

/// Writes `H[i, j] = H[j, i] = v` into the blocks `Lxx`, `Lxu`, `Luu` (`i ≥ j`).
fn set_hessian([lxx, lxu, luu]: [&mut DMatrix<f64>; 3], ndx: usize, i: usize, j: usize, v: f64) {
    match (i < ndx, j < ndx) {
        (true, true) => {
            lxx[(i, j)] = v;
            lxx[(j, i)] = v;
        }
        (false, true) => lxu[(j, i - ndx)] = v,
        (false, false) => {
            luu[(i - ndx, j - ndx)] = v;
            luu[(j - ndx, i - ndx)] = v;
        }
        (true, false) => unreachable!("i ≥ j"),
    }
}

impl ActionModel for NumDiffActionModel {
    fn state(&self) -> &Arc<dyn StateManifold> {
        self.inner.state()
    }
    fn nu(&self) -> usize {
        self.inner.nu()
    }
    fn control_bounds(&self) -> Option<&ControlBounds> {
        self.inner.control_bounds()
    }
    fn name(&self) -> &str {
        &self.name
    }
    fn create_data(&self) -> ActionData {
        let s = self.inner.state();
        let (nx, ndx, nu) = (s.nx(), s.ndx(), self.inner.nu());
        ActionData::for_model(self).with_workspace(NumDiffWorkspace {
            d0: self.inner.create_data(),
            dp: self.inner.create_data(),
            dx: vec![0.0; ndx],
            xp: vec![0.0; nx],
            up: vec![0.0; nu],
            tp: vec![0.0; ndx],
            tm: vec![0.0; ndx],
        })
    }
    fn calc(&self, data: &mut ActionData, x: &[f64], u: &[f64]) {
        let ws = workspace::<NumDiffWorkspace>(&mut data.workspace);
        self.inner.calc(&mut ws.d0, x, u);
        data.cost = ws.d0.cost;
        data.xnext.copy_from(&ws.d0.xnext);
    }
    fn calc_diff(&self, data: &mut ActionData, x: &[f64], u: &[f64]) {
        self.diff(data, x, Some(u));
    }
    fn calc_terminal(&self, data: &mut ActionData, x: &[f64]) {
        let ws = workspace::<NumDiffWorkspace>(&mut data.workspace);
        self.inner.calc_terminal(&mut ws.d0, x);
        data.cost = ws.d0.cost;
        data.xnext.copy_from(&ws.d0.xnext);
    }
    fn calc_diff_terminal(&self, data: &mut ActionData, x: &[f64]) {
        self.diff(data, x, None);
    }
}
