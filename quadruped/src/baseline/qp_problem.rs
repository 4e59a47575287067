//! Assembly of the sparse convex-MPC QP in clarabel's standard form.

use crate::centroidal::{CentroidalDynamics, CentroidalParams, ForceWeights, Integration, LeverArm, StepJacobians};
use clarabel::algebra::CscMatrix;
use clarabel::solver::SupportedConeT::{self, NonnegativeConeT, ZeroConeT};
use nalgebra::Vector3;
use ocp_core::DMatrix;

/// What the QP needs of one force node `k` (the same data the linear OCP's node `k` is built from).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct QpNode {
    /// Stance flags (FL, FR, HL, HR).
    pub contacts: [bool; 4],
    /// Reference state `x*_k` (its CoM is the lever-arm origin, its yaw orients `I_w`).
    pub x_ref: [f64; 12],
    /// Contact points `(c_x, c_y)` of the feet.
    pub footholds: [[f64; 2]; 4],
}

/// The affine map `x⁺ = A x + B u + g` of one node, taken from [`CentroidalDynamics`] with
/// [`LeverArm::Reference`] and [`Integration::Implicit`] (paper eq. 6): `A`, `B` are its Jacobians
/// (constant, the map being affine) and `g = f(0, 0)` (gravity, `Δt·g` on `v_z` and `Δt²·g` on `z`).
pub(crate) struct AffineStep {
    pub a: DMatrix<f64>,
    pub b: DMatrix<f64>,
    pub g: [f64; 12],
}

pub(crate) fn affine_step(params: &CentroidalParams, node: &QpNode, dt: f64) -> AffineStep {
    let c_ref = Vector3::new(node.x_ref[0], node.x_ref[1], node.x_ref[2]);
    let dynamics = CentroidalDynamics::new(
        params,
        node.x_ref[5],
        node.contacts,
        LeverArm::Reference,
        c_ref,
        Integration::Implicit,
    );
    let (zero_x, zero_u) = ([0.0; 12], [0.0; 12]);
    let mut a = DMatrix::zeros(12, 12);
    let mut b = DMatrix::zeros(12, 12);
    dynamics.jacobians(
        &zero_x,
        &node.footholds,
        dt,
        &zero_u,
        StepJacobians { fx: &mut a, fu: &mut b, fp: None, feet_col: None, dt_col: None },
    );
    let mut g = [0.0; 12];
    dynamics.step(&zero_x, &node.footholds, dt, &zero_u, &mut g);
    AffineStep { a, b, g }
}

/// `u_ref` of a node: `m·g/n_c` on the normal force of each stance foot when the weights ask for
/// relative forces (the linear OCP's [`crate::centroidal::ForceModel::u_ref`]), else 0.
pub(crate) fn force_reference(params: &CentroidalParams, weights: &ForceWeights, contacts: &[bool; 4]) -> [f64; 12] {
    let nc = contacts.iter().filter(|c| **c).count();
    let mut u_ref = [0.0; 12];
    if weights.relative_forces && nc > 0 {
        for i in 0..4 {
            if contacts[i] {
                u_ref[3 * i + 2] = params.mass * params.gravity / nc as f64;
            }
        }
    }
    u_ref
}

/// The QP `min ½zᵀPz + qᵀz  s.t.  Az + s = b, s ∈ {0}^{m_eq} × ℝ₊^{m_in}` over
/// `z = [x_1 … x_n, u_0 … u_{n−1}]` (12n + 12n).
pub(crate) struct SparseQp {
    pub nodes: usize,
    pub p: CscMatrix<f64>,
    pub q: Vec<f64>,
    pub a: CscMatrix<f64>,
    pub b: Vec<f64>,
    pub cones: Vec<SupportedConeT<f64>>,
    /// Constant dropped from the objective: `Σ_{k=1..n} ½‖w_s⊙x*_k‖² + Σ_k ½w_f²‖u_ref,k‖²` plus
    /// the (fixed) node-0 state cost `½‖w_s⊙(x̂ − x*_0)‖²`.
    pub constant: f64,
    /// Number of inequality rows.
    pub inequalities: usize,
}

impl SparseQp {
    /// Column of `x_k`, `k ≥ 1`.
    pub fn x_col(k: usize) -> usize {
        12 * (k - 1)
    }
    /// Column of `u_k`.
    pub fn u_col(&self, k: usize) -> usize {
        12 * self.nodes + 12 * k
    }

    /// Assembles the problem of `nodes` (node `k = 0 … n−1` and the reference `x*_n` of the terminal
    /// node) from the initial state `x0`.
    ///
    /// One function of about 130 lines on purpose: it writes the rows of the dynamics, the cone and
    /// the cost in the order of the paper's QP, and each block's offsets are read against the
    /// others'.
    pub fn build(
        params: &CentroidalParams,
        weights: &ForceWeights,
        dt: f64,
        x0: &[f64; 12],
        nodes: &[QpNode],
        x_ref_terminal: &[f64; 12],
    ) -> Self {
        let n = nodes.len();
        let nz = 24 * n;
        let mut qp = SparseQp {
            nodes: n,
            p: CscMatrix::zeros((nz, nz)),
            q: vec![0.0; nz],
            a: CscMatrix::zeros((0, nz)),
            b: Vec::new(),
            cones: Vec::new(),
            constant: 0.0,
            inequalities: 0,
        };
        let ws2: Vec<f64> = weights.state.iter().map(|w| w * w).collect();
        let wf2 = weights.force * weights.force;
        // objective (P diagonal, hence upper triangular as clarabel requires)
        let (mut pi, mut pv) = (Vec::with_capacity(nz), Vec::with_capacity(nz));
        for j in 0..12 {
            let e = x0[j] - nodes[0].x_ref[j];
            qp.constant += 0.5 * ws2[j] * e * e;
        }
        for k in 1..=n {
            let x_ref = if k == n { x_ref_terminal } else { &nodes[k].x_ref };
            for j in 0..12 {
                let c = Self::x_col(k) + j;
                pi.push(c);
                pv.push(ws2[j]);
                qp.q[c] = -ws2[j] * x_ref[j];
                qp.constant += 0.5 * ws2[j] * x_ref[j] * x_ref[j];
            }
        }
        for (k, node) in nodes.iter().enumerate() {
            let u_ref = force_reference(params, weights, &node.contacts);
            for j in 0..12 {
                let c = qp.u_col(k) + j;
                pi.push(c);
                pv.push(wf2);
                qp.q[c] = -wf2 * u_ref[j];
                qp.constant += 0.5 * wf2 * u_ref[j] * u_ref[j];
            }
        }
        qp.p = CscMatrix::new_from_triplets(nz, nz, pi.clone(), pi, pv);

        // constraints, rows in triplets
        let (mut ri, mut ci, mut vi) = (Vec::new(), Vec::new(), Vec::new());
        let mut row = 0usize;
        // dynamics: x_{k+1} − A_k x_k − B_k u_k = g_k (+ A_0 x̂ for k = 0)
        for (k, node) in nodes.iter().enumerate() {
            let step = affine_step(params, node, dt);
            for r in 0..12 {
                ri.push(row + r);
                ci.push(Self::x_col(k + 1) + r);
                vi.push(1.0);
                let mut rhs = step.g[r];
                for c in 0..12 {
                    let a = step.a[(r, c)];
                    if a != 0.0 {
                        if k == 0 {
                            rhs += a * x0[c];
                        } else {
                            ri.push(row + r);
                            ci.push(Self::x_col(k) + c);
                            vi.push(-a);
                        }
                    }
                    let b = step.b[(r, c)];
                    if b != 0.0 {
                        ri.push(row + r);
                        ci.push(qp.u_col(k) + c);
                        vi.push(-b);
                    }
                }
                qp.b.push(rhs);
            }
            row += 12;
        }
        // swing feet carry no force: u_k,i = 0
        for (k, node) in nodes.iter().enumerate() {
            for i in (0..4).filter(|&i| !node.contacts[i]) {
                for a in 0..3 {
                    ri.push(row);
                    ci.push(qp.u_col(k) + 3 * i + a);
                    vi.push(1.0);
                    qp.b.push(0.0);
                    row += 1;
                }
            }
        }
        let equalities = row;
        // stance feet: F f ≤ b (4 pyramid facets, min_fz ≤ f_z ≤ max_fz)
        let mu = params.mu;
        for (k, node) in nodes.iter().enumerate() {
            for i in (0..4).filter(|&i| node.contacts[i]) {
                let col = qp.u_col(k) + 3 * i;
                let mut facet = |coefs: [f64; 3], rhs: f64| {
                    for (a, v) in coefs.into_iter().enumerate() {
                        if v != 0.0 {
                            ri.push(row);
                            ci.push(col + a);
                            vi.push(v);
                        }
                    }
                    qp.b.push(rhs);
                    row += 1;
                };
                facet([1.0, 0.0, -mu], 0.0);
                facet([-1.0, 0.0, -mu], 0.0);
                facet([0.0, 1.0, -mu], 0.0);
                facet([0.0, -1.0, -mu], 0.0);
                facet([0.0, 0.0, -1.0], -params.min_fz);
                if let Some(max_fz) = params.max_fz {
                    facet([0.0, 0.0, 1.0], max_fz);
                }
            }
        }
        qp.inequalities = row - equalities;
        qp.a = CscMatrix::new_from_triplets(row, nz, ri, ci, vi);
        qp.cones = vec![ZeroConeT(equalities)];
        if qp.inequalities > 0 {
            qp.cones.push(NonnegativeConeT(qp.inequalities));
        }
        qp
    }
}
