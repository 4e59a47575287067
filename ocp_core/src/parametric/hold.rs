//! The hold node: parameters constant, dynamics and cost parametrised by them.

use super::{ParametricActionModel, ParametricData, ParametricShape};
use crate::action::{workspace, ActionData, ActionModel, ControlBounds, DataShape};
use crate::downcast::update_in_place;
use crate::error::{Location, OcpError, Result};
use crate::linalg::copy_block;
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
///
/// With `np = 0` (a parametric model used without parameters) the derivative blocks are the
/// model's own: its buffers and the node's are exchanged around `calc_diff` (O(1)) instead of
/// copied.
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
    /// Runs `f` on the wrapped model as a `P`, in place; errors as [`crate::Node::update_model`],
    /// naming `location` (the node's).
    pub fn update_model<P: ParametricActionModel + 'static, R>(
        &mut self,
        location: Location,
        f: impl FnOnce(&mut P) -> R,
    ) -> Result<R> {
        update_in_place(&mut self.model, location, |m| m.name().to_string(), f)
    }

    fn split<'a>(&self, y: &'a [f64]) -> (&'a [f64], &'a [f64]) {
        y.split_at(self.model.state().nx())
    }

    /// Whether the node has no parameters, so the inner buffers have the outer shapes.
    fn direct(&self) -> bool {
        self.model.np() == 0
    }

    /// Runs `f` on the inner data holding the outer derivative buffers (`np = 0`): the model
    /// writes straight into the blocks the solver reads, and keeps whatever constant entries it set
    /// there (the buffers were exchanged once in `create_data`).
    fn with_outer_derivatives(data: &mut ActionData, f: impl FnOnce(&mut ParametricData)) {
        exchange_derivatives(data);
        f(&mut workspace::<HoldWorkspace>(&mut data.workspace).inner);
        exchange_derivatives(data);
    }

    fn write_value(&self, data: &mut ActionData, p: &[f64]) {
        let ws = workspace::<HoldWorkspace>(&mut data.workspace);
        let nx = ws.inner.xnext.len();
        data.cost = ws.inner.cost;
        data.xnext.as_mut_slice()[..nx].copy_from_slice(ws.inner.xnext.as_slice());
        data.xnext.as_mut_slice()[nx..].copy_from_slice(p);
    }

    fn write_derivatives(&self, data: &mut ActionData, with_u: bool) {
        let ws = workspace::<HoldWorkspace>(&mut data.workspace);
        let d = &ws.inner;
        let ndx = d.l.ndx();
        copy_block(&mut data.fx, 0, 0, &d.fx);
        copy_block(&mut data.fx, 0, ndx, &d.fp);
        if with_u {
            copy_block(&mut data.fu, 0, 0, &d.fu);
        }
        d.write_augmented_cost(&mut data.l, with_u);
    }
}

/// Swaps the derivative blocks of a parameter-free hold node's data with its inner data's.
fn exchange_derivatives(data: &mut ActionData) {
    let ActionData { fx, fu, l, workspace: w, .. } = data;
    let inner = &mut workspace::<HoldWorkspace>(w).inner;
    std::mem::swap(fx, &mut inner.fx);
    std::mem::swap(fu, &mut inner.fu);
    std::mem::swap(l, &mut inner.l);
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
    fn parameter_count(&self) -> usize {
        self.model.np()
    }
    fn validate_data(&self, data: &ActionData, location: Location) -> Result<()> {
        data.check_shape(DataShape::of(self), self.name(), location.clone())?;
        let inner = data.workspace.as_ref().and_then(|w| w.downcast_ref::<HoldWorkspace>()).ok_or_else(|| {
            OcpError::InvalidArgument(format!(
                "the data of hold node `{}` at {location} has no inner data",
                self.name()
            ))
        })?;
        // with np = 0 the inner derivative blocks live in the outer data (exchanged)
        let shape = ParametricShape::of(self.model.as_ref());
        let d = &inner.inner;
        if self.direct() {
            let want = (shape.nx, 1);
            if d.xnext.shape() != want {
                return Err(OcpError::ParametricDataShape {
                    model: self.name().to_string(),
                    location,
                    block: "xnext",
                    expected: want,
                    found: d.xnext.shape(),
                });
            }
            return Ok(());
        }
        d.check_shape(shape, self.name(), location)
    }
    fn create_data(&self) -> ActionData {
        let mut data = ActionData::for_model(self).with_workspace(HoldWorkspace { inner: self.model.create_data() });
        // Constant blocks: ∂p⁺/∂p = I, ∂p⁺/∂x = 0, ∂p⁺/∂u = 0.
        let (ndx, np) = (self.model.state().ndx(), self.model.np());
        data.fx.view_mut((ndx, ndx), (np, np)).fill_with_identity();
        if self.direct() {
            // from now on the outer blocks are the buffers the model initialised
            exchange_derivatives(&mut data);
        }
        data
    }
    fn calc(&self, data: &mut ActionData, y: &[f64], u: &[f64]) {
        let (x, p) = self.split(y);
        self.model.calc(&mut workspace::<HoldWorkspace>(&mut data.workspace).inner, x, p, u);
        self.write_value(data, p);
    }
    fn calc_diff(&self, data: &mut ActionData, y: &[f64], u: &[f64]) {
        let (x, p) = self.split(y);
        if self.direct() {
            return Self::with_outer_derivatives(data, |d| self.model.calc_diff(d, x, p, u));
        }
        self.model.calc_diff(&mut workspace::<HoldWorkspace>(&mut data.workspace).inner, x, p, u);
        self.write_derivatives(data, true);
    }
    fn calc_and_diff(&self, data: &mut ActionData, y: &[f64], u: &[f64]) {
        let (x, p) = self.split(y);
        if self.direct() {
            Self::with_outer_derivatives(data, |d| self.model.calc_and_diff(d, x, p, u));
        } else {
            self.model.calc_and_diff(&mut workspace::<HoldWorkspace>(&mut data.workspace).inner, x, p, u);
            self.write_derivatives(data, true);
        }
        self.write_value(data, p);
    }
    fn calc_terminal(&self, data: &mut ActionData, y: &[f64]) {
        let (x, p) = self.split(y);
        self.model.calc_terminal(&mut workspace::<HoldWorkspace>(&mut data.workspace).inner, x, p);
        data.cost = workspace::<HoldWorkspace>(&mut data.workspace).inner.cost;
        data.xnext.as_mut_slice().copy_from_slice(y);
    }
    fn calc_diff_terminal(&self, data: &mut ActionData, y: &[f64]) {
        let (x, p) = self.split(y);
        if self.direct() {
            return Self::with_outer_derivatives(data, |d| self.model.calc_diff_terminal(d, x, p));
        }
        self.model.calc_diff_terminal(&mut workspace::<HoldWorkspace>(&mut data.workspace).inner, x, p);
        self.write_derivatives(data, false);
    }
}
