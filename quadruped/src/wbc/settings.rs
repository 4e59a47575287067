//! Gains, weights and limits of the whole-body controller (defaults: the original TSID controller,
//! see `paper-code-facts.md` §4).

use super::error::WbcError;
use super::pd::JointPd;
use super::qp::ForceLimits;
use crate::robot::solo12::{FOOT_RADIUS, Q0_JOINTS};

/// A PD task `a* = a_ref + K_p(x_ref − x) + K_d(ẋ_ref − ẋ)` entering the QP with weight `w`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TaskGains {
    /// Proportional gain `K_p` (1/s²).
    pub kp: f64,
    /// Derivative gain `K_d` (1/s).
    pub kd: f64,
    /// Weight `w` of `‖J v̇ + J̇v − a*‖²` (0 disables the task).
    pub weight: f64,
}

impl TaskGains {
    fn validate(&self, name: &str) -> Result<(), WbcError> {
        let ok = [self.kp, self.kd, self.weight].iter().all(|x| x.is_finite() && *x >= 0.0);
        if !ok {
            return Err(WbcError::InvalidParameter(format!("{name} gains must be finite and >= 0: {self:?}")));
        }
        Ok(())
    }
}

/// Settings of [`super::WholeBodyController`].
#[derive(Clone, Debug, PartialEq)]
pub struct WbcSettings {
    /// Control period `dt` (s) used for `q_des`, `v_des`. Default 0.001 (1 kHz).
    pub dt: f64,
    /// Swing-foot position tracking (original: K_p 100, K_d 20, w 1000).
    pub swing: TaskGains,
    /// Stance-foot PD about the anchor `p_td` (the sole point at the first stance tick, or
    /// [`super::WholeBodyController::set_anchor`]), `a* = −K_p(p − p_td) − K_d ṗ` (hard equality; the
    /// weight is unused). Default K_p 0, K_d 20. The original used K_p 100, but TSID ran on its own
    /// integrated state, where the feet follow the constraint exactly; on the measured state an anchor
    /// taken a few mm above the ground makes the equality fight the ground (measured in the built-in
    /// simulator: a 3 mm error lifts the base 3 cm in 1.5 s when the height is not tracked).
    pub contact: TaskGains,
    /// Base roll/pitch (original: K_p 100, K_d 20, w 100).
    pub base_orientation: TaskGains,
    /// Base height, used only when the input gives a height reference (same gains as the trunk task).
    pub base_height: TaskGains,
    /// Joint posture (original: K_p 10, K_d 2√10, w 1).
    pub posture: TaskGains,
    /// Posture reference (joint angles). Default [`Q0_JOINTS`].
    pub posture_ref: [f64; 12],
    /// Weight of `‖f − f_MPC‖²` per stance foot (original w_forceRef = 1000).
    pub force_weight: f64,
    /// Friction pyramid and normal-force bounds (μ 0.9, 1 N ≤ f_z ≤ 25 N).
    pub force_limits: ForceLimits,
    /// Regularisation `ε` of all QP variables. Default 1e-6.
    pub regularization: f64,
    /// Foot-sphere radius `r` (m): foot quantities refer to the sole point `p_foot − r ẑ` (the
    /// simulator's contact point). Default [`FOOT_RADIUS`]; 0 tracks the foot frame itself (TSID).
    pub foot_radius: f64,
    /// Joint PD + feed-forward with saturation.
    pub pd: JointPd,
}

impl Default for WbcSettings {
    fn default() -> Self {
        let trunk = TaskGains { kp: 100.0, kd: 20.0, weight: 100.0 };
        Self {
            dt: 1e-3,
            swing: TaskGains { kp: 100.0, kd: 20.0, weight: 1000.0 },
            contact: TaskGains { kp: 0.0, kd: 20.0, weight: 0.0 },
            base_orientation: trunk,
            base_height: trunk,
            posture: TaskGains { kp: 10.0, kd: 2.0 * 10f64.sqrt(), weight: 1.0 },
            posture_ref: Q0_JOINTS,
            force_weight: 1000.0,
            force_limits: ForceLimits::default(),
            regularization: 1e-6,
            foot_radius: FOOT_RADIUS,
            pd: JointPd::default(),
        }
    }
}

impl WbcSettings {
    /// Checks every field (finite, non-negative gains, `dt > 0`, `ε > 0`, force limits, PD).
    pub fn validate(&self) -> Result<(), WbcError> {
        if !(self.dt.is_finite() && self.dt > 0.0) {
            return Err(WbcError::InvalidParameter(format!("dt must be > 0, got {}", self.dt)));
        }
        self.swing.validate("swing")?;
        self.contact.validate("contact")?;
        self.base_orientation.validate("base orientation")?;
        self.base_height.validate("base height")?;
        self.posture.validate("posture")?;
        if self.posture_ref.iter().any(|x| !x.is_finite()) {
            return Err(WbcError::InvalidParameter("posture reference must be finite".into()));
        }
        if !(self.force_weight.is_finite() && self.force_weight >= 0.0) {
            return Err(WbcError::InvalidParameter("force weight must be finite and >= 0".into()));
        }
        if !(self.regularization.is_finite() && self.regularization > 0.0) {
            return Err(WbcError::InvalidParameter("regularization must be > 0".into()));
        }
        if !(self.foot_radius.is_finite() && self.foot_radius >= 0.0) {
            return Err(WbcError::InvalidParameter("foot radius must be finite and >= 0".into()));
        }
        self.force_limits.validate()?;
        self.pd.validate()
    }
}
