//! Cartesian product of two manifolds, e.g. the augmented state `y = (x, p)` of parametric
//! problems (`ProductState::augmented(base, np)`).

use super::{StateManifold, VectorState};
use crate::linalg::{Argument, AssignOp, DMatrixViewMut, DVector};
use rand::RngCore;
use std::sync::Arc;

/// `M = A × B`: points `(a, b)` stacked, tangent vectors `(da, db)` stacked, and every
/// operation acting blockwise: `(a, b) ⊕ (da, db) = (a ⊕ da, b ⊕ db)`; Jacobians are
/// block-diagonal `diag(J_A, J_B)`.
#[derive(Debug, Clone)]
pub struct ProductState {
    a: Arc<dyn StateManifold>,
    b: Arc<dyn StateManifold>,
}

impl ProductState {
    /// `A × B`.
    pub fn new(a: Arc<dyn StateManifold>, b: Arc<dyn StateManifold>) -> Self {
        Self { a, b }
    }
    /// The augmented state `base × ℝ^np` of a problem with `np` static parameters.
    pub fn augmented(base: Arc<dyn StateManifold>, np: usize) -> Self {
        Self::new(base, Arc::new(VectorState::new(np)))
    }
    /// The first factor.
    pub fn first(&self) -> &Arc<dyn StateManifold> {
        &self.a
    }
    /// The second factor.
    pub fn second(&self) -> &Arc<dyn StateManifold> {
        &self.b
    }

    fn zero_off_diagonal(&self, j: &mut Option<DMatrixViewMut<'_, f64>>, op: AssignOp) {
        let (na, nb) = (self.a.ndx(), self.b.ndx());
        if let (Some(j), AssignOp::Set) = (j.as_mut(), op) {
            j.view_mut((0, na), (na, nb)).fill(0.0);
            j.view_mut((na, 0), (nb, na)).fill(0.0);
        }
    }
}

fn block<'b>(j: &'b mut Option<DMatrixViewMut<'_, f64>>, start: usize, n: usize) -> Option<DMatrixViewMut<'b, f64>> {
    j.as_mut().map(|j| j.view_mut((start, start), (n, n)))
}

impl StateManifold for ProductState {
    fn nx(&self) -> usize {
        self.a.nx() + self.b.nx()
    }
    fn ndx(&self) -> usize {
        self.a.ndx() + self.b.ndx()
    }
    fn zero(&self) -> DVector<f64> {
        let (za, zb) = (self.a.zero(), self.b.zero());
        DVector::from_iterator(self.nx(), za.iter().chain(zb.iter()).copied())
    }
    fn random(&self, rng: &mut dyn RngCore) -> DVector<f64> {
        let ra = self.a.random(rng);
        let rb = self.b.random(rng);
        DVector::from_iterator(self.nx(), ra.iter().chain(rb.iter()).copied())
    }
    fn integrate(&self, x: &[f64], dx: &[f64], out: &mut [f64]) {
        let (na, nda) = (self.a.nx(), self.a.ndx());
        let (oa, ob) = out.split_at_mut(na);
        self.a.integrate(&x[..na], &dx[..nda], oa);
        self.b.integrate(&x[na..], &dx[nda..], ob);
    }
    fn diff(&self, x0: &[f64], x1: &[f64], out: &mut [f64]) {
        let (na, nda) = (self.a.nx(), self.a.ndx());
        let (oa, ob) = out.split_at_mut(nda);
        self.a.diff(&x0[..na], &x1[..na], oa);
        self.b.diff(&x0[na..], &x1[na..], ob);
    }
    fn jdiff(
        &self,
        x0: &[f64],
        x1: &[f64],
        first: Option<DMatrixViewMut<'_, f64>>,
        second: Option<DMatrixViewMut<'_, f64>>,
        op: AssignOp,
    ) {
        let (na, nda, ndb) = (self.a.nx(), self.a.ndx(), self.b.ndx());
        let (mut first, mut second) = (first, second);
        self.zero_off_diagonal(&mut first, op);
        self.zero_off_diagonal(&mut second, op);
        self.a.jdiff(&x0[..na], &x1[..na], block(&mut first, 0, nda), block(&mut second, 0, nda), op);
        self.b.jdiff(&x0[na..], &x1[na..], block(&mut first, nda, ndb), block(&mut second, nda, ndb), op);
    }
    fn jintegrate(
        &self,
        x: &[f64],
        dx: &[f64],
        first: Option<DMatrixViewMut<'_, f64>>,
        second: Option<DMatrixViewMut<'_, f64>>,
        op: AssignOp,
    ) {
        let (na, nda, ndb) = (self.a.nx(), self.a.ndx(), self.b.ndx());
        let (mut first, mut second) = (first, second);
        self.zero_off_diagonal(&mut first, op);
        self.zero_off_diagonal(&mut second, op);
        self.a.jintegrate(&x[..na], &dx[..nda], block(&mut first, 0, nda), block(&mut second, 0, nda), op);
        self.b.jintegrate(&x[na..], &dx[nda..], block(&mut first, nda, ndb), block(&mut second, nda, ndb), op);
    }
    /// The first factor's leading block when the second factor is a vector space (`ℝⁿ`, or a
    /// leading block of size 0).
    fn diff_identity_but(&self) -> Option<usize> {
        let second_euclidean = self.b.is_vector_space() || self.b.diff_identity_but() == Some(0);
        let first = if self.a.is_vector_space() { Some(0) } else { self.a.diff_identity_but() };
        match first {
            Some(k) if k > 0 && second_euclidean => Some(k),
            _ => None,
        }
    }
    fn jdiff_leading_block(&self, x0: &[f64], x1: &[f64], block: DMatrixViewMut<'_, f64>) {
        let na = self.a.nx();
        self.a.jdiff_leading_block(&x0[..na], &x1[..na], block);
    }
    fn jintegrate_transport(&self, x: &[f64], dx: &[f64], mut j: DMatrixViewMut<'_, f64>, arg: Argument) {
        let (na, nda) = (self.a.nx(), self.a.ndx());
        let (ncols, ndb) = (j.ncols(), self.b.ndx());
        self.a.jintegrate_transport(&x[..na], &dx[..nda], j.view_mut((0, 0), (nda, ncols)), arg);
        self.b.jintegrate_transport(&x[na..], &dx[nda..], j.view_mut((nda, 0), (ndb, ncols)), arg);
    }
}
