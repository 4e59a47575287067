//! Solver settings (Crocoddyl's defaults unless stated).

/// Thresholds and schedules of the DDP family. Defaults follow Crocoddyl 3.2.1, except
/// `th_stop` of the box variants (kept at 1e-9 here, see [`crate::DdpSolver`]).
#[derive(Debug, Clone, PartialEq)]
pub struct SolverOptions {
    /// Converged when feasible and `|d1 + ½·d2| < th_stop`.
    pub th_stop: f64,
    /// Accept a descent step when `ΔV > th_acceptstep·ΔV_exp`.
    pub th_acceptstep: f64,
    /// FDDP: while infeasible, accept an ascent step when `ΔV > th_acceptnegstep·ΔV_exp`.
    pub th_acceptnegstep: f64,
    /// Accept any step when the gradient term `d1` is below this.
    pub th_grad: f64,
    /// Gaps below this (∞-norm) count as closed.
    pub th_gaptol: f64,
    /// Decrease the regularisation after a step longer than this.
    pub th_stepdec: f64,
    /// Increase the regularisation after a step shorter than or equal to this.
    pub th_stepinc: f64,
    /// Smallest regularisation.
    pub reg_min: f64,
    /// Largest regularisation (reaching it stops the solve).
    pub reg_max: f64,
    /// Increase factor.
    pub reg_incfactor: f64,
    /// Decrease factor.
    pub reg_decfactor: f64,
    /// Line-search step lengths, decreasing in (0, 1].
    pub alphas: Vec<f64>,
    /// Box QP: maximum projected-Newton iterations per node.
    pub boxqp_max_iter: usize,
    /// Box QP: free-gradient tolerance.
    pub boxqp_th_grad: f64,
}

impl Default for SolverOptions {
    fn default() -> Self {
        Self {
            th_stop: 1e-9,
            th_acceptstep: 0.1,
            th_acceptnegstep: 2.0,
            th_grad: 1e-12,
            th_gaptol: 1e-16,
            th_stepdec: 0.5,
            th_stepinc: 0.01,
            reg_min: 1e-9,
            reg_max: 1e9,
            reg_incfactor: 10.0,
            reg_decfactor: 10.0,
            alphas: (0..10).map(|i| 0.5f64.powi(i)).collect(),
            boxqp_max_iter: 100,
            boxqp_th_grad: 1e-12,
        }
    }
}
