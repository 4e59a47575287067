//! Weighted sums of named costs, and the running/terminal pair used by the cost-sum–based models.

use crate::activation::WeightedQuadraticActivation;
use crate::cost::{Cost, CostData};
use crate::diagonal_quadratic::DiagonalQuadraticTerm;
use crate::residual::{ControlResidual, StateResidual};
use crate::ResidualCost;
use ocp_core::{workspace, CostDerivatives, DVector, Location, OcpError, Result, StateManifold};
use std::sync::Arc;

/// One named item of a [`CostSum`].
struct CostItem {
    name: String,
    cost: Arc<dyn Cost>,
    weight: f64,
    active: bool,
    /// The cost as a diagonal quadratic of a shifted variable, when it declares itself one:
    /// evaluated here, in place of the cost's own layers.
    term: Option<DiagonalQuadraticTerm>,
}

/// `ℓ(x, u) = Σ_{i active} wᵢ ℓᵢ(x, u)` over named costs sharing a state manifold and control
/// size; every derivative block is the same weighted sum of the items' blocks.
///
/// Items are switched on and off with [`CostSum::set_active`] without recreating datas (a data
/// holds buffers for every item, active or not). Create datas after adding items: a data holds
/// the buffers of the items the sum had when it was created, and an item added later is skipped
/// by it. A `CostSum` is itself a [`Cost`], so sums nest.
///
/// Items that are a diagonal quadratic of a shifted state or control
/// ([`Cost::as_diagonal_quadratic`]: a state or control residual under a quadratic or weighted
/// quadratic activation) are evaluated by the sum in one loop over their entries, with the
/// operations of their layers in the same order, so the results are those of the layers bit for
/// bit; other items go through their own `calc` and `calc_diff`.
pub struct CostSum {
    state: Arc<dyn StateManifold>,
    nu: usize,
    items: Vec<CostItem>,
    /// Some active item is evaluated through its own layers (and needs its data).
    uses_item_datas: bool,
    /// A number no other sum and no earlier state of this one has: taken afresh at every change
    /// of the items, their weights or their switches (see [`StageCosts::calc_diff_owned`]).
    generation: u64,
}

/// A number not given before (the [`CostSum::generation`] of a new or changed sum).
fn fresh_generation() -> u64 {
    static NEXT: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);
    NEXT.fetch_add(1, std::sync::atomic::Ordering::Relaxed)
}

struct CostSumWorkspace {
    items: Vec<CostData>,
}

impl CostSum {
    /// An empty sum (`ℓ = 0`) for costs on `state` with `nu` controls.
    pub fn new(state: Arc<dyn StateManifold>, nu: usize) -> Self {
        Self { state, nu, items: Vec::new(), uses_item_datas: false, generation: fresh_generation() }
    }

    /// Adds the active item `weight · cost` under `name`. Rejects a duplicate name, a non-finite
    /// weight and a cost on another state size or control size.
    pub fn add(&mut self, name: &str, cost: Arc<dyn Cost>, weight: f64) -> Result<()> {
        let location = Location::Item("the cost sum");
        if self.items.iter().any(|i| i.name == name) {
            return Err(OcpError::InvalidArgument(format!("the cost sum already has a cost named '{name}'")));
        }
        if !weight.is_finite() {
            return Err(OcpError::NonFinite { what: "cost weight", location, index: self.items.len(), value: weight });
        }
        let s = cost.state();
        for (what, expected, found) in [
            ("cost state nx", self.state.nx(), s.nx()),
            ("cost state ndx", self.state.ndx(), s.ndx()),
            ("cost nu", self.nu, cost.nu()),
        ] {
            if expected != found {
                return Err(OcpError::Dimension { what, location, expected, found });
            }
        }
        let term = cost.as_diagonal_quadratic().and_then(DiagonalQuadraticTerm::new);
        self.items.push(CostItem { name: name.to_string(), cost, weight, active: true, term });
        self.items_changed();
        Ok(())
    }

    /// Builder form of [`CostSum::add`].
    pub fn with(mut self, name: &str, cost: Arc<dyn Cost>, weight: f64) -> Result<Self> {
        self.add(name, cost, weight)?;
        Ok(self)
    }

    fn find(&mut self, name: &str) -> Result<&mut CostItem> {
        self.items
            .iter_mut()
            .find(|i| i.name == name)
            .ok_or_else(|| OcpError::InvalidArgument(format!("the cost sum has no cost named '{name}'")))
    }

    /// After a change of the items or their switches: which items need their datas, and a fresh
    /// generation.
    fn items_changed(&mut self) {
        self.uses_item_datas = self.items.iter().any(|i| i.active && i.term.is_none());
        self.generation = fresh_generation();
    }

    /// True when every active item is a diagonal quadratic: the Hessian of the sum is then the
    /// constant sum of their `weight · diag(w)`.
    fn hessian_is_constant(&self) -> bool {
        !self.uses_item_datas
    }

    /// `out.lx`, `out.lu` ← `scale·∇ℓ` of a sum whose Hessian is constant (the other blocks are
    /// left alone); the same operations as the gradient part of [`CostSum::calc_diff_set`].
    fn set_gradient(&self, x: &[f64], u: &[f64], scale: f64, out: &mut CostDerivatives) {
        debug_assert!(self.hessian_is_constant());
        out.lx.fill(0.0);
        out.lu.fill(0.0);
        for item in self.items.iter().filter(|i| i.active) {
            if let Some(term) = &item.term {
                term.add_gradient(x, u, scale * item.weight, out);
            }
        }
    }

    /// The items' datas, looked up only when an active item is evaluated through its own layers
    /// (else empty: no item indexes it).
    fn item_datas<'a>(&self, data: &'a mut CostData) -> &'a mut [CostData] {
        if self.uses_item_datas {
            &mut workspace::<CostSumWorkspace>(&mut data.workspace).items
        } else {
            &mut []
        }
    }

    /// Switches item `name` on or off (error if there is no such item).
    pub fn set_active(&mut self, name: &str, active: bool) -> Result<()> {
        self.find(name)?.active = active;
        self.items_changed();
        Ok(())
    }

    /// Changes the weight of item `name` (finite).
    pub fn set_weight(&mut self, name: &str, weight: f64) -> Result<()> {
        if !weight.is_finite() {
            return Err(OcpError::InvalidArgument(format!("the weight of cost '{name}' must be finite, got {weight}")));
        }
        self.find(name)?.weight = weight;
        self.generation = fresh_generation();
        Ok(())
    }

    /// `(name, weight, active)` of every item, in insertion order.
    pub fn items(&self) -> impl ExactSizeIterator<Item = (&str, f64, bool)> {
        self.items.iter().map(|i| (i.name.as_str(), i.weight, i.active))
    }

    /// Number of items (active or not).
    pub fn len(&self) -> usize {
        self.items.len()
    }

    /// True when the sum has no item.
    pub fn is_empty(&self) -> bool {
        self.items.is_empty()
    }

    /// Overwrites `out` with `scale · ∇ℓ` and `scale · ∇²ℓ` (zeroes it, then accumulates); call
    /// after [`Cost::calc`] at the same point.
    pub fn calc_diff_set(&self, data: &mut CostData, x: &[f64], u: &[f64], scale: f64, out: &mut CostDerivatives) {
        out.set_zero();
        self.calc_diff(data, x, u, scale, out);
    }
}

impl Cost for CostSum {
    fn state(&self) -> &Arc<dyn StateManifold> {
        &self.state
    }
    fn nu(&self) -> usize {
        self.nu
    }
    fn create_data(&self) -> CostData {
        CostData::with_workspace(CostSumWorkspace { items: self.items.iter().map(|i| i.cost.create_data()).collect() })
    }
    fn calc(&self, data: &mut CostData, x: &[f64], u: &[f64]) -> f64 {
        let datas = self.item_datas(data);
        let mut total = 0.0;
        for (k, item) in self.items.iter().enumerate().filter(|(_, i)| i.active) {
            let value = match &item.term {
                Some(term) => term.value(x, u),
                None => datas.get_mut(k).map_or(0.0, |d| item.cost.calc(d, x, u)),
            };
            total += item.weight * value;
        }
        data.cost = total;
        total
    }
    fn calc_diff(&self, data: &mut CostData, x: &[f64], u: &[f64], w: f64, out: &mut CostDerivatives) {
        let datas = self.item_datas(data);
        for (k, item) in self.items.iter().enumerate().filter(|(_, i)| i.active) {
            match &item.term {
                Some(term) => term.add_derivatives(x, u, w * item.weight, out),
                None => {
                    if let Some(d) = datas.get_mut(k) {
                        item.cost.calc_diff(d, x, u, w * item.weight, out);
                    }
                }
            }
        }
    }
}

/// The running cost `ℓ(x, u)` and terminal cost `ℓ_T(x)` of a model, both [`CostSum`]s (the
/// terminal one is evaluated at `u = 0`, so it should hold state costs only).
///
/// This is the one place where cost sums are evaluated into a model's derivative blocks; the
/// unicycle and the differential models ([`crate::Pendulum`], [`crate::CartPole`]) all use it.
pub struct StageCosts {
    running: CostSum,
    terminal: CostSum,
    zero_u: DVector<f64>,
}

/// Datas of a [`StageCosts`].
pub struct StageCostsData {
    running: CostData,
    terminal: CostData,
    /// `(scale, generation)` of the running sum whose constant Hessian the model's own `out`
    /// holds, written by [`StageCosts::calc_diff_owned`] (`None` after any other write).
    held_hessian: Option<(f64, u64)>,
}

impl StageCosts {
    /// Pairs a running and a terminal cost sum (same state sizes and control size).
    pub fn new(running: CostSum, terminal: CostSum) -> Result<Self> {
        let location = Location::Item("the stage costs");
        for (what, expected, found) in [
            ("terminal cost nx", running.state.nx(), terminal.state.nx()),
            ("terminal cost ndx", running.state.ndx(), terminal.state.ndx()),
            ("terminal cost nu", running.nu, terminal.nu),
        ] {
            if expected != found {
                return Err(OcpError::Dimension { what, location, expected, found });
            }
        }
        let zero_u = DVector::zeros(running.nu);
        Ok(Self { running, terminal, zero_u })
    }

    /// The usual tracking costs, with `W = diag(w)`:
    /// running `ℓ = ½ (x ⊖ x_ref)ᵀ W_x (x ⊖ x_ref) + ½ uᵀ W_u u` (items `"state"` and
    /// `"control"`), terminal `ℓ_T = ½ (x ⊖ x_ref)ᵀ W_T (x ⊖ x_ref)` (item `"state"`).
    pub fn tracking(
        state: Arc<dyn StateManifold>,
        xref: DVector<f64>,
        w_state: DVector<f64>,
        w_control: DVector<f64>,
        w_terminal: DVector<f64>,
    ) -> Result<Self> {
        let nu = w_control.len();
        let location = Location::Item("the tracking costs");
        for (what, w) in [("state weights", &w_state), ("terminal weights", &w_terminal)] {
            if w.len() != state.ndx() {
                return Err(OcpError::Dimension { what, location, expected: state.ndx(), found: w.len() });
            }
        }
        let residual = Arc::new(StateResidual::new(state.clone(), xref, nu)?);
        let state_cost = ResidualCost::new(residual.clone(), Arc::new(WeightedQuadraticActivation::new(w_state)?))?;
        let control_cost = ResidualCost::new(
            Arc::new(ControlResidual::zero(state.clone(), nu)),
            Arc::new(WeightedQuadraticActivation::new(w_control)?),
        )?;
        let terminal_cost = ResidualCost::new(residual, Arc::new(WeightedQuadraticActivation::new(w_terminal)?))?;
        let running = CostSum::new(state.clone(), nu).with("state", Arc::new(state_cost), 1.0)?.with(
            "control",
            Arc::new(control_cost),
            1.0,
        )?;
        let terminal = CostSum::new(state, nu).with("state", Arc::new(terminal_cost), 1.0)?;
        Self::new(running, terminal)
    }

    /// Checks that the costs live on a state of sizes `nx = ndx = n` with `nu` controls (the
    /// Euclidean models of this crate).
    pub(crate) fn check_sizes(&self, location: &Location, n: usize, nu: usize) -> Result<()> {
        let s = &self.running.state;
        for (what, expected, found) in
            [("cost state nx", n, s.nx()), ("cost state ndx", n, s.ndx()), ("cost nu", nu, self.running.nu)]
        {
            if expected != found {
                return Err(OcpError::Dimension { what, location: location.clone(), expected, found });
            }
        }
        Ok(())
    }

    /// The running cost sum.
    pub fn running(&self) -> &CostSum {
        &self.running
    }
    /// The terminal cost sum.
    pub fn terminal(&self) -> &CostSum {
        &self.terminal
    }
    /// Mutable running cost sum (switch items, change weights) — before sharing the model.
    pub fn running_mut(&mut self) -> &mut CostSum {
        &mut self.running
    }
    /// Mutable terminal cost sum.
    pub fn terminal_mut(&mut self) -> &mut CostSum {
        &mut self.terminal
    }
    /// Datas of both sums.
    pub fn create_data(&self) -> StageCostsData {
        StageCostsData {
            running: self.running.create_data(),
            terminal: self.terminal.create_data(),
            held_hessian: None,
        }
    }
    /// `ℓ(x, u)`.
    pub fn calc(&self, data: &mut StageCostsData, x: &[f64], u: &[f64]) -> f64 {
        self.running.calc(&mut data.running, x, u)
    }
    /// `out ← scale · (∇ℓ, ∇²ℓ)` at `(x, u)` (after [`Self::calc`]).
    pub fn calc_diff(&self, data: &mut StageCostsData, x: &[f64], u: &[f64], scale: f64, out: &mut CostDerivatives) {
        data.held_hessian = None;
        self.running.calc_diff_set(&mut data.running, x, u, scale, out);
    }
    /// [`Self::calc_diff`] for a model whose `out` — its data's `l`, in the data that holds
    /// `data` — is written by these costs only: when every active running item is a diagonal
    /// quadratic, the Hessian blocks, constant, are written at the first call and kept, and the
    /// later calls at the same `scale` (with the sums unchanged) write the gradients alone, as a
    /// hand-written model keeps its constant blocks. The results are those of
    /// [`Self::calc_diff`] bit for bit; [`Self::calc_diff`] and [`Self::calc_diff_terminal`] on the
    /// same `data` end the holding.
    pub fn calc_diff_owned(
        &self,
        data: &mut StageCostsData,
        x: &[f64],
        u: &[f64],
        scale: f64,
        out: &mut CostDerivatives,
    ) {
        let r = &self.running;
        let key = (scale, r.generation);
        if r.hessian_is_constant() && data.held_hessian == Some(key) {
            r.set_gradient(x, u, scale, out);
        } else {
            r.calc_diff_set(&mut data.running, x, u, scale, out);
            data.held_hessian = r.hessian_is_constant().then_some(key);
        }
    }
    /// `ℓ_T(x)`.
    pub fn calc_terminal(&self, data: &mut StageCostsData, x: &[f64]) -> f64 {
        self.terminal.calc(&mut data.terminal, x, self.zero_u.as_slice())
    }
    /// `out ← (∇ℓ_T, ∇²ℓ_T)` at `x` (after [`Self::calc_terminal`]); the control blocks are
    /// those of the terminal sum at `u = 0` (zero for state-only costs).
    pub fn calc_diff_terminal(&self, data: &mut StageCostsData, x: &[f64], out: &mut CostDerivatives) {
        data.held_hessian = None;
        self.terminal.calc_diff_set(&mut data.terminal, x, self.zero_u.as_slice(), 1.0, out);
    }
}
