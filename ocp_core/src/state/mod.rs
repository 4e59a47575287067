//! State manifolds: the space the state `x` lives in, with its tangent space of size `ndx`.
//!
//! Conventions (shared with Crocoddyl): `integrate(x, dx) = x ⊕ dx`, `diff(x0, x1) = x1 ⊖ x0`
//! ("second minus first"), so `integrate(x0, diff(x0, x1)) = x1`.

mod product;
mod vector;

pub use product::ProductState;
pub use vector::VectorState;

use crate::linalg::{AssignOp, DMatrix, DMatrixViewMut, DVector};
use rand::RngCore;
use std::fmt::Debug;

/// A differentiable manifold of states, object-safe so problems can hold `Arc<dyn StateManifold>`.
///
/// All routines write into caller-owned buffers; nothing here allocates except the provided
/// `*_vec` conveniences.
pub trait StateManifold: Send + Sync + Debug {
    /// Size of a point (e.g. `nq + nv` with a quaternion).
    fn nx(&self) -> usize;
    /// Size of the tangent space.
    fn ndx(&self) -> usize;
    /// The neutral point.
    fn zero(&self) -> DVector<f64>;
    /// True when this is `ℝⁿ` itself: `x ⊕ dx = x + dx`, `x1 ⊖ x0 = x1 − x0`, so that
    /// `∂(x1 ⊖ x0)/∂x1 = I` (residuals use it to skip products with identity Jacobians).
    /// Default `false`.
    fn is_vector_space(&self) -> bool {
        false
    }
    /// `Some(k)` when, at every point, `∂(x1 ⊖ x0)/∂x1` is the identity outside its leading
    /// `k × k` block (and zero off that block): e.g. `k = 6` for a floating base followed by
    /// Euclidean coordinates. Residuals declare the structure so that costs skip the identity
    /// part. Default `None` (no such structure known).
    fn diff_identity_but(&self) -> Option<usize> {
        None
    }
    /// The leading `k × k` block of `∂(x1 ⊖ x0)/∂x1` into `block`, for a manifold whose
    /// [`Self::diff_identity_but`] is `Some(k)` (the rest of the Jacobian is the identity); a
    /// manifold reporting `Some(k > 0)` must implement it (the derivative checker tests it through
    /// any state residual). The default writes nothing.
    fn jdiff_leading_block(&self, _x0: &[f64], _x1: &[f64], _block: DMatrixViewMut<'_, f64>) {}
    /// A random point drawn from `rng` (seed it for reproducible tests).
    fn random(&self, rng: &mut dyn RngCore) -> DVector<f64>;
    /// `out = x ⊕ dx`.
    fn integrate(&self, x: &[f64], dx: &[f64], out: &mut [f64]);
    /// `out = x1 ⊖ x0`.
    fn diff(&self, x0: &[f64], x1: &[f64], out: &mut [f64]);
    /// Jacobians of `x1 ⊖ x0` with respect to `x0` (`first`) and/or `x1` (`second`), each
    /// `ndx × ndx`, written with `op`. Pass `None` for a Jacobian that is not wanted.
    fn jdiff(
        &self,
        x0: &[f64],
        x1: &[f64],
        first: Option<DMatrixViewMut<'_, f64>>,
        second: Option<DMatrixViewMut<'_, f64>>,
        op: AssignOp,
    );
    /// Jacobians of `x ⊕ dx` with respect to `x` (`first`) and/or `dx` (`second`), each
    /// `ndx × ndx` (tangent at `x ⊕ dx` from tangent at `x`), written with `op`.
    fn jintegrate(
        &self,
        x: &[f64],
        dx: &[f64],
        first: Option<DMatrixViewMut<'_, f64>>,
        second: Option<DMatrixViewMut<'_, f64>>,
        op: AssignOp,
    );
    /// In place `J ← J_arg(x, dx) · J`, where `J_arg` is the Jacobian of `x ⊕ dx` with respect to
    /// `arg`: it moves the columns of `J` (tangent vectors at `x`) to the tangent space at
    /// `x ⊕ dx` without forming `J_arg`. The identity on Euclidean spaces.
    fn jintegrate_transport(&self, x: &[f64], dx: &[f64], j: DMatrixViewMut<'_, f64>, arg: crate::linalg::Argument);

    /// Allocating convenience: `x ⊕ dx`.
    fn integrate_vec(&self, x: &[f64], dx: &[f64]) -> DVector<f64> {
        let mut out = DVector::zeros(self.nx());
        self.integrate(x, dx, out.as_mut_slice());
        out
    }
    /// Allocating convenience: `x1 ⊖ x0`.
    fn diff_vec(&self, x0: &[f64], x1: &[f64]) -> DVector<f64> {
        let mut out = DVector::zeros(self.ndx());
        self.diff(x0, x1, out.as_mut_slice());
        out
    }
    /// Allocating convenience: both Jacobians of `diff`, `(∂/∂x0, ∂/∂x1)`.
    fn jdiff_mats(&self, x0: &[f64], x1: &[f64]) -> (DMatrix<f64>, DMatrix<f64>) {
        let n = self.ndx();
        let (mut a, mut b) = (DMatrix::zeros(n, n), DMatrix::zeros(n, n));
        self.jdiff(
            x0,
            x1,
            Some(crate::linalg::mview_mut(&mut a)),
            Some(crate::linalg::mview_mut(&mut b)),
            AssignOp::Set,
        );
        (a, b)
    }
    /// Allocating convenience: both Jacobians of `integrate`, `(∂/∂x, ∂/∂dx)`.
    fn jintegrate_mats(&self, x: &[f64], dx: &[f64]) -> (DMatrix<f64>, DMatrix<f64>) {
        let n = self.ndx();
        let (mut a, mut b) = (DMatrix::zeros(n, n), DMatrix::zeros(n, n));
        self.jintegrate(
            x,
            dx,
            Some(crate::linalg::mview_mut(&mut a)),
            Some(crate::linalg::mview_mut(&mut b)),
            AssignOp::Set,
        );
        (a, b)
    }
}
