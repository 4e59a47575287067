//! An affine residual on a Euclidean state, handy for tests.

use super::{Residual, ResidualData};
use crate::util::{check_dvector, check_matrix};
use ocp_core::linalg::vview;
use ocp_core::{DMatrix, DVector, Location, Result, StateManifold, VectorState};
use std::sync::Arc;

/// `r(x, u) = C x + D u + e` on `x ∈ ℝ^nx`, with constant `Rx = C` (`nr × nx`) and `Ru = D`
/// (`nr × nu`), written once in `create_data`.
#[derive(Debug, Clone)]
pub struct LinearResidual {
    state: Arc<dyn StateManifold>,
    c: DMatrix<f64>,
    d: DMatrix<f64>,
    e: DVector<f64>,
}

impl LinearResidual {
    /// `r = C x + D u + e`; `nr = C.nrows()`, `nx = C.ncols()`, `nu = D.ncols()`. Checks that
    /// `D` has `nr` rows, `e` has `nr` entries and everything is finite.
    pub fn new(c: DMatrix<f64>, d: DMatrix<f64>, e: DVector<f64>) -> Result<Self> {
        let loc = Location::Item("the linear residual");
        let (nr, nx, nu) = (c.nrows(), c.ncols(), d.ncols());
        check_matrix("C", "rows of C", "columns of C", &loc, &c, nr, nx)?;
        check_matrix("D", "rows of D", "columns of D", &loc, &d, nr, nu)?;
        check_dvector("e", &loc, &e, nr)?;
        Ok(Self { state: Arc::new(VectorState::new(nx)), c, d, e })
    }
}

impl Residual for LinearResidual {
    fn state(&self) -> &Arc<dyn StateManifold> {
        &self.state
    }
    fn nr(&self) -> usize {
        self.c.nrows()
    }
    fn nu(&self) -> usize {
        self.d.ncols()
    }
    fn is_affine(&self) -> bool {
        true
    }
    fn create_data(&self) -> ResidualData {
        let mut data = ResidualData::new(self.nr(), self.c.ncols(), self.nu());
        data.rx.copy_from(&self.c);
        data.ru.copy_from(&self.d);
        data
    }
    fn calc(&self, data: &mut ResidualData, x: &[f64], u: &[f64]) {
        data.r.copy_from(&self.e);
        data.r.gemv(1.0, &self.c, &vview(x), 1.0);
        data.r.gemv(1.0, &self.d, &vview(u), 1.0);
    }
    fn calc_diff(&self, _data: &mut ResidualData, _x: &[f64], _u: &[f64]) {}
}
