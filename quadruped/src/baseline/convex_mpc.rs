//! The convex MPC of Di Carlo et al. (paper ref. \[13\]) as a sparse QP solved by clarabel.

use super::error::QpError;
use super::qp_problem::{QpNode, SparseQp};
use crate::centroidal::{CentroidalParams, ForceWeights};
use crate::mpc::{MpcInput, MpcSettings};
use clarabel::solver::{DefaultSettings, DefaultSolver, IPSolver, SolverStatus};
use serde::Serialize;
use std::time::Instant;

/// How clarabel terminated on a returned solution.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum QpStatus {
    /// Solved to the requested tolerances.
    Solved,
    /// Solved to clarabel's reduced tolerances (`AlmostSolved`).
    AlmostSolved,
}

/// Solution of [`ConvexMpcQp::solve`].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct QpSolution {
    /// Forces `u_k` of the force nodes `k = 0 … n−1` (FL, FR, HL, HR × xyz; swing feet exactly 0).
    pub force_plan: Vec<[f64; 12]>,
    /// Predicted states `x_0 = x̂, x_1 … x_n`.
    pub states: Vec<[f64; 12]>,
    /// Termination status.
    pub status: QpStatus,
    /// The OCP cost at the solution, constants included:
    /// `Σ_{k=0}^{n} ½‖w_s⊙(x_k − x*_k)‖² + Σ_{k=0}^{n−1} ½w_f²‖u_k − u_ref,k‖²`, i.e. the linear
    /// OCP's cost without its cone penalty (which vanishes on this feasible solution).
    pub cost: f64,
    /// Interior-point iterations.
    pub iterations: u32,
    /// Wall time of setup + solve (ms).
    pub solve_ms: f64,
}

/// The convex MPC QP of paper ref. \[13\] on exactly the linear OCP's data (paper §III):
///
/// ```text
/// min_{x_1…x_n, u_0…u_{n−1}}  Σ_{k=1}^{n} ½‖w_s⊙(x_k − x*_k)‖² + Σ_{k=0}^{n−1} ½w_f²‖u_k − u_ref,k‖²
/// s.t.  x_0 = x̂,   x_{k+1} = A_k x_k + B_k u_k + g_k                    (eq. 6, implicit Euler,
///                                                                        lever arm at p*_k, eq. 5)
///       stance foot i at node k:  |f_x| ≤ μ f_z,  |f_y| ≤ μ f_z,  min_fz ≤ f_z ≤ max_fz   (hard)
///       swing foot i at node k:   f_i = 0
/// ```
///
/// `A_k`, `B_k`, `g_k` are those of [`crate::centroidal::CentroidalDynamics`] with
/// [`crate::centroidal::LeverArm::Reference`] and [`crate::centroidal::Integration::Implicit`] at the
/// node's reference yaw, CoM and contact points; the weights `w_s` (√ of the OSQP MPC's `P`) and
/// `w_f` (`w_f² = 10⁻⁴`, OSQP's force weight) and `u_ref,k` (`m·g/n_c` on stance `f_z` with
/// relative forces) are those of [`ForceWeights`]. The linear DDP OCP replaces the hard rows by the
/// penalty `k·½‖(F f − b)⁺‖²` (eq. 7); everything else is identical, so where no row is active
/// both solve the same problem.
///
/// The QP is sparse (states and forces are variables, the dynamics are equality rows): with
/// `n = 16` it has 384 variables, 192 + 3·n_swing equalities and 6 inequality rows per stance foot.
#[derive(Debug, Clone, PartialEq)]
pub struct ConvexMpcQp {
    params: CentroidalParams,
    weights: ForceWeights,
    dt: f64,
    nodes: usize,
    tolerance: f64,
}

impl ConvexMpcQp {
    /// A QP over `nodes` force nodes of duration `dt`.
    ///
    /// # Errors
    /// [`QpError::InvalidInput`] for invalid parameters ([`CentroidalParams::validate`]), `nodes = 0`,
    /// a non-positive `dt` or negative/non-finite weights.
    pub fn new(params: CentroidalParams, weights: ForceWeights, dt: f64, nodes: usize) -> Result<Self, QpError> {
        params.validate().map_err(|e| QpError::InvalidInput(e.to_string()))?;
        if nodes == 0 {
            return Err(QpError::InvalidInput("the QP needs at least one node".into()));
        }
        if !(dt.is_finite() && dt > 0.0) {
            return Err(QpError::InvalidInput(format!("dt must be positive and finite, got {dt}")));
        }
        if weights.state.iter().chain([&weights.force]).any(|w| !(w.is_finite() && *w >= 0.0)) {
            return Err(QpError::InvalidInput("state and force weights must be finite and ≥ 0".into()));
        }
        Ok(Self { params, weights, dt, nodes, tolerance: 1e-10 })
    }

    /// The QP of an MPC's settings (parameters, weights, `dt`, nodes), e.g.
    /// `MpcSettings::new(OcpKind::Linear)` for the paper's baseline. The cone-penalty and shoulder
    /// weights are not used: the cone is hard here.
    ///
    /// # Errors
    /// As [`ConvexMpcQp::new`].
    pub fn from_settings(settings: &MpcSettings) -> Result<Self, QpError> {
        Self::new(settings.params.clone(), settings.weights.clone(), settings.dt, settings.nodes)
    }

    /// Sets clarabel's feasibility and duality-gap tolerances (absolute and relative; default 1e-10).
    ///
    /// # Errors
    /// [`QpError::InvalidInput`] unless `0 < tol < 1`.
    pub fn with_tolerance(mut self, tol: f64) -> Result<Self, QpError> {
        if !(tol > 0.0 && tol < 1.0) {
            return Err(QpError::InvalidInput(format!("the tolerance must be in (0, 1), got {tol}")));
        }
        self.tolerance = tol;
        Ok(self)
    }

    /// Number of force nodes `n`.
    pub fn nodes(&self) -> usize {
        self.nodes
    }
    /// Node duration `Δt`.
    pub fn dt(&self) -> f64 {
        self.dt
    }
    /// Robot parameters (`μ`, `min_fz`, `max_fz` define the hard cone).
    pub fn params(&self) -> &CentroidalParams {
        &self.params
    }
    /// Cost weights.
    pub fn weights(&self) -> &ForceWeights {
        &self.weights
    }

    /// Solves the QP on the MPC's input: node `k` has the gait's contacts at `k`, the reference
    /// `input.references[k]` and the contact points `input.footholds[k]`, `x̂ = input.state`
    /// (exactly as [`crate::mpc::Mpc::solve`] builds the linear OCP).
    ///
    /// # Errors
    /// [`QpError::InvalidInput`] for fewer than `n + 1` references or footholds or non-finite data;
    /// [`QpError::Setup`] if clarabel rejects the data; [`QpError::NotSolved`] if it terminates
    /// without a solution (e.g. infeasible bounds).
    pub fn solve(&self, input: &MpcInput) -> Result<QpSolution, QpError> {
        let n = self.nodes;
        if input.references.len() < n + 1 || input.footholds.len() < n + 1 {
            return Err(QpError::InvalidInput(format!(
                "the QP needs {} references and footholds, got {} and {}",
                n + 1,
                input.references.len(),
                input.footholds.len()
            )));
        }
        let finite = input.state.iter().all(|v| v.is_finite())
            && input.references[..=n].iter().flatten().all(|v| v.is_finite())
            && input.footholds[..=n].iter().flatten().flatten().all(|v| v.is_finite());
        if !finite {
            return Err(QpError::InvalidInput("state, references and footholds must be finite".into()));
        }
        let t0 = Instant::now();
        let nodes: Vec<QpNode> = (0..n)
            .map(|k| QpNode {
                contacts: input.gait.contacts(k),
                x_ref: input.references[k],
                footholds: input.footholds[k],
            })
            .collect();
        let qp = SparseQp::build(&self.params, &self.weights, self.dt, &input.state, &nodes, &input.references[n]);
        let tol = self.tolerance;
        let settings = DefaultSettings {
            verbose: false,
            tol_gap_abs: tol,
            tol_gap_rel: tol,
            tol_feas: tol,
            ..DefaultSettings::default()
        };
        let mut solver = DefaultSolver::new(&qp.p, &qp.q, &qp.a, &qp.b, &qp.cones, settings)
            .map_err(|e| QpError::Setup(e.to_string()))?;
        solver.solve();
        let sol = &solver.solution;
        let status = match sol.status {
            SolverStatus::Solved => QpStatus::Solved,
            SolverStatus::AlmostSolved => QpStatus::AlmostSolved,
            other => return Err(QpError::NotSolved { status: format!("{other:?}"), iterations: sol.iterations }),
        };
        let z = &sol.x;
        let mut states = Vec::with_capacity(n + 1);
        states.push(input.state);
        for k in 1..=n {
            let mut x = [0.0; 12];
            x.copy_from_slice(&z[SparseQp::x_col(k)..SparseQp::x_col(k) + 12]);
            states.push(x);
        }
        let force_plan = (0..n)
            .map(|k| {
                let mut u = [0.0; 12];
                u.copy_from_slice(&z[qp.u_col(k)..qp.u_col(k) + 12]);
                // the equality rows hold swing forces at 0 to the solver's tolerance; make it exact
                for i in (0..4).filter(|&i| !nodes[k].contacts[i]) {
                    u[3 * i..3 * i + 3].fill(0.0);
                }
                u
            })
            .collect();
        Ok(QpSolution {
            force_plan,
            states,
            status,
            cost: sol.obj_val + qp.constant,
            iterations: sol.iterations,
            solve_ms: t0.elapsed().as_secs_f64() * 1e3,
        })
    }
}
