//! Costs whose description is updated in place between solves.

use super::{ParametricCost, ParametricData};
use std::sync::{PoisonError, RwLock};

/// A [`ParametricCost`] behind a lock, so an MPC can change its references in place while the
/// problem holds it (`Arc<SharedCost<C>>` both in the node and in the controller). Reads take an
/// uncontended read lock per evaluation; updates take the write lock between solves.
#[derive(Debug, Default)]
pub struct SharedCost<C> {
    inner: RwLock<C>,
}

impl<C> SharedCost<C> {
    /// Wraps `cost`.
    pub fn new(cost: C) -> Self {
        Self { inner: RwLock::new(cost) }
    }
    /// Modifies the cost in place (no allocation unless `f` allocates).
    pub fn update(&self, f: impl FnOnce(&mut C)) {
        f(&mut self.inner.write().unwrap_or_else(PoisonError::into_inner));
    }
    /// Reads the cost.
    pub fn with<R>(&self, f: impl FnOnce(&C) -> R) -> R {
        f(&self.inner.read().unwrap_or_else(PoisonError::into_inner))
    }
}

impl<C: ParametricCost> ParametricCost for SharedCost<C> {
    fn calc(&self, d: &mut ParametricData, x: &[f64], p: &[f64], u: &[f64]) {
        self.inner.read().unwrap_or_else(PoisonError::into_inner).calc(d, x, p, u)
    }
    fn calc_diff(&self, d: &mut ParametricData, x: &[f64], p: &[f64], u: &[f64]) {
        self.inner.read().unwrap_or_else(PoisonError::into_inner).calc_diff(d, x, p, u)
    }
}
