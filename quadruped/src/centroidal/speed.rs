//! Flying-foot speed penalty of the Δt OCP (paper eqs. 11–12, facts §1.4), built on the velocity of
//! a quintic swing trajectory.

use nalgebra::{SMatrix, SVector};

/// Velocity coefficients of the rest-to-rest-at-touchdown quintic with `p(0) = 0`, `ṗ(0) = v₀`,
/// `p̈(0) = a₀`, `p(T) = Δ`, `ṗ(T) = p̈(T) = 0`, at `t = αT`:
/// `T·ṗ(αT) = T v₀ b₀(α) + T² a₀ b₁(α) + Δ b₂(α)` with
/// `b₀ = 1 − 18α² + 32α³ − 15α⁴`, `b₁ = α − 4.5α² + 6α³ − 2.5α⁴`, `b₂ = 30α² − 60α³ + 30α⁴`.
pub fn quintic_velocity_coefficients(alpha: f64) -> [f64; 3] {
    let (a2, a3, a4) = (alpha * alpha, alpha.powi(3), alpha.powi(4));
    [1.0 - 18.0 * a2 + 32.0 * a3 - 15.0 * a4, alpha - 4.5 * a2 + 6.0 * a3 - 2.5 * a4, 30.0 * a2 - 60.0 * a3 + 30.0 * a4]
}

/// The sample points of the original code, `α ∈ {0, ½, 1}`.
pub const SPEED_ALPHAS: [f64; 3] = [0.0, 0.5, 1.0];

/// Penalty on one flying foot whose swing lasts `T = N·Δt`:
///
/// `ℓ = w·½ Σ_α [‖T·V(α)‖² − T²·v_lim²]⁺`, `T·V(α) = T v₀ b₀ + T² a₀ b₁ + Δ b₂`,
///
/// (the original code's linear hinge on the squared speed; the paper's eq. 12 writes the same
/// hinge with `ΔT·V_lim²`, a typo for `ΔT²·V_lim²`), where the travel is `Δ = c + δ − c₀`: the
/// held foothold `c` plus the step `δ` minus the foot's current position `c₀` (`c₀ = c` for a
/// step that has not started, which leaves `Δ = δ`).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct FootSpeedPenalty {
    /// Weight `w`.
    pub weight: f64,
    /// Speed limit (m/s).
    pub v_lim: f64,
    /// Number of nodes `N` of the swing phase.
    pub nodes: f64,
    /// Current foot velocity `v₀` (xy); zero for a step that has not started.
    pub v0: [f64; 2],
    /// Current foot acceleration `a₀` (xy).
    pub a0: [f64; 2],
    /// Current foot position `c₀`; `None` for a step that has not started (`Δ = δ`).
    pub origin: Option<[f64; 2]>,
}

/// Value, gradient and Hessian over `z = (Δt, c_x, c_y, δ_x, δ_y)`.
pub type SpeedEval = (f64, SVector<f64, 5>, SMatrix<f64, 5, 5>);

impl FootSpeedPenalty {
    /// Evaluates at `Δt`, held foothold `c` and step `δ`.
    pub fn eval(&self, dt: f64, c: [f64; 2], delta: [f64; 2]) -> SpeedEval {
        let n = self.nodes;
        let t = n * dt;
        let (mut v, mut g, mut h) = (0.0, SVector::<f64, 5>::zeros(), SMatrix::<f64, 5, 5>::zeros());
        for alpha in SPEED_ALPHAS {
            let [b0, b1, b2] = quintic_velocity_coefficients(alpha);
            let mut s = -t * t * self.v_lim * self.v_lim;
            let mut ds = SVector::<f64, 5>::zeros();
            let mut dds = SMatrix::<f64, 5, 5>::zeros();
            ds[0] = -2.0 * t * n * self.v_lim * self.v_lim;
            dds[(0, 0)] = -2.0 * n * n * self.v_lim * self.v_lim;
            for k in 0..2 {
                let travel = match self.origin {
                    Some(o) => c[k] + delta[k] - o[k],
                    None => delta[k],
                };
                let tv = t * self.v0[k] * b0 + t * t * self.a0[k] * b1 + travel * b2;
                // ∂(T·V)/∂z: Δt, then c_k (only with an origin), δ_k
                let mut dtv = SVector::<f64, 5>::zeros();
                dtv[0] = n * self.v0[k] * b0 + 2.0 * t * n * self.a0[k] * b1;
                if self.origin.is_some() {
                    dtv[1 + k] = b2;
                }
                dtv[3 + k] = b2;
                let d2tv_dt2 = 2.0 * n * n * self.a0[k] * b1;
                s += tv * tv;
                ds += 2.0 * tv * dtv;
                dds += 2.0 * dtv * dtv.transpose();
                dds[(0, 0)] += 2.0 * tv * d2tv_dt2;
            }
            if s > 0.0 {
                v += 0.5 * self.weight * s;
                g += 0.5 * self.weight * ds;
                h += 0.5 * self.weight * dds;
            }
        }
        (v, g, h)
    }
}
