//! The parameter-update node: the state is held, the parameters change by the control.

use super::{ParametricCost, ParametricData, ParametricShape};
use crate::action::{workspace, ActionData, ActionModel, ControlBounds};
use crate::downcast::update_in_place;
use crate::error::{Location, OcpError, Result};
use crate::linalg::DMatrix;
use crate::state::{ProductState, StateManifold};
use std::sync::Arc;

/// How the control of a [`ParameterUpdateNode`] changes the parameters.
#[derive(Debug, Clone, PartialEq)]
pub enum ParameterUpdate {
    /// `p⁺ = p + S·u` with `S` of size `np × nu` (e.g. foothold displacements).
    Additive(DMatrix<f64>),
    /// `p⁺[idx[j]] = u[j]`, the other parameters unchanged (e.g. a new phase duration Δt).
    Assign(Vec<usize>),
}

/// Parameter-update node on `y = (x, p)`:
///
/// `x⁺ = x`, and `p⁺ = p + S·u` ([`ParameterUpdate::Additive`]) or `p_S⁺ = u`
/// ([`ParameterUpdate::Assign`]), with an optional cost `ℓ(x, p, u)` and optional control bounds
/// (used by the box solvers, e.g. `Δt ∈ [Δt_min, Δt_max]`). Derivatives:
///
/// ```text
/// additive: Fy = I,                         Fu = [0; S]
/// assign:   Fy = diag(I_x, I_p − Σ_j e_{idx_j} e_{idx_j}ᵀ),   Fu = [0; Σ_j e_{idx_j} e_jᵀ]
/// ```
pub struct ParameterUpdateNode {
    base: Arc<dyn StateManifold>,
    state: Arc<dyn StateManifold>,
    np: usize,
    nu: usize,
    update: ParameterUpdate,
    cost: Option<Arc<dyn ParametricCost>>,
    bounds: Option<ControlBounds>,
}

struct UpdateWorkspace {
    cost: ParametricData,
}

impl ParameterUpdateNode {
    /// An update node for `np` parameters on top of `base`; the control size is `S`'s column
    /// count (additive) or the number of assigned indices (assign).
    pub fn new(base: Arc<dyn StateManifold>, np: usize, update: ParameterUpdate) -> Result<Self> {
        let loc = Location::Item("parameter update");
        let nu = match &update {
            ParameterUpdate::Additive(s) => {
                if s.nrows() != np {
                    return Err(OcpError::Dimension {
                        what: "rows of S",
                        location: loc,
                        expected: np,
                        found: s.nrows(),
                    });
                }
                if let Some(i) = s.iter().position(|a| !a.is_finite()) {
                    return Err(OcpError::NonFinite { what: "S", location: loc, index: i, value: s[i] });
                }
                s.ncols()
            }
            ParameterUpdate::Assign(idx) => {
                for (j, &i) in idx.iter().enumerate() {
                    if i >= np {
                        return Err(OcpError::InvalidArgument(format!(
                            "parameter update: assigned index {i} (control {j}) is out of range for {np} parameters"
                        )));
                    }
                    if idx[..j].contains(&i) {
                        return Err(OcpError::InvalidArgument(format!(
                            "parameter update: parameter {i} is assigned twice"
                        )));
                    }
                }
                idx.len()
            }
        };
        let state: Arc<dyn StateManifold> = Arc::new(ProductState::augmented(base.clone(), np));
        Ok(Self { base, state, np, nu, update, cost: None, bounds: None })
    }
    /// Adds the cost `ℓ(x, p, u)` of this node.
    pub fn with_cost(mut self, cost: Arc<dyn ParametricCost>) -> Self {
        self.cost = Some(cost);
        self
    }
    /// Runs `f` on the node's cost as a `C`, in place; errors as [`crate::Node::update_model`],
    /// naming `location` (the node's); [`OcpError::ModelType`] too when the node has no cost.
    pub fn update_cost<C: ParametricCost + 'static, R>(
        &mut self,
        location: Location,
        f: impl FnOnce(&mut C) -> R,
    ) -> Result<R> {
        let Some(cost) = self.cost.as_mut() else {
            return Err(OcpError::ModelType {
                location,
                expected: std::any::type_name::<C>(),
                found: "no cost".into(),
            });
        };
        update_in_place(cost, location, |_| "another cost".to_string(), f)
    }
    /// Adds bounds on the control (size checked).
    pub fn with_bounds(mut self, bounds: ControlBounds) -> Result<Self> {
        if bounds.len() != self.nu {
            return Err(OcpError::Dimension {
                what: "control bounds",
                location: Location::Item("parameter update"),
                expected: self.nu,
                found: bounds.len(),
            });
        }
        self.bounds = Some(bounds);
        Ok(self)
    }
    /// The update rule.
    pub fn update(&self) -> &ParameterUpdate {
        &self.update
    }
}

impl ActionModel for ParameterUpdateNode {
    fn state(&self) -> &Arc<dyn StateManifold> {
        &self.state
    }
    fn nu(&self) -> usize {
        self.nu
    }
    fn control_bounds(&self) -> Option<&ControlBounds> {
        self.bounds.as_ref()
    }
    fn name(&self) -> &str {
        "parameter update"
    }
    fn parameter_count(&self) -> usize {
        self.np
    }
    fn create_data(&self) -> ActionData {
        let (nx, ndx) = (self.base.nx(), self.base.ndx());
        let mut data = ActionData::for_model(self).with_workspace(UpdateWorkspace {
            cost: ParametricData::with_shape(ParametricShape { nx, ndx, np: self.np, nu: self.nu }),
        });
        data.fx.fill_with_identity();
        match &self.update {
            ParameterUpdate::Additive(s) => data.fu.view_mut((ndx, 0), (self.np, self.nu)).copy_from(s),
            ParameterUpdate::Assign(idx) => {
                for (j, &i) in idx.iter().enumerate() {
                    data.fx[(ndx + i, ndx + i)] = 0.0;
                    data.fu[(ndx + i, j)] = 1.0;
                }
            }
        }
        data
    }
    fn calc(&self, data: &mut ActionData, y: &[f64], u: &[f64]) {
        let nx = self.base.nx();
        let (x, p) = y.split_at(nx);
        let xn = data.xnext.as_mut_slice();
        xn.copy_from_slice(y);
        match &self.update {
            ParameterUpdate::Additive(s) => {
                for i in 0..self.np {
                    xn[nx + i] += (0..self.nu).map(|j| s[(i, j)] * u[j]).sum::<f64>();
                }
            }
            ParameterUpdate::Assign(idx) => {
                for (j, &i) in idx.iter().enumerate() {
                    xn[nx + i] = u[j];
                }
            }
        }
        data.cost = match &self.cost {
            Some(c) => {
                let ws = workspace::<UpdateWorkspace>(&mut data.workspace);
                c.calc(&mut ws.cost, x, p, u);
                ws.cost.cost
            }
            None => 0.0,
        };
    }
    fn calc_diff(&self, data: &mut ActionData, y: &[f64], u: &[f64]) {
        let Some(c) = &self.cost else { return };
        let (x, p) = y.split_at(self.base.nx());
        let ws = workspace::<UpdateWorkspace>(&mut data.workspace);
        c.calc_diff(&mut ws.cost, x, p, u);
        ws.cost.write_augmented_cost(&mut data.l, true);
    }
}
