//! Weighted sums of named residual costs evaluated from a [`MultibodyPoint`].

use super::point::{MultibodyPoint, Requirements};
use super::residual::MultibodyResidual;
use crate::activation::Activation;
use crate::gauss_newton::{add_gradient, add_hessian_block, add_hessian_identity_but, add_hessian_rows_diagonal};
use crate::residual::JacobianBlock;
use crate::residual::ResidualData;
use ocp_core::{CostDerivatives, DMatrix, DVector, Location, OcpError, Result, StateManifold};
use std::sync::Arc;

/// One named item `w·a(r(x, u))`.
struct Item {
    name: String,
    residual: Arc<dyn MultibodyResidual>,
    activation: Arc<dyn Activation>,
    weight: f64,
    active: bool,
}

/// The buffers of one item: the residual's data and the activation's derivatives.
struct ItemData {
    res: ResidualData,
    ar: DVector<f64>,
    arr: DMatrix<f64>,
    arr_rx: DMatrix<f64>,
    arr_ru: DMatrix<f64>,
    /// Column indices of one row's nonzeros in `Rx` and `Ru`.
    idx_x: Vec<usize>,
    idx_u: Vec<usize>,
}

/// Buffers of a [`MultibodyCosts`], one per item (active or not).
pub struct MultibodyCostsData {
    items: Vec<ItemData>,
    /// Each item's unweighted value `a(r)` after `calc` (0 for inactive items).
    pub values: Vec<f64>,
}

/// `ℓ(x, u) = Σ_{i active} wᵢ aᵢ(rᵢ(x, u))` over named residual costs that read the model's
/// [`MultibodyPoint`] (Crocoddyl's `CostModelSum` of `CostModelResidual`s).
///
/// Derivatives are Gauss–Newton, as Crocoddyl's: `Lx = Σ wᵢ Rxᵢᵀ a_r`, `Lxx = Σ wᵢ Rxᵢᵀ A_rr Rxᵢ`,
/// and likewise for `u` (exact Hessians for residuals affine in `(x ⊖ ·, u)`).
pub struct MultibodyCosts {
    state: Arc<dyn StateManifold>,
    nu: usize,
    items: Vec<Item>,
}

impl MultibodyCosts {
    /// An empty sum for residuals on `state` with `nu` controls.
    pub fn new(state: Arc<dyn StateManifold>, nu: usize) -> Self {
        Self { state, nu, items: Vec::new() }
    }

    /// Adds the active item `weight · activation(residual)` under `name`: rejects a duplicate
    /// name, a non-finite weight, a residual on another state or control size and an activation
    /// of another size.
    pub fn add(
        &mut self,
        name: &str,
        residual: Arc<dyn MultibodyResidual>,
        activation: Arc<dyn Activation>,
        weight: f64,
    ) -> Result<()> {
        let location = Location::Item("the multibody cost sum");
        if self.items.iter().any(|i| i.name == name) {
            return Err(OcpError::InvalidArgument(format!("the cost sum already has a cost named '{name}'")));
        }
        if !weight.is_finite() {
            return Err(OcpError::NonFinite { what: "cost weight", location, index: self.items.len(), value: weight });
        }
        let s = residual.state();
        for (what, expected, found) in [
            ("residual state nx", self.state.nx(), s.nx()),
            ("residual state ndx", self.state.ndx(), s.ndx()),
            ("residual nu", self.nu, residual.nu()),
            ("activation nr", residual.nr(), activation.nr()),
        ] {
            if expected != found {
                return Err(OcpError::Dimension { what, location, expected, found });
            }
        }
        self.items.push(Item { name: name.to_string(), residual, activation, weight, active: true });
        Ok(())
    }

    /// Builder form of [`MultibodyCosts::add`].
    pub fn with(
        mut self,
        name: &str,
        residual: Arc<dyn MultibodyResidual>,
        activation: Arc<dyn Activation>,
        weight: f64,
    ) -> Result<Self> {
        self.add(name, residual, activation, weight)?;
        Ok(self)
    }

    /// Switches item `name` on or off.
    pub fn set_active(&mut self, name: &str, active: bool) -> Result<()> {
        match self.items.iter_mut().find(|i| i.name == name) {
            Some(i) => {
                i.active = active;
                Ok(())
            }
            None => Err(OcpError::InvalidArgument(format!("the cost sum has no cost named '{name}'"))),
        }
    }

    /// `(name, weight, active)` of every item, in insertion order.
    pub fn items(&self) -> impl ExactSizeIterator<Item = (&str, f64, bool)> {
        self.items.iter().map(|i| (i.name.as_str(), i.weight, i.active))
    }

    /// The state manifold.
    pub fn state(&self) -> &Arc<dyn StateManifold> {
        &self.state
    }

    /// Number of controls.
    pub fn nu(&self) -> usize {
        self.nu
    }

    /// What the active residuals need the model to compute.
    pub fn requirements(&self) -> Requirements {
        self.items.iter().filter(|i| i.active).fold(Requirements::default(), |r, i| r.union(i.residual.requirements()))
    }

    /// Buffers for every item.
    pub fn create_data(&self) -> MultibodyCostsData {
        let ndx = self.state.ndx();
        let items = self
            .items
            .iter()
            .map(|i| {
                let nr = i.residual.nr();
                ItemData {
                    res: i.residual.create_data(),
                    ar: DVector::zeros(nr),
                    arr: DMatrix::zeros(nr, nr),
                    arr_rx: DMatrix::zeros(nr, ndx),
                    arr_ru: DMatrix::zeros(nr, self.nu),
                    idx_x: vec![0; ndx],
                    idx_u: vec![0; self.nu],
                }
            })
            .collect();
        MultibodyCostsData { items, values: vec![0.0; self.items.len()] }
    }

    /// `ℓ(x, u)`, with each item's value in `data.values`.
    pub fn calc(&self, data: &mut MultibodyCostsData, point: &MultibodyPoint, x: &[f64], u: &[f64]) -> f64 {
        let mut total = 0.0;
        for ((item, d), value) in self.items.iter().zip(&mut data.items).zip(&mut data.values) {
            *value = 0.0;
            if item.active {
                item.residual.calc(&mut d.res, point, x, u);
                *value = item.activation.calc(d.res.r.as_slice());
                total += item.weight * *value;
            }
        }
        total
    }

    /// Overwrites `out` with `scale·∇ℓ` and the Gauss–Newton `scale·∇²ℓ`; after [`Self::calc`] at
    /// the same point and the model's own derivatives.
    pub fn calc_diff(
        &self,
        data: &mut MultibodyCostsData,
        point: &MultibodyPoint,
        x: &[f64],
        u: &[f64],
        scale: f64,
        out: &mut CostDerivatives,
    ) {
        out.set_zero();
        for (item, d) in self.items.iter().zip(&mut data.items).filter(|(i, _)| i.active) {
            item.residual.calc_diff(&mut d.res, point, x, u);
            item.activation.calc_diff(d.res.r.as_slice(), &mut d.ar, &mut d.arr);
            let w = scale * item.weight;
            let [bx, bu] = item.residual.jacobian_blocks();
            let diagonal = item.activation.has_diagonal_hessian();
            let res = &d.res;
            add_gradient(&mut out.lx, w, bx, &res.rx, &d.ar);
            add_gradient(&mut out.lu, w, bu, &res.ru, &d.ar);
            let (bxr, bur) = ((bx, &res.rx), (bu, &res.ru));
            if let (true, JacobianBlock::IdentityBut(k), JacobianBlock::Zero) = (diagonal, bx, bu) {
                // A state residual on a floating base: a k × k block and a diagonal.
                add_hessian_identity_but(&mut out.lxx, w, k, &res.rx, &d.arr);
                continue;
            }
            if diagonal && bx == JacobianBlock::General {
                // Row by row over the nonzeros: state residuals on a floating base and barriers
                // with inactive rows are mostly zeros.
                let (ix, iu) = (&mut d.idx_x, &mut d.idx_u);
                add_hessian_rows_diagonal(&mut out.lxx, w, &res.rx, &res.rx, &d.arr, ix, iu, true);
                if bu == JacobianBlock::General {
                    add_hessian_rows_diagonal(&mut out.lxu, w, &res.rx, &res.ru, &d.arr, ix, iu, false);
                    add_hessian_rows_diagonal(&mut out.luu, w, &res.ru, &res.ru, &d.arr, iu, ix, true);
                    continue;
                }
            } else {
                add_hessian_block(&mut out.lxx, w, bxr, bxr, &d.arr, diagonal, &mut d.arr_rx);
            }
            add_hessian_block(&mut out.lxu, w, bxr, bur, &d.arr, diagonal, &mut d.arr_ru);
            add_hessian_block(&mut out.luu, w, bur, bur, &d.arr, diagonal, &mut d.arr_ru);
        }
    }

    /// The residual of item `name` and its index (for checks and reports).
    pub fn residual(&self, name: &str) -> Option<&Arc<dyn MultibodyResidual>> {
        self.items.iter().find(|i| i.name == name).map(|i| &i.residual)
    }
}
