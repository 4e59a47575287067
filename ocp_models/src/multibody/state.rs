//! The state manifold of a multibody system, `x = (q, v)` (Crocoddyl's `StateMultibody`): the
//! [`ConfigurationSpace`] of `q` times `ℝ^nv`, so `nx = nq + nv`, `ndx = 2 nv`, `dx = (dq, dv)`,
//! `v ⊕ dv = v + dv`, `v1 ⊖ v0 = v1 − v0`, and every Jacobian is block-diagonal
//! `diag(J_q, ±I)`. A fixed-base model's state is a vector space.

use std::sync::Arc;

use ocp_core::linalg::{Argument, AssignOp, DMatrixViewMut, DVector};
use ocp_core::{ProductState, StateManifold, VectorState};
use rand::RngCore;

use super::configuration_space::ConfigurationSpace;
use super::model::Model;

/// `x = (q, v)` of a [`Model`] (see the module docs).
#[derive(Clone, Debug)]
pub struct MultibodyState {
    model: Arc<Model>,
    product: ProductState,
}

impl MultibodyState {
    /// The state manifold of `model`.
    pub fn new(model: Arc<Model>) -> Self {
        let nv = model.nv;
        let product =
            ProductState::new(Arc::new(ConfigurationSpace::new(model.clone())), Arc::new(VectorState::new(nv)));
        Self { model, product }
    }
    /// The model.
    pub fn model(&self) -> &Arc<Model> {
        &self.model
    }
}

impl StateManifold for MultibodyState {
    fn nx(&self) -> usize {
        self.product.nx()
    }
    fn ndx(&self) -> usize {
        self.product.ndx()
    }
    fn is_vector_space(&self) -> bool {
        !self.model.has_floating_base()
    }
    /// The free-flyer's 6 × 6 block of `∂q`; joints and velocities are Euclidean.
    fn diff_identity_but(&self) -> Option<usize> {
        Some(if self.model.has_floating_base() { 6 } else { 0 })
    }
    fn jdiff_leading_block(&self, x0: &[f64], x1: &[f64], block: DMatrixViewMut<'_, f64>) {
        self.product.jdiff_leading_block(x0, x1, block);
    }
    /// The neutral configuration and zero velocity.
    fn zero(&self) -> DVector<f64> {
        self.product.zero()
    }
    /// A random configuration ([`ConfigurationSpace`]'s) and velocities uniform in [−1, 1].
    fn random(&self, rng: &mut dyn RngCore) -> DVector<f64> {
        self.product.random(rng)
    }
    fn integrate(&self, x: &[f64], dx: &[f64], out: &mut [f64]) {
        self.product.integrate(x, dx, out)
    }
    fn diff(&self, x0: &[f64], x1: &[f64], out: &mut [f64]) {
        self.product.diff(x0, x1, out)
    }
    fn jdiff(
        &self,
        x0: &[f64],
        x1: &[f64],
        first: Option<DMatrixViewMut<'_, f64>>,
        second: Option<DMatrixViewMut<'_, f64>>,
        op: AssignOp,
    ) {
        self.product.jdiff(x0, x1, first, second, op)
    }
    fn jintegrate(
        &self,
        x: &[f64],
        dx: &[f64],
        first: Option<DMatrixViewMut<'_, f64>>,
        second: Option<DMatrixViewMut<'_, f64>>,
        op: AssignOp,
    ) {
        self.product.jintegrate(x, dx, first, second, op)
    }
    fn jintegrate_transport(&self, x: &[f64], dx: &[f64], j: DMatrixViewMut<'_, f64>, arg: Argument) {
        self.product.jintegrate_transport(x, dx, j, arg)
    }
}
