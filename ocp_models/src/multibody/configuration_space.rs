//! The configuration space of a multibody system as a manifold of `q` (Pinocchio's
//! `integrate`, `difference`, `dIntegrate`, `dDifference`).
//!
//! `nx = nq`, `ndx = nv`. With a floating base (Pinocchio's free-flyer Lie group, SE(3)), `M(q)`
//! the base placement and `ξ = dq[0..6]` a body twist:
//! - `q ⊕ dq`: `M ← M·exp(ξ)`, joints `q_j + dq_j`;
//! - `q1 ⊖ q0`: base `log6(M0⁻¹ M1)`, joints `q1_j − q0_j`;
//! - `∂(q ⊕ dq)/∂q = Ad(exp(ξ))⁻¹ = Ad(exp(−ξ))`, `∂(q ⊕ dq)/∂dq = Jexp6(ξ)` on the base block;
//! - `∂(q1 ⊖ q0)/∂q1 = Jlog6(M)`, `∂(q1 ⊖ q0)/∂q0 = −Jlog6(M)·Ad(M⁻¹)`, `M = M0⁻¹ M1`;
//!
//! and identities (±I) on the joint block. A fixed-base model's configuration space is ℝⁿ.
//! Quaternions are normalised on reading; a zero or non-finite one gives non-finite results.

use std::sync::Arc;

use nalgebra::{Matrix6, Quaternion, UnitQuaternion, Vector3};
use ocp_core::linalg::{Argument, AssignOp, DMatrixViewMut, DVector};
use ocp_core::StateManifold;
use rand::{Rng, RngCore};

use super::configuration::{neutral, write_base};
use super::model::Model;
use super::motion::Motion;
use super::se3::{exp3, Se3};
use super::se3_tangent::{adjoint, jexp6, jlog6, log6};

/// The configuration `q` of a [`Model`], with Pinocchio's Lie-group operations on a floating base.
#[derive(Clone, Debug)]
pub struct ConfigurationSpace {
    model: Arc<Model>,
}

impl ConfigurationSpace {
    /// The configuration space of `model`.
    pub fn new(model: Arc<Model>) -> Self {
        Self { model }
    }
    /// The model.
    pub fn model(&self) -> &Arc<Model> {
        &self.model
    }
    fn floating(&self) -> bool {
        self.model.has_floating_base()
    }
}

/// Base placement from `q[0..7]`, quaternion normalised without checks (see the module docs).
fn base(q: &[f64]) -> Se3 {
    let quat = UnitQuaternion::new_unchecked(Quaternion::new(q[6], q[3], q[4], q[5]).normalize());
    Se3::from_quaternion(&quat, Vector3::new(q[0], q[1], q[2]))
}

fn twist(dq: &[f64]) -> Motion {
    Motion::new(Vector3::new(dq[0], dq[1], dq[2]), Vector3::new(dq[3], dq[4], dq[5]))
}

/// `J op= diag(B, s·I)`: the base block `B` (6 × 6, when there is a floating base) and the joint
/// block `s·I`; `Set` zeroes the rest.
fn write_jacobian(j: &mut DMatrixViewMut<'_, f64>, b: Option<&Matrix6<f64>>, s: f64, nv: usize, op: AssignOp) {
    let sign = match op {
        AssignOp::Set => {
            j.fill(0.0);
            1.0
        }
        AssignOp::Add => 1.0,
        AssignOp::Sub => -1.0,
    };
    let first_joint = if b.is_some() { 6 } else { 0 };
    for i in first_joint..nv {
        j[(i, i)] += sign * s;
    }
    if let Some(b) = b {
        for c in 0..6 {
            for r in 0..6 {
                j[(r, c)] += sign * b[(r, c)];
            }
        }
    }
}

impl StateManifold for ConfigurationSpace {
    fn nx(&self) -> usize {
        self.model.nq
    }
    fn ndx(&self) -> usize {
        self.model.nv
    }
    fn is_vector_space(&self) -> bool {
        !self.floating()
    }
    /// The free-flyer's 6 × 6 block (joints are Euclidean).
    fn diff_identity_but(&self) -> Option<usize> {
        Some(if self.floating() { 6 } else { 0 })
    }
    /// `Jlog6(M0⁻¹ M1)`, the free-flyer's block of `∂(x1 ⊖ x0)/∂x1`.
    fn jdiff_leading_block(&self, x0: &[f64], x1: &[f64], mut block: DMatrixViewMut<'_, f64>) {
        if self.floating() {
            block.copy_from(&jlog6(&base(x0).inv_compose(&base(x1))));
        }
    }
    /// The neutral configuration.
    fn zero(&self) -> DVector<f64> {
        DVector::from_vec(neutral(&self.model))
    }
    /// Base position uniform in [−1, 1]³ and a random orientation; joints uniform within their
    /// position limits (in [−π, π] where unbounded).
    fn random(&self, rng: &mut dyn RngCore) -> DVector<f64> {
        let m = &*self.model;
        let mut x = self.zero();
        if self.floating() {
            let mut uniform =
                || Vector3::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0));
            let p = uniform();
            let w = uniform() * (std::f64::consts::PI / 3f64.sqrt());
            write_base(&Se3::new(exp3(&w), p), x.as_mut_slice());
        }
        for b in &m.bodies[1..] {
            let (lo, hi) = (b.limits.lower.max(-std::f64::consts::PI), b.limits.upper.min(std::f64::consts::PI));
            x[b.idx_q] = if lo < hi { rng.random_range(lo..hi) } else { lo };
        }
        x
    }
    fn integrate(&self, x: &[f64], dx: &[f64], out: &mut [f64]) {
        let (r, rv) = (self.model.root_nq(), self.model.root_nv());
        if self.floating() {
            let m1 = base(x).compose(&Se3::exp(&twist(dx)));
            write_base(&m1, out);
        }
        for k in r..self.model.nq {
            out[k] = x[k] + dx[k - r + rv];
        }
    }
    fn diff(&self, x0: &[f64], x1: &[f64], out: &mut [f64]) {
        let (r, rv) = (self.model.root_nq(), self.model.root_nv());
        if self.floating() {
            let xi = log6(&base(x0).inv_compose(&base(x1)));
            out[..3].copy_from_slice(xi.linear.as_slice());
            out[3..6].copy_from_slice(xi.angular.as_slice());
        }
        for k in r..self.model.nq {
            out[k - r + rv] = x1[k] - x0[k];
        }
    }
    fn jdiff(
        &self,
        x0: &[f64],
        x1: &[f64],
        first: Option<DMatrixViewMut<'_, f64>>,
        second: Option<DMatrixViewMut<'_, f64>>,
        op: AssignOp,
    ) {
        let nv = self.model.nv;
        let m = self.floating().then(|| base(x0).inv_compose(&base(x1)));
        let jlog = m.as_ref().map(jlog6);
        if let Some(mut j) = first {
            let b = m.as_ref().zip(jlog.as_ref()).map(|(m, jl)| -(jl * adjoint(&m.inverse())));
            write_jacobian(&mut j, b.as_ref(), -1.0, nv, op);
        }
        if let Some(mut j) = second {
            write_jacobian(&mut j, jlog.as_ref(), 1.0, nv, op);
        }
    }
    fn jintegrate(
        &self,
        _x: &[f64],
        dx: &[f64],
        first: Option<DMatrixViewMut<'_, f64>>,
        second: Option<DMatrixViewMut<'_, f64>>,
        op: AssignOp,
    ) {
        let nv = self.model.nv;
        let xi = self.floating().then(|| twist(dx));
        if let Some(mut j) = first {
            let b = xi.as_ref().map(|xi| adjoint(&Se3::exp(&Motion::new(-xi.linear, -xi.angular))));
            write_jacobian(&mut j, b.as_ref(), 1.0, nv, op);
        }
        if let Some(mut j) = second {
            let b = xi.as_ref().map(jexp6);
            write_jacobian(&mut j, b.as_ref(), 1.0, nv, op);
        }
    }
    fn jintegrate_transport(&self, _x: &[f64], dx: &[f64], mut j: DMatrixViewMut<'_, f64>, arg: Argument) {
        if !self.floating() {
            return;
        }
        let xi = twist(dx);
        let b = match arg {
            Argument::First => adjoint(&Se3::exp(&Motion::new(-xi.linear, -xi.angular))),
            Argument::Second => jexp6(&xi),
        };
        for c in 0..j.ncols() {
            let col = nalgebra::Vector6::from_fn(|r, _| j[(r, c)]);
            let moved = b * col;
            for r in 0..6 {
                j[(r, c)] = moved[r];
            }
        }
    }
}
