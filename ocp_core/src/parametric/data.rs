//! Buffers of a parametric model.

use super::ParametricActionModel;
use crate::action::Shape2;
use crate::cost_derivatives::CostDerivatives;
use crate::error::{Location, OcpError, Result};
use crate::linalg::{copy_block, copy_block_transposed, DMatrix, DVector};
use std::any::Any;

/// Buffers of a [`super::ParametricActionModel`]: the blocks of [`crate::ActionData`] plus
/// those with respect to the parameters `p` (size `np`). The cost's derivatives in `x` and `u`
/// are in `l`, those involving `p` in `lp`, `lxp`, `lpp`, `lpu`.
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
    /// The derivatives of `ℓ` in `x` and `u`: `Lx`, `Lu`, `Lxx`, `Lxu`, `Luu`.
    pub l: CostDerivatives,
    /// `∂ℓ/∂p`, size `np`.
    pub lp: DVector<f64>,
    /// `∂²ℓ/∂x∂p`, `ndx × np`.
    pub lxp: DMatrix<f64>,
    /// `∂²ℓ/∂p²`, `np × np`.
    pub lpp: DMatrix<f64>,
    /// `∂²ℓ/∂p∂u`, `np × nu`.
    pub lpu: DMatrix<f64>,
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
            l: CostDerivatives::zeros(ndx, nu),
            lp: DVector::zeros(np),
            lxp: DMatrix::zeros(ndx, np),
            lpp: DMatrix::zeros(np, np),
            lpu: DMatrix::zeros(np, nu),
            workspace: None,
        }
    }
    /// Checks every block against `shape`; the error names the block (`Fp`, `Lpu`, …), the model
    /// and `location`.
    pub fn check_shape(&self, shape: ParametricShape, model: &str, location: Location) -> Result<()> {
        let ParametricShape { nx, ndx, np, nu } = shape;
        let values_and_dynamics: [(&'static str, Shape2, Shape2); 4] = [
            ("xnext", (nx, 1), self.xnext.shape()),
            ("Fx", (ndx, ndx), self.fx.shape()),
            ("Fp", (ndx, np), self.fp.shape()),
            ("Fu", (ndx, nu), self.fu.shape()),
        ];
        let cost = self.l.shapes(ndx, nu).map(|(block, expected, found)| (block.name(), expected, found));
        let parameter_costs: [(&'static str, Shape2, Shape2); 4] = [
            ("Lp", (np, 1), self.lp.shape()),
            ("Lxp", (ndx, np), self.lxp.shape()),
            ("Lpp", (np, np), self.lpp.shape()),
            ("Lpu", (np, nu), self.lpu.shape()),
        ];
        for (block, expected, found) in values_and_dynamics.into_iter().chain(cost).chain(parameter_costs) {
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
        self.l.set_zero();
        self.lp.as_mut_slice().fill(0.0);
        for m in [&mut self.lxp, &mut self.lpp, &mut self.lpu] {
            m.as_mut_slice().fill(0.0);
        }
    }
    /// Writes the cost derivatives with respect to `y = (x, p)` and `u` into `out` (sized for
    /// `ndx + np` tangent directions): `Ly = [Lx; Lp]`, `Lyy = [[Lxx, Lxp], [Lxpᵀ, Lpp]]` and, if
    /// `with_u`, `Lu`, `Lyu = [Lxu; Lpu]`, `Luu` (the blocks of [`super::HoldNode`] and
    /// [`super::ParameterUpdateNode`]).
    pub(crate) fn write_augmented_cost(&self, out: &mut CostDerivatives, with_u: bool) {
        let (l, ndx) = (&self.l, self.l.ndx());
        out.lx.as_mut_slice()[..ndx].copy_from_slice(l.lx.as_slice());
        out.lx.as_mut_slice()[ndx..].copy_from_slice(self.lp.as_slice());
        copy_block(&mut out.lxx, 0, 0, &l.lxx);
        copy_block(&mut out.lxx, 0, ndx, &self.lxp);
        copy_block_transposed(&mut out.lxx, ndx, 0, &self.lxp);
        copy_block(&mut out.lxx, ndx, ndx, &self.lpp);
        if with_u {
            out.lu.as_mut_slice().copy_from_slice(l.lu.as_slice());
            copy_block(&mut out.lxu, 0, 0, &l.lxu);
            copy_block(&mut out.lxu, ndx, 0, &self.lpu);
            out.luu.as_mut_slice().copy_from_slice(l.luu.as_slice());
        }
    }
    /// Attaches a model-specific workspace.
    pub fn with_workspace<W: Any + Send + Sync>(mut self, w: W) -> Self {
        self.workspace = Some(Box::new(w));
        self
    }
}
