//! The paper's §IX-A check: convex-MPC QP (hard cone) against the linear DDP OCP (cone penalty).

use super::convex_mpc::{ConvexMpcQp, QpSolution, QpStatus};
use super::error::QpError;
use crate::centroidal::FrictionCone;
use crate::mpc::Scenario;
use crate::mpc::{Mpc, MpcOutput, MpcSettings, OcpKind};
use nalgebra::Vector3;
use ocp_solvers::SolveStatus;
use serde::Serialize;

/// Iteration cap of the DDP in [`compare_with_ddp`]; the solver stops earlier when converged
/// (`|d1 + ½d2| < 1e-9` on a feasible iterate), and [`QpComparison::ddp_iters`] reports the count.
pub const DDP_MAX_ITERATIONS: usize = 100;

/// Result of one comparison. Serialises (serde) to exactly
/// `{"vx", "nodes", "rmse_n", "max_abs_n", "ddp_iters"}`; the other fields are diagnostics.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct QpComparison {
    /// Commanded forward velocity (m/s).
    pub vx: f64,
    /// Force nodes of the horizon.
    pub nodes: usize,
    /// `√(mean (f_QP − f_DDP)²)` over every component (x, y, z) of every stance foot of every
    /// force node `k = 0 … n−1` (N).
    pub rmse_n: f64,
    /// `max |f_QP − f_DDP|` over the same components (N).
    pub max_abs_n: f64,
    /// DDP iterations run (the iterations needed to converge when [`Self::ddp_converged`]).
    pub ddp_iters: usize,
    /// Whether the DDP met its stopping test within [`DDP_MAX_ITERATIONS`].
    #[serde(skip)]
    pub ddp_converged: bool,
    /// Largest cone-row violation `max (F f − b)` of the DDP forces on stance feet (N; ≤ 0 inside):
    /// the penalty's margin.
    #[serde(skip)]
    pub ddp_cone_violation_n: f64,
    /// Number of hard rows active (within 1e-6 N) at the QP solution.
    #[serde(skip)]
    pub qp_active_rows: usize,
    /// clarabel's status.
    #[serde(skip)]
    pub qp_status: QpStatus,
    /// The two force plans, `(QP, DDP)`, for inspection.
    #[serde(skip)]
    pub plans: (Vec<[f64; 12]>, Vec<[f64; 12]>),
}

/// `(RMSE, max-abs)` of the difference of two force plans over the stance-foot components
/// (`contacts[k][i]`); `(0, 0)` when no foot is in stance.
pub fn force_difference(a: &[[f64; 12]], b: &[[f64; 12]], contacts: &[[bool; 4]]) -> (f64, f64) {
    let (mut sum, mut max, mut count) = (0.0, 0.0f64, 0usize);
    for ((fa, fb), c) in a.iter().zip(b).zip(contacts) {
        for i in (0..4).filter(|&i| c[i]) {
            for j in 3 * i..3 * i + 3 {
                let d = fa[j] - fb[j];
                sum += d * d;
                max = max.max(d.abs());
                count += 1;
            }
        }
    }
    if count == 0 {
        (0.0, 0.0)
    } else {
        ((sum / count as f64).sqrt(), max)
    }
}

/// The paper's §IX-A comparison at forward command `vx` (m/s): scenario
/// [`Scenario::table_one`] (trot `T = 0.32 s`, 16 nodes of `Δt = 0.02 s`, robot at the
/// reference height moving at `vx`, feet under the shoulders, swing feet landing on the heuristic
/// footholds), solved once by the linear DDP MPC (`Mpc` with `MpcSettings::new(OcpKind::Linear)`,
/// cone penalty `k = 1`, cold start, run to convergence, at most [`DDP_MAX_ITERATIONS`]) and once by
/// [`ConvexMpcQp`] (same horizon, `A_k, B_k, g_k`, weights and `u_ref`, hard 4-facet cone with
/// `μ = 0.9`, `0.2 ≤ f_z ≤ 25 N`). Returns the force RMSE and max-abs difference over the stance
/// components of the whole horizon ([`force_difference`]); the paper reports 0.3 N against OSQP.
///
/// Measured (`vx = 0.3`): RMSE ≈ 2·10⁻⁶ N, max ≈ 8·10⁻⁶ N, the DDP converging in 1 iteration
/// (the paper's 3 give the same forces). At this speed no cone row is active (the DDP forces are
/// 7.3 N inside the nearest row), so both solve the same equality-constrained QP; the residual is
/// the DDP's `Quu` regularisation (`10⁻⁹` against `w_f² = 10⁻⁴`), clarabel being converged to
/// `10⁻¹⁰` N. Where rows are active the penalty (`k = 1`, 10⁴ × the force weight) leaves
/// violations of ~10⁻³ N only. The paper's 0.3 N is therefore most likely the OSQP solver's
/// accuracy (ADMM, default `eps = 10⁻³`), not a difference of formulation.
///
/// # Errors
/// [`QpError::Reference`] for a non-finite `vx`; [`QpError::Ddp`] / [`QpError::NotSolved`] if
/// either solver fails.
pub fn compare_with_ddp(vx: f64) -> Result<QpComparison, QpError> {
    let mut settings = MpcSettings::new(OcpKind::Linear);
    settings.iterations = DDP_MAX_ITERATIONS;
    compare_on(&Scenario::table_one(vx)?, &settings)
}

/// [`compare_with_ddp`] on any scenario and linear-OCP settings (`settings.iterations` is the DDP's
/// iteration cap; the QP takes the parameters, weights, `dt` and nodes of `settings`).
///
/// # Errors
/// [`QpError::InvalidInput`] unless `settings.kind` is [`OcpKind::Linear`] (the only OCP the QP
/// reproduces) and the scenario has `settings.nodes + 1` references; as [`compare_with_ddp`]
/// otherwise.
pub fn compare_on(scenario: &Scenario, settings: &MpcSettings) -> Result<QpComparison, QpError> {
    if settings.kind != OcpKind::Linear {
        return Err(QpError::InvalidInput("the QP baseline reproduces the linear OCP only".into()));
    }
    let input = scenario.input();
    let qp = ConvexMpcQp::from_settings(settings)?;
    let sol: QpSolution = qp.solve(&input)?;
    let mut mpc = Mpc::new(settings.clone())?;
    let ddp: MpcOutput = mpc.solve(&input)?;
    let n = settings.nodes;
    let contacts: Vec<[bool; 4]> = (0..n).map(|k| scenario.gait.contacts(k)).collect();
    let (rmse_n, max_abs_n) = force_difference(&sol.force_plan, &ddp.force_plan, &contacts);
    let p = &settings.params;
    let cone = FrictionCone { mu: p.mu, min_fz: p.min_fz, max_fz: p.max_fz, weight: 1.0 };
    let (mut ddp_violation, mut active) = (f64::MIN, 0usize);
    for k in 0..n {
        for i in (0..4).filter(|&i| contacts[k][i]) {
            let f = |u: &[f64; 12]| Vector3::new(u[3 * i], u[3 * i + 1], u[3 * i + 2]);
            ddp_violation = ddp_violation.max(cone.violation(&f(&ddp.force_plan[k])));
            active += active_rows(&cone, &f(&sol.force_plan[k]), 1e-6);
        }
    }
    Ok(QpComparison {
        vx: scenario.command.vx,
        nodes: n,
        rmse_n,
        max_abs_n,
        ddp_iters: ddp.iterations,
        ddp_converged: ddp.status == SolveStatus::Converged,
        ddp_cone_violation_n: ddp_violation,
        qp_active_rows: active,
        qp_status: sol.status,
        plans: (sol.force_plan, ddp.force_plan),
    })
}

fn active_rows(cone: &FrictionCone, f: &Vector3<f64>, tol: f64) -> usize {
    let mu = cone.mu;
    let mut rows = vec![f[0] - mu * f[2], -f[0] - mu * f[2], f[1] - mu * f[2], -f[1] - mu * f[2], cone.min_fz - f[2]];
    if let Some(m) = cone.max_fz {
        rows.push(f[2] - m);
    }
    rows.into_iter().filter(|r| *r > -tol).count()
}
