//! Buffers of a parametric model.

use super::ParametricActionModel;
use crate::action::Shape2;
use crate::error::{Location, OcpError, Result};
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

/// The sizes a [`ParametricData`] is built for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ParametricShape {
    /// Size of a point `x` of the base manifold (without the parameters).
    pub nx: usize,
    /// Size of its tangent vectors.
    pub ndx: usize,
    /// Number of parameters `p`.
    pub np: usize,
    /// Number of controls.
    pub nu: usize,
}

impl ParametricShape {
    /// The sizes of `model`'s data.
    pub fn of(model: &dyn ParametricActionModel) -> Self {
        let s = model.state();
        Self { nx: s.nx(), ndx: s.ndx(), np: model.np(), nu: model.nu() }
    }
}

impl ParametricData {
    /// Zeroed buffers sized for `model`.
    pub fn for_model(model: &dyn ParametricActionModel) -> Self {
        Self::with_shape(ParametricShape::of(model))
    }
    /// Zeroed buffers for the sizes `shape`, named so they cannot be swapped.
    pub fn with_shape(shape: ParametricShape) -> Self {
        let ParametricShape { nx, ndx, np, nu } = shape;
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
    /// Checks every block against `shape`; the error names the block (`Fp`, `Lpu`, …), the model
    /// and `location`.
    pub fn check_shape(&self, shape: ParametricShape, model: &str, location: Location) -> Result<()> {
        let ParametricShape { nx, ndx, np, nu } = shape;
        let shapes: [(&'static str, Shape2, Shape2); 14] = [
            ("xnext", (nx, 1), self.xnext.shape()),
            ("Fx", (ndx, ndx), self.fx.shape()),
            ("Fp", (ndx, np), self.fp.shape()),
            ("Fu", (ndx, nu), self.fu.shape()),
            ("Lx", (ndx, 1), self.lx.shape()),
            ("Lp", (np, 1), self.lp.shape()),
            ("Lu", (nu, 1), self.lu.shape()),
            ("Lxx", (ndx, ndx), self.lxx.shape()),
            ("Lxp", (ndx, np), self.lxp.shape()),
            ("Lxu", (ndx, nu), self.lxu.shape()),
            ("Lpp", (np, np), self.lpp.shape()),
            ("Lpu", (np, nu), self.lpu.shape()),
            ("Luu", (nu, nu), self.luu.shape()),
            ("cost", (1, 1), (1, 1)),
        ];
        for (block, expected, found) in shapes {
            if expected != found {
                return Err(OcpError::ParametricDataShape {
                    model: model.to_string(),
                    location,
                    block,
                    expected,
                    found,
                });
            }
        }
        Ok(())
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
