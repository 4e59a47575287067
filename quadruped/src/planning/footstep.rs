//! The footstep heuristic of paper ref. \[1\] as implemented in the original planner
//! (M0/Q0 `FootstepPlanner.compute_next_footstep` and `compute_footsteps`, facts §3).

use nalgebra::Vector3;

use super::displacement::yaw_rate_displacement;
use super::error::FootstepError;
use super::foothold_plan::{FootholdPlan, PlannedPhase, MAX_PLAN_PHASES};
use super::gait::Gait;
use super::phase::Foot;

/// Which stance duration `T_stance` enters the symmetry term `(T_stance/2)·v`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum StanceTime {
    /// `T_stance = T_gait/2`, the original's `t_stance` (0.32 s for T_gait = 0.64 s). Default.
    HalfPeriod,
    /// Each foot's own stance duration from the gait, [`Gait::stance_duration`].
    FromGait,
    /// A fixed value in seconds (must be positive and finite).
    Fixed(f64),
}

/// Parameters of the footstep heuristic. Defaults are the original planner's (facts §3).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FootstepParams {
    /// Shoulder xy positions in the base frame, order FL, FR, HL, HR. Default `(±0.19, ±0.15005)`:
    /// the planner's values; the OCPs' shoulder penalty and walkgen heuristic use x = ±0.1946.
    pub shoulders: [[f64; 2]; 4],
    /// Feedback gain `k_fb` on the velocity error `v − v_ref` (s). Default 0.03.
    pub k_feedback: f64,
    /// Gravity `g` (m/s²) in the centrifugal term. Default 9.81.
    pub gravity: f64,
    /// Clip `L` (m) applied to each xy component of the offset from the shoulder. Default 0.12.
    pub max_offset: f64,
    /// Stance duration rule. Default [`StanceTime::HalfPeriod`].
    pub stance_time: StanceTime,
    /// Height z (m, frame L) given to new footholds (flat ground). Default 0.
    pub ground_height: f64,
}

impl Default for FootstepParams {
    fn default() -> Self {
        Self {
            shoulders: [[0.19, 0.15005], [0.19, -0.15005], [-0.19, 0.15005], [-0.19, -0.15005]],
            k_feedback: 0.03,
            gravity: 9.81,
            max_offset: 0.12,
            stance_time: StanceTime::HalfPeriod,
            ground_height: 0.0,
        }
    }
}

impl FootstepParams {
    /// Checks every parameter: finite shoulders, gain and ground height; `g > 0`; `L ≥ 0`; a fixed
    /// stance time positive.
    ///
    /// # Errors
    /// [`FootstepError::InvalidParameter`] naming the first offending parameter.
    pub fn validate(&self) -> Result<(), FootstepError> {
        let bad = |name, value, reason| Err(FootstepError::InvalidParameter { name, value, reason });
        if let Some(&v) = self.shoulders.iter().flatten().find(|v| !v.is_finite()) {
            return bad("shoulders", v, "must be finite");
        }
        if !self.k_feedback.is_finite() {
            return bad("k_feedback", self.k_feedback, "must be finite");
        }
        if !(self.gravity.is_finite() && self.gravity > 0.0) {
            return bad("gravity", self.gravity, "must be positive and finite");
        }
        if !(self.max_offset.is_finite() && self.max_offset >= 0.0) {
            return bad("max_offset", self.max_offset, "must be non-negative and finite");
        }
        if !self.ground_height.is_finite() {
            return bad("ground_height", self.ground_height, "must be finite");
        }
        if let StanceTime::Fixed(t) = self.stance_time {
            if !(t.is_finite() && t > 0.0) {
                return bad("stance_time", t, "must be positive and finite");
            }
        }
        Ok(())
    }
}

/// The state the heuristic reads, all in the local frame L (yaw-only, origin at the base xy).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FootstepInput {
    /// Current foot positions (FL, FR, HL, HR); the stance feet of phase 0 keep them.
    pub feet: [Vector3<f64>; 4],
    /// Current base linear velocity `v`.
    pub velocity: Vector3<f64>,
    /// Reference linear velocity `v_ref`.
    pub velocity_ref: Vector3<f64>,
    /// Reference angular velocity `ω_ref`; its z component is the yaw rate of the future phases.
    pub angular_velocity_ref: Vector3<f64>,
    /// Current CoM height `h` (m) in the centrifugal term.
    pub com_height: f64,
}

impl FootstepInput {
    fn validate(&self) -> Result<(), FootstepError> {
        let finite = |v: &Vector3<f64>| v.iter().all(|x| x.is_finite());
        let check = |ok: bool, name| if ok { Ok(()) } else { Err(FootstepError::NonFiniteInput { name }) };
        check(self.feet.iter().all(finite), "feet")?;
        check(finite(&self.velocity), "velocity")?;
        check(finite(&self.velocity_ref), "velocity_ref")?;
        check(finite(&self.angular_velocity_ref), "angular_velocity_ref")?;
        check(self.com_height.is_finite(), "com_height")?;
        if self.com_height < 0.0 {
            return Err(FootstepError::NegativeHeight { height: self.com_height });
        }
        Ok(())
    }
}

/// The footstep planner: validated [`FootstepParams`] and the heuristic.
#[derive(Debug, Clone, PartialEq)]
pub struct FootstepPlanner {
    params: FootstepParams,
}

impl FootstepPlanner {
    /// A planner with validated parameters.
    ///
    /// # Errors
    /// [`FootstepError::InvalidParameter`] (see [`FootstepParams::validate`]).
    pub fn new(params: FootstepParams) -> Result<Self, FootstepError> {
        params.validate()?;
        Ok(Self { params })
    }

    /// The parameters.
    pub fn params(&self) -> &FootstepParams {
        &self.params
    }

    /// Landing target of each foot relative to the current base, before the future-phase transform
    /// (the original `next_footstep`):
    ///
    /// `p = shoulder + clip( (T_stance/2)·v + k_fb·(v − v_ref) + ½·√(h/g)·(v × ω_ref), ±L )`,
    ///
    /// xy components only, z = ground height. As in the original, each component of the offset is
    /// clipped to `±L` **before** the shoulder is added, so the clip bounds the deviation from the
    /// shoulder, not the foot position.
    ///
    /// # Errors
    /// Non-finite or negative-height inputs ([`FootstepError`]).
    pub fn nominal_footholds(&self, gait: &Gait, input: &FootstepInput) -> Result<[Vector3<f64>; 4], FootstepError> {
        input.validate()?;
        Ok(self.footholds_unchecked(gait, input))
    }

    fn footholds_unchecked(&self, gait: &Gait, input: &FootstepInput) -> [Vector3<f64>; 4] {
        let p = &self.params;
        let v = input.velocity;
        let cross = v.cross(&input.angular_velocity_ref);
        let centrifugal = 0.5 * (input.com_height / p.gravity).sqrt();
        std::array::from_fn(|f| {
            let t_stance = match p.stance_time {
                StanceTime::HalfPeriod => 0.5 * gait.period(),
                StanceTime::FromGait => gait.stance_duration(Foot::ALL[f]),
                StanceTime::Fixed(t) => t,
            };
            let offset = |i: usize| {
                let raw =
                    0.5 * t_stance * v[i] + p.k_feedback * (v[i] - input.velocity_ref[i]) + centrifugal * cross[i];
                raw.clamp(-p.max_offset, p.max_offset)
            };
            Vector3::new(p.shoulders[f][0] + offset(0), p.shoulders[f][1] + offset(1), p.ground_height)
        })
    }

    /// Plans the footholds of every phase of a horizon of `n` nodes of `gait` (the phases of
    /// [`Gait::phases`]), writing them into `out` (the original `compute_footsteps`):
    /// - phase 0: stance feet keep their current positions `input.feet`; swing feet have none;
    /// - phase `i ≥ 1`, starting at `t_i = dt · Σ_{j<i} nodes_j`: a foot in stance in phases `i−1`
    ///   and `i` keeps its foothold; a foot that lands (swing in `i−1`, stance in `i`) gets
    ///   `R_z(ω t_i)·p + (dx(t_i), dy(t_i), 0)` with `p` from [`FootstepPlanner::nominal_footholds`],
    ///   `ω = ω_ref,z` and `(dx, dy)` = [`yaw_rate_displacement`] of the *current* velocity `v`;
    ///   swing feet have none.
    ///
    /// No allocation.
    ///
    /// # Errors
    /// Invalid inputs, or more than [`MAX_PLAN_PHASES`] phases in the horizon
    /// ([`FootstepError::TooManyPhases`]); `out` is left empty on error.
    pub fn plan_into(
        &self,
        gait: &Gait,
        n: usize,
        input: &FootstepInput,
        out: &mut FootholdPlan,
    ) -> Result<(), FootstepError> {
        out.clear();
        input.validate()?;
        let footholds = self.footholds_unchecked(gait, input);
        let omega = input.angular_velocity_ref.z;
        let (vx, vy) = (input.velocity.x, input.velocity.y);
        let mut start_node = 0;
        let mut previous: Option<PlannedPhase> = None;
        for phase in gait.phases(n) {
            let start_time = start_node as f64 * gait.dt();
            let mut planned =
                PlannedPhase { phase, start_node, start_time, touchdown: [false; 4], footholds: [None; 4] };
            match previous {
                None => {
                    planned.footholds = std::array::from_fn(|f| phase.stance[f].then_some(input.feet[f]));
                }
                Some(prev) => {
                    let (s, c) = (omega * start_time).sin_cos();
                    let (dx, dy) = yaw_rate_displacement(vx, vy, omega, start_time);
                    let lands = |f: usize| phase.stance[f] && !prev.phase.stance[f];
                    planned.touchdown = std::array::from_fn(lands);
                    planned.footholds = std::array::from_fn(|f| {
                        if lands(f) {
                            let p = footholds[f];
                            Some(Vector3::new(c * p.x - s * p.y + dx, s * p.x + c * p.y + dy, p.z))
                        } else if phase.stance[f] {
                            prev.footholds[f]
                        } else {
                            None
                        }
                    });
                }
            }
            if !out.push(planned) {
                out.clear();
                return Err(FootstepError::TooManyPhases { max: MAX_PLAN_PHASES });
            }
            previous = Some(planned);
            start_node += phase.nodes;
        }
        Ok(())
    }

    /// [`FootstepPlanner::plan_into`] over one gait period (`n = gait.horizon_nodes()`, the original),
    /// returning the plan by value (fixed-capacity, no heap allocation).
    ///
    /// # Errors
    /// As [`FootstepPlanner::plan_into`].
    pub fn plan(&self, gait: &Gait, input: &FootstepInput) -> Result<FootholdPlan, FootstepError> {
        let mut out = FootholdPlan::new();
        self.plan_into(gait, gait.horizon_nodes(), input, &mut out)?;
        Ok(out)
    }
}
