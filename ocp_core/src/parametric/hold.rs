//! The hold node: parameters constant, dynamics and cost parametrised by them.

use super::{ParametricActionModel, ParametricData};
use crate::action::{workspace, ActionData, ActionModel, ControlBounds};
use crate::state::{ProductState, StateManifold};
use std::sync::Arc;

/// Hold node on `y = (x, p)`:
///
/// `x⁺ = f(x, p, u)`, `p⁺ = p`, cost `ℓ(x, p, u)`, with derivatives assembled blockwise:
///
/// ```text
/// Fy = [Fx Fp]   Fu = [Fu]   Ly = [Lx]   Lyy = [Lxx  Lxp]   Lyu = [Lxu]
///      [ 0  I]        [ 0]        [Lp]         [Lxpᵀ Lpp]         [Lpu]
/// ```
pub struct HoldNode {
    model: Arc<dyn ParametricActionModel>,
    state: Arc<dyn StateManifold>,
}

struct HoldWorkspace {
    inner: ParametricData,
}

impl HoldNode {
    /// Wraps a parametric model as an action model on `X × ℝ^np`.
    pub fn new(model: Arc<dyn ParametricActionModel>) -> Self {
        let state: Arc<dyn StateManifold> = Arc::new(ProductState::augmented(model.state().clone(), model.np()));
        Self { model, state }
    }
    /// The wrapped parametric model.
    pub fn model(&self) -> &Arc<dyn ParametricActionModel> {
        &self.model
    }

    fn split<'a>(&self, y: &'a [f64]) -> (&'a [f64], &'a [f64]) {
        y.split_at(self.model.state().nx())
    }

    fn write_value(&self, data: &mut ActionData, p: &[f64]) {
        let ws = workspace::<HoldWorkspace>(&mut data.workspace);
        let nx = ws.inner.xnext.len();
        data.cost = ws.inner.cost;
        data.xnext.rows_mut(0, nx).copy_from(&ws.inner.xnext);
        data.xnext.as_mut_slice()[nx..].copy_from_slice(p);
    }

    fn write_derivatives(&self, data: &mut ActionData, with_u: bool) {
        let ws = workspace::<HoldWorkspace>(&mut data.workspace);
        let d = &ws.inner;
        let (ndx, np) = (d.lx.len(), d.lp.len());
        data.fx.view_mut((0, 0), (ndx, ndx)).copy_from(&d.fx);
        data.fx.view_mut((0, ndx), (ndx, np)).copy_from(&d.fp);
        data.lx.rows_mut(0, ndx).copy_from(&d.lx);
        data.lx.rows_mut(ndx, np).copy_from(&d.lp);
        data.lxx.view_mut((0, 0), (ndx, ndx)).copy_from(&d.lxx);
        data.lxx.view_mut((0, ndx), (ndx, np)).copy_from(&d.lxp);
        data.lxx.view_mut((ndx, 0), (np, ndx)).tr_copy_from(&d.lxp);
        data.lxx.view_mut((ndx, ndx), (np, np)).copy_from(&d.lpp);
        if with_u {
            let nu = d.lu.len();
            data.fu.view_mut((0, 0), (ndx, nu)).copy_from(&d.fu);
            data.lu.copy_from(&d.lu);
            data.lxu.view_mut((0, 0), (ndx, nu)).copy_from(&d.lxu);
            data.lxu.view_mut((ndx, 0), (np, nu)).copy_from(&d.lpu);
            data.luu.copy_from(&d.luu);
        }
    }
}

impl ActionModel for HoldNode {
    fn state(&self) -> &Arc<dyn StateManifold> {
        &self.state
    }
    fn nu(&self) -> usize {
        self.model.nu()
    }
    fn control_bounds(&self) -> Option<&ControlBounds> {
        self.model.control_bounds()
    }
    fn name(&self) -> &str {
        self.model.name()
    }
    fn create_data(&self) -> ActionData {
        let mut data = ActionData::for_model(self).with_workspace(HoldWorkspace { inner: self.model.create_data() });
        // Constant blocks: ∂p⁺/∂p = I, ∂p⁺/∂x = 0, ∂p⁺/∂u = 0.
        let (ndx, np) = (self.model.state().ndx(), self.model.np());
        data.fx.view_mut((ndx, ndx), (np, np)).fill_with_identity();
        data
    }
    fn calc(&self, data: &mut ActionData, y: &[f64], u: &[f64]) {
        let (x, p) = self.split(y);
        self.model.calc(&mut workspace::<HoldWorkspace>(&mut data.workspace).inner, x, p, u);
        self.write_value(data, p);
    }
    fn calc_diff(&self, data: &mut ActionData, y: &[f64], u: &[f64]) {
        let (x, p) = self.split(y);
        self.model.calc_diff(&mut workspace::<HoldWorkspace>(&mut data.workspace).inner, x, p, u);
        self.write_derivatives(data, true);
    }
    fn calc_terminal(&self, data: &mut ActionData, y: &[f64]) {
        let (x, p) = self.split(y);
        self.model.calc_terminal(&mut workspace::<HoldWorkspace>(&mut data.workspace).inner, x, p);
        let cost = workspace::<HoldWorkspace>(&mut data.workspace).inner.cost;
        data.cost = cost;
        data.xnext.as_mut_slice().copy_from_slice(y);
    }
    fn calc_diff_terminal(&self, data: &mut ActionData, y: &[f64]) {
        let (x, p) = self.split(y);
        self.model.calc_diff_terminal(&mut workspace::<HoldWorkspace>(&mut data.workspace).inner, x, p);
        self.write_derivatives(data, false);
    }
}
