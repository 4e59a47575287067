//! Costs `ℓ(x, u)` and the residual cost `a(r(x, u))`.

use crate::activation::Activation;
use crate::diagonal_quadratic::DiagonalQuadratic;
use crate::gauss_newton::{add_gradient, add_hessian_block};
use crate::residual::{Residual, ResidualData};
use ocp_core::{workspace, CostDerivatives, DMatrix, DVector, Location, OcpError, Result, StateManifold};
use std::any::Any;
use std::sync::Arc;

/// Buffers of one cost evaluation: the value and a cost-specific workspace (derivatives are
/// accumulated straight into the caller's [`CostDerivatives`], usually the field `l` of its
/// data).
#[derive(Debug)]
pub struct CostData {
    /// `ℓ(x, u)` after [`Cost::calc`] (unweighted).
    pub cost: f64,
    /// Cost-specific buffers (residual data, activation derivatives, sub-cost datas).
    pub workspace: Option<Box<dyn Any + Send + Sync>>,
}

impl CostData {
    /// A data holding `workspace`.
    pub fn with_workspace<W: Any + Send + Sync>(w: W) -> Self {
        Self { cost: 0.0, workspace: Some(Box::new(w)) }
    }
}

/// A twice-differentiable cost `ℓ(x, u)` on the manifold `state()` with `nu` controls. Same
/// contract as [`ocp_core::ActionModel`] (model/data split, `calc_diff` after `calc` at the same
/// point, sizes assumed valid, no allocation).
///
/// A model keeping its costs' datas in its workspace evaluates them straight into its own
/// blocks, borrowing the two fields apart:
/// `cost.calc_diff(workspace::<CostData>(&mut data.workspace), x, u, 1.0, &mut data.l)`.
pub trait Cost: Send + Sync {
    /// The state manifold of `x`.
    fn state(&self) -> &Arc<dyn StateManifold>;
    /// Number of controls.
    fn nu(&self) -> usize;
    /// Buffers for this cost.
    fn create_data(&self) -> CostData;
    /// Evaluates `data.cost = ℓ(x, u)` and returns it.
    fn calc(&self, data: &mut CostData, x: &[f64], u: &[f64]) -> f64;
    /// Accumulates `w·∇ℓ` and `w·∇²ℓ` into `out`: `Lx += w ∂ℓ/∂x`, `Lu += w ∂ℓ/∂u`,
    /// `Lxx += w ∂²ℓ/∂x²`, `Lxu += w ∂²ℓ/∂x∂u`, `Luu += w ∂²ℓ/∂u²`.
    fn calc_diff(&self, data: &mut CostData, x: &[f64], u: &[f64], w: f64, out: &mut CostDerivatives);
    /// `Some` when `ℓ(x, u) = ½ Σᵢ wᵢ (zᵢ − cᵢ)²` for `z` the state (on a vector space) or the
    /// control: a [`crate::CostSum`] then evaluates it in its own loop, with the same results
    /// (see [`crate::diagonal_quadratic`]). Default `None`.
    fn as_diagonal_quadratic(&self) -> Option<DiagonalQuadratic<'_>> {
        None
    }
}

/// The cost `ℓ(x, u) = a(r(x, u))` of an [`Activation`] `a` on a [`Residual`] `r`.
///
/// Derivatives (with `R = [Rx Ru]` the residual Jacobian, `a_r`, `A_rr` the activation's):
/// gradient `∇ℓ = Rᵀ a_r` and Gauss–Newton Hessian `∇²ℓ ≈ Rᵀ A_rr R`, i.e.
/// `Lx = Rxᵀ a_r`, `Lu = Ruᵀ a_r`, `Lxx = Rxᵀ A_rr Rx`, `Lxu = Rxᵀ A_rr Ru`, `Luu = Ruᵀ A_rr Ru`.
/// The Hessian is exact when `r` is affine (every residual of this crate on a Euclidean state);
/// on curved manifolds it drops the residual's second derivative `Σ a_rᵢ ∇²rᵢ`.
pub struct ResidualCost {
    residual: Arc<dyn Residual>,
    activation: Arc<dyn Activation>,
}

struct ResidualCostWorkspace {
    res: ResidualData,
    ar: DVector<f64>,
    arr: DMatrix<f64>,
    arr_rx: DMatrix<f64>,
    arr_ru: DMatrix<f64>,
}

impl ResidualCost {
    /// `a(r(x, u))`; the activation must have the residual's size `nr`.
    pub fn new(residual: Arc<dyn Residual>, activation: Arc<dyn Activation>) -> Result<Self> {
        if activation.nr() != residual.nr() {
            return Err(OcpError::Dimension {
                what: "activation nr",
                location: Location::Item("the residual cost"),
                expected: residual.nr(),
                found: activation.nr(),
            });
        }
        Ok(Self { residual, activation })
    }
    /// The residual.
    pub fn residual(&self) -> &Arc<dyn Residual> {
        &self.residual
    }
    /// The activation.
    pub fn activation(&self) -> &Arc<dyn Activation> {
        &self.activation
    }
}

impl Cost for ResidualCost {
    fn state(&self) -> &Arc<dyn StateManifold> {
        self.residual.state()
    }
    fn nu(&self) -> usize {
        self.residual.nu()
    }
    fn create_data(&self) -> CostData {
        let (nr, ndx, nu) = (self.residual.nr(), self.residual.state().ndx(), self.residual.nu());
        CostData::with_workspace(ResidualCostWorkspace {
            res: self.residual.create_data(),
            ar: DVector::zeros(nr),
            arr: DMatrix::zeros(nr, nr),
            arr_rx: DMatrix::zeros(nr, ndx),
            arr_ru: DMatrix::zeros(nr, nu),
        })
    }
    fn calc(&self, data: &mut CostData, x: &[f64], u: &[f64]) -> f64 {
        let ws = workspace::<ResidualCostWorkspace>(&mut data.workspace);
        self.residual.calc(&mut ws.res, x, u);
        data.cost = self.activation.calc(ws.res.r.as_slice());
        data.cost
    }
    fn calc_diff(&self, data: &mut CostData, x: &[f64], u: &[f64], w: f64, out: &mut CostDerivatives) {
        let ws = workspace::<ResidualCostWorkspace>(&mut data.workspace);
        self.residual.calc_diff(&mut ws.res, x, u);
        self.activation.calc_diff(ws.res.r.as_slice(), &mut ws.ar, &mut ws.arr);
        let res = &ws.res;
        let [bx, bu] = self.residual.jacobian_blocks();
        let diagonal = self.activation.has_diagonal_hessian();
        add_gradient(&mut out.lx, w, bx, &res.rx, &ws.ar);
        add_gradient(&mut out.lu, w, bu, &res.ru, &ws.ar);
        let (x, u) = ((bx, &res.rx), (bu, &res.ru));
        add_hessian_block(&mut out.lxx, w, x, x, &ws.arr, diagonal, &mut ws.arr_rx);
        add_hessian_block(&mut out.lxu, w, x, u, &ws.arr, diagonal, &mut ws.arr_ru);
        add_hessian_block(&mut out.luu, w, u, u, &ws.arr, diagonal, &mut ws.arr_ru);
    }
    /// A shifted-identity residual under a diagonal quadratic activation.
    fn as_diagonal_quadratic(&self) -> Option<DiagonalQuadratic<'_>> {
        let residual = self.residual.as_shifted_identity()?;
        let weights = self.activation.diagonal_quadratic_weights()?;
        Some(DiagonalQuadratic { residual, weights })
    }
}
