//! Preallocated workspace of the rigid-body algorithms (Pinocchio's `Data`).

use nalgebra::{DMatrix, DVector, Matrix6, Vector3, Vector6};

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

    // World-frame quantities of ABA, M⁻¹ and the derivatives (Pinocchio's `oMi`-based fields).
    /// World motion-subspace columns `oS_k = oX_i S_i e_k`, one per velocity coordinate (the columns
    /// of the world Jacobian, at the world origin).
    pub o_s: Vec<Motion>,
    /// Body twists in world coordinates `ov_i = oX_i v_i`.
    pub ov: Vec<Motion>,
    /// Body spatial accelerations in world coordinates `oa_i = oX_i a_i` (gravity included as
    /// `−(g, 0)` when written by the dynamics derivatives).
    pub oa: Vec<Motion>,
    /// Per velocity coordinate `k` of body `i` with parent `λ`: `∂ov_i/∂q_k` minus its rigid part,
    /// `ov_λ × oS_k` (Pinocchio's `dVdq`).
    pub dv_dq_cols: Vec<Motion>,
    /// Per velocity coordinate: `oa_λ × oS_k + ov_λ × (ov_λ × oS_k)` (Pinocchio's `dAdq`).
    pub da_dq_cols: Vec<Motion>,
    /// Per velocity coordinate: `ov_λ × oS_k + ov_i × oS_k` (Pinocchio's `dAdv`).
    pub da_dv_cols: Vec<Motion>,
    /// World composite inertias `oY^c_i = Σ_{j ⪰ i} oX*_j I_j ʲX_o` of the subtrees (6×6), from CRBA
    /// and the RNEA derivatives.
    pub o_ycrb: Vec<Matrix6<f64>>,
    /// Their variations `Σ_subtree crf(ov)·Y − Y·crm(ov) + force_cross(Y·ov)`.
    pub do_ycrb: Vec<Matrix6<f64>>,
    /// World subtree forces `oF_i = Σ_{j ⪰ i} of_j` (dynamics derivatives).
    pub o_f: Vec<Force>,
    /// `∂τ/∂q` (nv × nv, tangent space), from the RNEA derivatives.
    pub dtau_dq: DMatrix<f64>,
    /// `∂τ/∂v` (nv × nv), from the RNEA derivatives.
    pub dtau_dv: DMatrix<f64>,
    /// `∂v̇/∂q` (nv × nv, tangent space), from the ABA derivatives.
    pub ddq_dq: DMatrix<f64>,
    /// `∂v̇/∂v` (nv × nv), from the ABA derivatives.
    pub ddq_dv: DMatrix<f64>,
    /// `M(q)⁻¹` (nv × nv), from [`super::minverse`] (and the ABA derivatives, where it is `∂v̇/∂τ`).
    pub minv: DMatrix<f64>,
    /// Articulated inertias `I^A_i` of ABA, world frame.
    pub aba_ia: Vec<Matrix6<f64>>,
    /// Articulated bias forces `p^A_i` of ABA, world frame.
    pub aba_pa: Vec<Force>,
    /// Velocity-product accelerations `c_i = ov_i × oS_i q̇_i` of ABA, world frame.
    pub aba_c: Vec<Motion>,
    /// `U_i = I^A_i oS_i` of the one-DoF joints (ABA).
    pub aba_u: Vec<Vector6<f64>>,
    /// `D_i⁻¹ = (oS_iᵀ U_i)⁻¹` of the one-DoF joints (ABA).
    pub aba_dinv: Vec<f64>,
    /// `u_i = τ_i − oS_iᵀ p^A_i` of the one-DoF joints (ABA).
    pub aba_uu: Vec<f64>,
    /// M⁻¹ workspace: nv spatial vectors per body (body after body).
    pub minv_work: Vec<Vector6<f64>>,
    /// Velocity coordinates of each body's subtree (itself included), body after body; those of
    /// body `i` are `subtree_v[subtree_v_start[i]..subtree_v_start[i + 1]]`.
    pub subtree_v: Vec<usize>,
    /// Offsets into [`Data::subtree_v`] (nb + 1 entries).
    pub subtree_v_start: Vec<usize>,
    /// Velocity coordinates of each body's strict ancestors, body after body (offsets in
    /// [`Data::ancestor_v_start`]).
    pub ancestor_v: Vec<usize>,
    /// Offsets into [`Data::ancestor_v`] (nb + 1 entries).
    pub ancestor_v_start: Vec<usize>,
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
            subtree_mass: vec![0.0; nb],
            subtree_com: vec![Vector3::zeros(); nb],
            mass_matrix: DMatrix::zeros(nv, nv),
            tau: DVector::zeros(nv),
            nle: DVector::zeros(nv),
            ddq: DVector::zeros(nv),
            chol: DMatrix::zeros(nv, nv),
            com: Vector3::zeros(),
            o_s: vec![Motion::zero(); nv],
            ov: vec![Motion::zero(); nb],
            oa: vec![Motion::zero(); nb],
            dv_dq_cols: vec![Motion::zero(); nv],
            da_dq_cols: vec![Motion::zero(); nv],
            da_dv_cols: vec![Motion::zero(); nv],
            o_ycrb: vec![Matrix6::zeros(); nb],
            do_ycrb: vec![Matrix6::zeros(); nb],
            o_f: vec![Force::zero(); nb],
            dtau_dq: DMatrix::zeros(nv, nv),
            dtau_dv: DMatrix::zeros(nv, nv),
            ddq_dq: DMatrix::zeros(nv, nv),
            ddq_dv: DMatrix::zeros(nv, nv),
            minv: DMatrix::zeros(nv, nv),
            aba_ia: vec![Matrix6::zeros(); nb],
            aba_pa: vec![Force::zero(); nb],
            aba_c: vec![Motion::zero(); nb],
            aba_u: vec![Vector6::zeros(); nb],
            aba_dinv: vec![0.0; nb],
            aba_uu: vec![0.0; nb],
            minv_work: vec![Vector6::zeros(); nv * nb],
            subtree_v: Vec::new(),
            subtree_v_start: Vec::with_capacity(nb + 1),
            ancestor_v: Vec::new(),
            ancestor_v_start: Vec::with_capacity(nb + 1),
        }
        .with_topology(model)
    }

    fn with_topology(mut self, model: &Model) -> Self {
        self.subtree_v_start.push(0);
        self.ancestor_v_start.push(0);
        for i in 0..model.bodies.len() {
            for (j, body) in model.bodies.iter().enumerate() {
                let dofs = body.idx_v..body.idx_v + body.joint.nv();
                if model.is_ancestor(i, j) {
                    self.subtree_v.extend(dofs);
                } else if model.is_ancestor(j, i) {
                    self.ancestor_v.extend(dofs);
                }
            }
            self.subtree_v_start.push(self.subtree_v.len());
            self.ancestor_v_start.push(self.ancestor_v.len());
        }
        self
    }

    /// Velocity coordinates of the subtree rooted at body `i` (its own included).
    #[inline]
    pub fn subtree_coordinates(&self, i: usize) -> &[usize] {
        &self.subtree_v[self.subtree_v_start[i]..self.subtree_v_start[i + 1]]
    }

    /// Velocity coordinates of the strict ancestors of body `i`.
    #[inline]
    pub fn ancestor_coordinates(&self, i: usize) -> &[usize] {
        &self.ancestor_v[self.ancestor_v_start[i]..self.ancestor_v_start[i + 1]]
    }
}
