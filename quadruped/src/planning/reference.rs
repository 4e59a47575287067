//! The reference trajectory of the MPC horizon from a commanded base velocity
//! (the original `getRefStates`, facts §2 "Reference trajectory").

use super::displacement::yaw_rate_displacement;
use super::error::ReferenceError;
use super::velocity_command::BaseVelocity;

/// Dimension of a centroidal state `[p (3), rpy (3), v (3), ω (3)]`.
pub const STATE_DIM: usize = 12;

/// How the reference positions and velocities of nodes `j ≥ 1` are built.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ReferenceIntegration {
    /// The original `getRefStates`: `v_j = R_z(ω (j−1) dt)·v*` (yaw sampled one node behind the
    /// yaw reference `ψ_j = ω j dt`) and `p_j = p₀ + dt · Σ_{i=1..j} v_i` (cumulative sum). Default.
    #[default]
    Original,
    /// Consistent with `ψ(t) = ω t`: `v_j = R_z(ω j dt)·v*` and the exact constant-yaw-rate
    /// displacement `p_j = p₀ + ∫₀^{j dt} R_z(ω s)·v* ds` ([`super::yaw_rate_displacement`]).
    Exact,
}

/// Parameters of the reference trajectory.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReferenceParams {
    /// Node duration (s). Default 0.02.
    pub dt: f64,
    /// Reference CoM height `z_ref` (m). Default 0.2027682 (facts §2).
    pub height: f64,
    /// Integration scheme. Default [`ReferenceIntegration::Original`].
    pub integration: ReferenceIntegration,
}

impl Default for ReferenceParams {
    fn default() -> Self {
        Self { dt: 0.02, height: 0.2027682, integration: ReferenceIntegration::Original }
    }
}

/// Reference states `x_ref[0 ..= n]` of a horizon of `n` nodes, each `[p, rpy, v, ω]` (12) in the
/// local frame L (yaw-only, so the current yaw is 0):
/// - column 0 is the current state as given;
/// - for `j ≥ 1`, with `t_j = j·dt` and the command `(vx*, vy*, ω*)`: `z = z_ref`,
///   roll = pitch = 0, yaw `ψ_j = ω*·t_j`, `v = R_z(ψ)·(vx*, vy*, 0)` (see
///   [`ReferenceIntegration`] for which ψ), `ω = (0, 0, ω*)`, and `(x, y)` integrated from the
///   current CoM `(x₀, y₀)`.
///
/// Storage for the `n + 1` states is allocated once in [`ReferenceTrajectory::new`];
/// [`ReferenceTrajectory::update`] writes in place.
#[derive(Debug, Clone, PartialEq)]
pub struct ReferenceTrajectory {
    params: ReferenceParams,
    states: Vec<[f64; STATE_DIM]>,
}

impl ReferenceTrajectory {
    /// Storage for a horizon of `n ≥ 1` nodes (`n + 1` states, all zero until updated).
    ///
    /// # Errors
    /// [`ReferenceError::EmptyHorizon`] for `n = 0`; [`ReferenceError::InvalidParameter`] for a
    /// non-positive or non-finite `dt` or a non-finite height.
    pub fn new(n: usize, params: ReferenceParams) -> Result<Self, ReferenceError> {
        if n == 0 {
            return Err(ReferenceError::EmptyHorizon);
        }
        if !(params.dt.is_finite() && params.dt > 0.0) {
            let value = params.dt;
            return Err(ReferenceError::InvalidParameter { name: "dt", value, reason: "must be positive and finite" });
        }
        if !params.height.is_finite() {
            let value = params.height;
            return Err(ReferenceError::InvalidParameter { name: "height", value, reason: "must be finite" });
        }
        Ok(Self { params, states: vec![[0.0; STATE_DIM]; n + 1] })
    }

    /// The parameters.
    pub fn params(&self) -> &ReferenceParams {
        &self.params
    }

    /// Number of nodes `n` (there are `n + 1` states).
    pub fn nodes(&self) -> usize {
        self.states.len() - 1
    }

    /// All states, `x_ref[0 ..= n]`.
    pub fn states(&self) -> &[[f64; STATE_DIM]] {
        &self.states
    }

    /// State `j`, `None` beyond `n`.
    pub fn state(&self, j: usize) -> Option<&[f64; STATE_DIM]> {
        self.states.get(j)
    }

    /// Recomputes the reference from the current state `current = [p, rpy, v, ω]` (frame L) and the
    /// command, without allocating (see the type documentation for the equations).
    ///
    /// # Errors
    /// [`ReferenceError::NonFiniteInput`] for a non-finite state or command; the stored states are
    /// then unchanged.
    pub fn update(&mut self, current: &[f64; STATE_DIM], command: BaseVelocity) -> Result<(), ReferenceError> {
        if current.iter().any(|x| !x.is_finite()) {
            return Err(ReferenceError::NonFiniteInput { name: "current state" });
        }
        if !(command.vx.is_finite() && command.vy.is_finite() && command.wz.is_finite()) {
            return Err(ReferenceError::NonFiniteInput { name: "command" });
        }
        let ReferenceParams { dt, height, integration } = self.params;
        let BaseVelocity { vx, vy, wz } = command;
        self.states[0] = *current;
        let (mut x, mut y) = (current[0], current[1]);
        for j in 1..self.states.len() {
            let t = j as f64 * dt;
            let velocity_yaw = match integration {
                ReferenceIntegration::Original => (j - 1) as f64 * dt * wz,
                ReferenceIntegration::Exact => wz * t,
            };
            let (s, c) = velocity_yaw.sin_cos();
            let (vxj, vyj) = (c * vx - s * vy, s * vx + c * vy);
            match integration {
                ReferenceIntegration::Original => {
                    x += dt * vxj;
                    y += dt * vyj;
                }
                ReferenceIntegration::Exact => {
                    let (dx, dy) = yaw_rate_displacement(vx, vy, wz, t);
                    x = current[0] + dx;
                    y = current[1] + dy;
                }
            }
            self.states[j] = [x, y, height, 0.0, 0.0, wz * t, vxj, vyj, 0.0, 0.0, 0.0, wz];
        }
        Ok(())
    }
}
