//! Buffers of a parametric model.

use crate::linalg::{DMatrix, DVector};
use std::any::Any;

/// Buffers of a [`super::ParametricActionModel`]: the blocks of [`crate::ActionData`] plus
/// those with respect to the parameters `p` (size `np`).
#[derive(Debug)]
pub struct ParametricData {
    /// `ℓ(x, p, u)`.
    pub cost: f64,
    /// `f(x, p, u)`, size `nx`.
    pub xnext: DVector<f64>,
    /// `∂f/∂x`, `ndx × ndx`.
    pub fx: DMatrix<f64>,
    /// `∂f/∂p`, `ndx × np`.
    pub fp: DMatrix<f64>,
    /// `∂f/∂u`, `ndx × nu`.
    pub fu: DMatrix<f64>,
    /// `∂ℓ/∂x`.
    pub lx: DVector<f64>,
    /// `∂ℓ/∂p`.
    pub lp: DVector<f64>,
    /// `∂ℓ/∂u`.
    pub lu: DVector<f64>,
    /// `∂²ℓ/∂x²`.
    pub lxx: DMatrix<f64>,
    /// `∂²ℓ/∂x∂p`, `ndx × np`.
    pub lxp: DMatrix<f64>,
    /// `∂²ℓ/∂x∂u`, `ndx × nu`.
    pub lxu: DMatrix<f64>,
    /// `∂²ℓ/∂p²`, `np × np`.
    pub lpp: DMatrix<f64>,
    /// `∂²ℓ/∂p∂u`, `np × nu`.
    pub lpu: DMatrix<f64>,
    /// `∂²ℓ/∂u²`.
    pub luu: DMatrix<f64>,
    /// Model-specific workspace (see [`crate::workspace`]).
    pub workspace: Option<Box<dyn Any + Send + Sync>>,
}

impl ParametricData {
    /// Zeroed buffers.
    pub fn new(nx: usize, ndx: usize, np: usize, nu: usize) -> Self {
        Self {
            cost: 0.0,
            xnext: DVector::zeros(nx),
            fx: DMatrix::zeros(ndx, ndx),
            fp: DMatrix::zeros(ndx, np),
            fu: DMatrix::zeros(ndx, nu),
            lx: DVector::zeros(ndx),
            lp: DVector::zeros(np),
            lu: DVector::zeros(nu),
            lxx: DMatrix::zeros(ndx, ndx),
            lxp: DMatrix::zeros(ndx, np),
            lxu: DMatrix::zeros(ndx, nu),
            lpp: DMatrix::zeros(np, np),
            lpu: DMatrix::zeros(np, nu),
            luu: DMatrix::zeros(nu, nu),
            workspace: None,
        }
    }
    /// Zeroes every cost derivative block (`Lx, Lp, Lu, Lxx, Lxp, Lxu, Lpp, Lpu, Luu`), for models
    /// that accumulate several cost terms.
    pub fn clear_cost_derivatives(&mut self) {
        for v in [&mut self.lx, &mut self.lp, &mut self.lu] {
            v.as_mut_slice().fill(0.0);
        }
        for m in [&mut self.lxx, &mut self.lxp, &mut self.lxu, &mut self.lpp, &mut self.lpu, &mut self.luu] {
            m.as_mut_slice().fill(0.0);
        }
    }
    /// Attaches a model-specific workspace.
    pub fn with_workspace<W: Any + Send + Sync>(mut self, w: W) -> Self {
        self.workspace = Some(Box::new(w));
        self
    }
}
