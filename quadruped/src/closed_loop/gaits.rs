//! The gaits of the closed loop and the settings each of them walks with.
//!
//! The trot and the walk use the defaults of every layer. The pace and the bound are two-beat gaits
//! whose support line (the two stance feet) does not pass under the centre of mass; both walk with
//! a shorter period, footholds nearer the centre of mass and a heavier height weight in the MPC;
//! the bound also with a lower swing and a whole-body controller that lets the base pitch as the
//! MPC plans. docs/closed-loop.md ("Pace and bound") gives the measurements behind each setting.

use super::config::LoopConfig;
use super::error::LoopError;
use super::velocity_integral::IntegralGains;
use crate::mpc::OcpKind;
use crate::planning::{BaseVelocity, FootstepParams, Gait, GaitError};

/// Node duration (s) of every gait of the closed loop (the MPC's `dt`).
const DT: f64 = 0.02;

/// Period (s) of the pace and the bound: 12 nodes, a stance of 0.12 s per pair.
pub const TWO_BEAT_PERIOD: f64 = 0.24;

/// Lateral distance (m) of the pace's footholds from the body's midline (the trot's: 0.15005).
pub const PACE_FOOT_Y: f64 = 0.05;

/// Longitudinal distance (m) of the bound's footholds from the body's centre (the trot's: 0.19).
/// At 0.07 the hips pass Solo-12's HFE limit (1.61 rad against 1.45) and, with the limits
/// enforced, the linear controller's bound falls at 9.5 s and the non-linear and Δt ones drift in
/// yaw (docs/closed-loop.md).
pub const BOUND_FOOT_X: f64 = 0.08;

/// Factor on the MPC's CoM-height weight (state weight 2) for the pace and the bound.
pub const TWO_BEAT_HEIGHT_WEIGHT: f64 = 3.0;

/// Apex height (m) of the bound's swings (the trot's: 0.05).
pub const BOUND_SWING_APEX: f64 = 0.03;

/// Weight of the whole-body controller's posture task for the bound (the trot's: 1); its
/// base-orientation task is off.
pub const BOUND_POSTURE_WEIGHT: f64 = 0.1;

/// A gait of the closed loop with its settings.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum GaitPreset {
    /// Trot (diagonal pairs), period 0.32 s: the paper's gait, every layer's defaults.
    Trot,
    /// Walk (one foot at a time), period 0.64 s, every layer's defaults.
    Walk,
    /// Pace (lateral pairs FL+HL / FR+HR), period 0.24 s, footholds 0.05 m from the midline,
    /// height weight ×3.
    Pace,
    /// Bound (front pair / hind pair), period 0.24 s, footholds 0.08 m before and behind the
    /// centre, height weight ×3, swing apex 0.03 m, whole-body controller without its
    /// base-orientation task and with a posture weight of 0.1, no integral action on the velocity.
    Bound,
}

impl GaitPreset {
    /// All four.
    pub const ALL: [GaitPreset; 4] = [GaitPreset::Trot, GaitPreset::Walk, GaitPreset::Pace, GaitPreset::Bound];

    /// The name (the CLI's `--gait`).
    pub fn name(self) -> &'static str {
        match self {
            GaitPreset::Trot => "trot",
            GaitPreset::Walk => "walk",
            GaitPreset::Pace => "pace",
            GaitPreset::Bound => "bound",
        }
    }

    /// The contact timeline on nodes of 0.02 s.
    ///
    /// # Errors
    /// None for the four presets (the periods are whole, even numbers of nodes); the type is the
    /// [`Gait`] constructors'.
    pub fn gait(self) -> Result<Gait, GaitError> {
        match self {
            GaitPreset::Trot => Gait::trot(0.32, DT),
            GaitPreset::Walk => Gait::walk(0.64, DT),
            GaitPreset::Pace => Gait::pace(TWO_BEAT_PERIOD, DT),
            GaitPreset::Bound => Gait::bound(TWO_BEAT_PERIOD, DT),
        }
    }

    /// The footstep heuristic's parameters: the defaults, with the pace's and the bound's nominal
    /// footholds moved toward the body (the `shoulders` of [`FootstepParams`]).
    pub fn footsteps(self) -> FootstepParams {
        let mut p = FootstepParams::default();
        for s in &mut p.shoulders {
            match self {
                GaitPreset::Trot | GaitPreset::Walk => {}
                GaitPreset::Pace => s[1] = PACE_FOOT_Y.copysign(s[1]),
                GaitPreset::Bound => s[0] = BOUND_FOOT_X.copysign(s[0]),
            }
        }
        p
    }

    /// A run of this gait under `command` for `duration` seconds: [`LoopConfig::new`] with the
    /// default settings of `ocp`, then the gait's footstep heuristic ([`Self::footsteps`]) and,
    /// for the pace and the bound, the CoM-height weight of the MPC times
    /// [`TWO_BEAT_HEIGHT_WEIGHT`]; for the pace, the OCPs' shoulders at the heuristic's
    /// [`PACE_FOOT_Y`]; for the bound, the swing apex [`BOUND_SWING_APEX`], the
    /// whole-body controller's base-orientation task off and its posture weight
    /// [`BOUND_POSTURE_WEIGHT`].
    ///
    /// # Errors
    /// As [`Self::gait`].
    pub fn config(self, ocp: OcpKind, command: BaseVelocity, duration: f64) -> Result<LoopConfig, LoopError> {
        let mut config = LoopConfig::new(ocp, self.gait().map_err(LoopError::from_display)?, command, duration);
        config.footsteps = self.footsteps();
        if matches!(self, GaitPreset::Pace | GaitPreset::Bound) {
            config.mpc.weights.state[2] *= TWO_BEAT_HEIGHT_WEIGHT;
        }
        if self == GaitPreset::Pace {
            // the OCPs' nominal footholds (the footstep OCPs' initial foothold parameter and the
            // shoulder penalty's centres) are the heuristic's: from the trot's, 0.10 m further
            // out, the footstep controller's step cost pulls the feet outward and its hips leave
            // the joint limits (HFE 1.94 rad, falls at 0.59 s; docs/closed-loop.md)
            for s in &mut config.mpc.params.shoulders {
                s[1] = PACE_FOOT_Y.copysign(s[1]);
            }
        }
        if self == GaitPreset::Bound {
            config.swing.apex = BOUND_SWING_APEX;
            config.wbc.base_orientation.weight = 0.0;
            config.wbc.posture.weight = BOUND_POSTURE_WEIGHT;
            // the bound's velocity error is not a steady offset (the non-linear OCP overshoots
            // the command by 14 %) and with an integrator the non-linear and Δt bounds fall
            // (measured, docs/closed-loop.md)
            config.velocity_integral = IntegralGains::OFF;
        }
        Ok(config)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_trot_and_the_walk_keep_every_default() {
        for g in [GaitPreset::Trot, GaitPreset::Walk] {
            let c = g.config(OcpKind::Footstep, BaseVelocity::new(0.3, 0.0, 0.0), 1.0).unwrap();
            let d = LoopConfig::new(OcpKind::Footstep, g.gait().unwrap(), BaseVelocity::new(0.3, 0.0, 0.0), 1.0);
            assert_eq!((c.footsteps, c.swing, c.wbc, c.mpc), (d.footsteps, d.swing, d.wbc, d.mpc), "{g:?}");
        }
        assert_eq!(GaitPreset::Trot.gait().unwrap(), Gait::trot(0.32, 0.02).unwrap());
    }

    #[test]
    fn the_pace_and_the_bound_move_their_footholds_toward_the_body() {
        let p = GaitPreset::Pace.footsteps().shoulders;
        let b = GaitPreset::Bound.footsteps().shoulders;
        let d = FootstepParams::default().shoulders;
        for i in 0..4 {
            assert_eq!((p[i][0], p[i][1]), (d[i][0], PACE_FOOT_Y * d[i][1].signum()));
            assert_eq!((b[i][0], b[i][1]), (BOUND_FOOT_X * d[i][0].signum(), d[i][1]));
        }
        assert_eq!(GaitPreset::Bound.gait().unwrap().horizon_nodes(), 12);
    }

    #[test]
    fn the_pace_and_the_bound_weigh_the_height_three_times_and_the_bound_frees_the_base() {
        let cmd = BaseVelocity::new(0.3, 0.0, 0.0);
        for ocp in OcpKind::ALL {
            let d = LoopConfig::new(ocp, GaitPreset::Trot.gait().unwrap(), cmd, 1.0);
            let (p, b) =
                (GaitPreset::Pace.config(ocp, cmd, 1.0).unwrap(), GaitPreset::Bound.config(ocp, cmd, 1.0).unwrap());
            for c in [&p, &b] {
                assert_eq!(c.mpc.weights.state[2], TWO_BEAT_HEIGHT_WEIGHT * d.mpc.weights.state[2]);
                assert_eq!(c.mpc.weights.state[3..], d.mpc.weights.state[3..]);
            }
            assert_eq!((&p.swing, &p.wbc), (&d.swing, &d.wbc));
            for (ps, ds) in p.mpc.params.shoulders.iter().zip(&d.mpc.params.shoulders) {
                assert_eq!(*ps, [ds[0], PACE_FOOT_Y.copysign(ds[1])]);
            }
            assert_eq!(b.mpc.params.shoulders, d.mpc.params.shoulders);
            assert_eq!((b.swing.apex, b.wbc.base_orientation.weight), (BOUND_SWING_APEX, 0.0));
            assert_eq!(b.wbc.posture.weight, BOUND_POSTURE_WEIGHT);
            assert_eq!((p.velocity_integral, b.velocity_integral), (d.velocity_integral, IntegralGains::OFF));
        }
    }
}
