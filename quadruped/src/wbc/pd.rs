//! Joint PD + feed-forward with saturation (the "hybrid" PD+ of the original TSID controller).
//!
//! From the QP's joint accelerations `a`: `q_des = q + v·dt` (the joint part of `integrate(q, v·dt)`),
//! `v_des = v + a·dt`, then per joint
//!
//! `τ = clamp(τ_ff + P(q_des − q) + D(v_des − v), −τ_max, τ_max)`,
//!
//! with `τ_max = 2.5 N·m`. The original ran TSID on its own integrated state and used `P = 3.0`,
//! `D = [1.0, 0.3, 0.3]` for (HAA, HFE, KFE) to tie the robot to it ([`JointPd::original`]). Our
//! QP runs on the measured state, so `q_des − q = v·dt` and `v_des − v = a·dt`: the PD terms are
//! `P·dt·v` (anti-damping) and `D·dt·a` (on the light legs a sizeable part of the inertial torque
//! added again: the swing overshot its apex by 27 % and the feet hit the ground early). The default
//! is therefore `P = D = 0`: the feed-forward torques, saturated (docs/closed-loop.md, "Swing
//! tracking").

use super::error::WbcError;

/// Gains and saturation of the joint PD.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointPd {
    /// Proportional gain `P` (N·m/rad). Default 0 (the original: 3.0).
    pub p: f64,
    /// Derivative gains `D` per leg joint (HAA, HFE, KFE) (N·m·s/rad). Default 0 (the original:
    /// [1.0, 0.3, 0.3]).
    pub d: [f64; 3],
    /// Symmetric saturation `τ_max` (N·m). Default 2.5.
    pub torque_limit: f64,
}

impl Default for JointPd {
    fn default() -> Self {
        Self { p: 0.0, d: [0.0; 3], torque_limit: 2.5 }
    }
}

impl JointPd {
    /// The original controller's gains: `P = 3.0`, `D = [1.0, 0.3, 0.3]`, `τ_max = 2.5 N·m`.
    pub fn original() -> Self {
        Self { p: 3.0, d: [1.0, 0.3, 0.3], torque_limit: 2.5 }
    }

    /// Checks finite, non-negative gains and a positive limit.
    pub fn validate(&self) -> Result<(), WbcError> {
        let gains_ok = std::iter::once(self.p).chain(self.d).all(|x| x.is_finite() && x >= 0.0);
        if !(gains_ok && self.torque_limit.is_finite() && self.torque_limit > 0.0) {
            return Err(WbcError::InvalidParameter(format!("bad joint PD {self:?}")));
        }
        Ok(())
    }

    /// `q_des = q + v·dt`, `v_des = v + a·dt` (joint parts, 12 each).
    pub fn desired(q: &[f64; 12], v: &[f64; 12], a: &[f64; 12], dt: f64) -> ([f64; 12], [f64; 12]) {
        let mut q_des = [0.0; 12];
        let mut v_des = [0.0; 12];
        for j in 0..12 {
            q_des[j] = q[j] + v[j] * dt;
            v_des[j] = v[j] + a[j] * dt;
        }
        (q_des, v_des)
    }

    /// `τ = clamp(τ_ff + P(q_des − q) + D(v_des − v))` into `out`; returns whether any joint saturated.
    /// Non-finite entries give a zero torque on that joint and count as saturated.
    pub fn torques(
        &self,
        tau_ff: &[f64; 12],
        q_des: &[f64; 12],
        v_des: &[f64; 12],
        q: &[f64; 12],
        v: &[f64; 12],
        out: &mut [f64; 12],
    ) -> bool {
        let lim = self.torque_limit;
        let mut saturated = false;
        for j in 0..12 {
            let t = tau_ff[j] + self.p * (q_des[j] - q[j]) + self.d[j % 3] * (v_des[j] - v[j]);
            if !t.is_finite() {
                out[j] = 0.0;
                saturated = true;
            } else {
                if t.abs() > lim {
                    saturated = true;
                }
                out[j] = t.clamp(-lim, lim);
            }
        }
        saturated
    }
}
