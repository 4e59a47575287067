//! Preallocated workspace of the rigid-body algorithms (Pinocchio's `Data`).

use nalgebra::{DMatrix, DVector, Vector3};

use super::inertia::SpatialInertia;
use super::model::Model;
use super::motion::{Force, Motion};
use super::se3::Se3;

/// Results and scratch buffers of the algorithms; built once per model, so that no algorithm allocates.
///
/// Which fields are valid depends on the last algorithm called; each algorithm documents what it fills.
#[derive(Clone, Debug)]
pub struct Data {
    /// Parent → body transforms `λ(i)M_i(q)`.
    pub li_m_i: Vec<Se3>,
    /// World placements `oM_i` of the bodies.
    pub o_m_i: Vec<Se3>,
    /// World placements `oM_f` of the frames.
    pub o_m_f: Vec<Se3>,
    /// Body twists `v_i` in body frames.
    pub v: Vec<Motion>,
    /// Body spatial accelerations `a_i` in body frames (gravity included when written by RNEA).
    pub a: Vec<Motion>,
    /// Body forces `f_i` (RNEA backward pass), body frames.
    pub f: Vec<Force>,
    /// Composite inertias `I^c_i` of the subtrees, body frames (CRBA).
    pub ic: Vec<SpatialInertia>,
    /// Subtree masses.
    pub subtree_mass: Vec<f64>,
    /// Subtree centres of mass, world frame.
    pub subtree_com: Vec<Vector3<f64>>,
    /// Joint-space mass matrix `M(q)` (nv × nv, full symmetric), from CRBA.
    pub mass_matrix: DMatrix<f64>,
    /// Generalised forces from RNEA.
    pub tau: DVector<f64>,
    /// Nonlinear effects `h(q, v) = C(q, v)v + g(q)`.
    pub nle: DVector<f64>,
    /// Accelerations from forward dynamics.
    pub ddq: DVector<f64>,
    /// Cholesky factor scratch (nv × nv).
    pub chol: DMatrix<f64>,
    /// Centre of mass (world).
    pub com: Vector3<f64>,
}

impl Data {
    /// Allocates all buffers for `model`.
    pub fn new(model: &Model) -> Self {
        let nb = model.bodies.len();
        let nv = model.nv;
        Self {
            li_m_i: vec![Se3::identity(); nb],
            o_m_i: vec![Se3::identity(); nb],
            o_m_f: vec![Se3::identity(); model.frames.len()],
            v: vec![Motion::zero(); nb],
            a: vec![Motion::zero(); nb],
            f: vec![Force::zero(); nb],
            ic: vec![SpatialInertia::zero(); nb],
            subtree_mass: vec![0.0; nb],
            subtree_com: vec![Vector3::zeros(); nb],
            mass_matrix: DMatrix::zeros(nv, nv),
            tau: DVector::zeros(nv),
            nle: DVector::zeros(nv),
            ddq: DVector::zeros(nv),
            chol: DMatrix::zeros(nv, nv),
            com: Vector3::zeros(),
        }
    }
}
