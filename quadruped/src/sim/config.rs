//! Parameters of the built-in simulator.

use super::error::SimError;

/// Contact model parameters (velocity-level time stepping, see [`super::BuiltinSimulator`]).
#[derive(Clone, Debug, PartialEq)]
pub struct ContactParams {
    /// Radius of the foot spheres (m). Solo-12: 0.016.
    pub foot_radius: f64,
    /// Coulomb friction coefficient μ (`‖λ_t‖ ≤ μ λ_n`). Default 1.0, PyBullet's lateral friction of
    /// the Solo-12 feet and of its default plane.
    pub friction: f64,
    /// A foot enters the contact problem when its gap at the step midpoint is below this (m).
    /// 5 mm covers approach speeds up to 10 m/s at the default 0.5 ms half step (1 ms step); the complementarity
    /// condition decides whether it actually pushes.
    pub activation_margin: f64,
    /// Fraction `κ ∈ [0, 1]` of an existing penetration removed per substep (Baumgarte-like; second-order
    /// small since the gap constraint already prevents penetration to first order). Default 0.2.
    pub penetration_recovery: f64,
    /// Maximum projected Gauss–Seidel sweeps per substep. Default 100.
    pub max_iterations: usize,
    /// PGS stops when no impulse component changes by more than this (N·s). Default 1e-10 (standing
    /// impulses are ~6e-3 N·s per foot and step; the residual slip is then < 1e-7 m over 10 s).
    pub tolerance: f64,
}

impl Default for ContactParams {
    fn default() -> Self {
        Self {
            foot_radius: 0.016,
            friction: 1.0,
            activation_margin: 0.005,
            penetration_recovery: 0.2,
            max_iterations: 100,
            tolerance: 1e-10,
        }
    }
}

/// When the robot is considered fallen.
#[derive(Clone, Debug, PartialEq)]
pub struct FallCriteria {
    /// Fallen if the base origin is below this height (m). Default 0.1 (standing: 0.2389 at q0).
    pub min_base_height: f64,
    /// Fallen if the base z axis tilts more than this from the vertical (rad). Default 1.0 (57°).
    pub max_tilt: f64,
}

impl Default for FallCriteria {
    fn default() -> Self {
        Self { min_base_height: 0.1, max_tilt: 1.0 }
    }
}

impl FallCriteria {
    /// Whether a base at placement `base` (world) has fallen: origin below `min_base_height`, or
    /// its z axis tilted more than `max_tilt` (`R₂₂ < cos max_tilt`).
    pub fn fallen(&self, base: &crate::robot::Se3) -> bool {
        base.translation.z < self.min_base_height || base.rotation[(2, 2)] < self.max_tilt.cos()
    }
}

/// Configuration of [`super::BuiltinSimulator`].
#[derive(Clone, Debug, PartialEq)]
pub struct SimConfig {
    /// Control period (s): one [`super::Simulator::step`] advances this much. Default 1 ms.
    pub control_period: f64,
    /// Internal substeps per control period (torques are held). Default 1: a 1 ms step, as the
    /// reference PyBullet simulations (the velocity-level contact scheme is stable at that step); use 2
    /// or more for more accurate flight phases (errors are O(h²)).
    pub substeps: usize,
    /// Symmetric joint torque clip (N·m), at most the model's effort limits. Default 2.5 (the study's
    /// value; Solo-12's actuators allow 2.7).
    pub torque_limit: f64,
    /// Viscous joint damping `b` (N·m·s/rad), applied implicitly (`τ = −b q̇`). Default 0.
    pub joint_damping: f64,
    /// Armature (reflected rotor inertia, kg·m²) added to every actuated joint's diagonal of the mass
    /// matrix. Default 0, as in the reference PyBullet simulations; Solo-12's figure is
    /// [`crate::robot::solo12::ARMATURE`].
    pub armature: f64,
    /// Whether the joints stop at the model's position limits (inelastic unilateral constraints
    /// solved with the contacts). Default true.
    pub joint_limits: bool,
    /// Contact model.
    pub contact: ContactParams,
    /// Fall detection.
    pub fall: FallCriteria,
}

impl Default for SimConfig {
    fn default() -> Self {
        Self {
            control_period: 1e-3,
            substeps: 1,
            torque_limit: 2.5,
            joint_damping: 0.0,
            armature: 0.0,
            joint_limits: true,
            contact: ContactParams::default(),
            fall: FallCriteria::default(),
        }
    }
}

fn positive(name: &str, x: f64) -> Result<(), SimError> {
    if !(x.is_finite() && x > 0.0) {
        return Err(SimError::InvalidParameter(format!("{name} must be finite and > 0, got {x}")));
    }
    Ok(())
}

impl SimConfig {
    /// Checks ranges (`max_effort` is the smallest joint effort limit of the model).
    pub fn validate(&self, max_effort: f64) -> Result<(), SimError> {
        positive("control_period", self.control_period)?;
        positive("torque_limit", self.torque_limit)?;
        positive("foot_radius", self.contact.foot_radius)?;
        positive("activation_margin", self.contact.activation_margin)?;
        positive("tolerance", self.contact.tolerance)?;
        if self.substeps == 0 || self.substeps > 1000 {
            return Err(SimError::InvalidParameter(format!("substeps must be in 1..=1000, got {}", self.substeps)));
        }
        if self.torque_limit > max_effort {
            return Err(SimError::InvalidParameter(format!(
                "torque_limit {} exceeds the actuator limit {max_effort}",
                self.torque_limit
            )));
        }
        if !(self.joint_damping.is_finite() && self.joint_damping >= 0.0) {
            return Err(SimError::InvalidParameter("joint_damping must be finite and >= 0".into()));
        }
        if !(self.armature.is_finite() && self.armature >= 0.0) {
            return Err(SimError::InvalidParameter("armature must be finite and >= 0".into()));
        }
        if !(self.contact.friction.is_finite() && self.contact.friction >= 0.0) {
            return Err(SimError::InvalidParameter("friction must be finite and >= 0".into()));
        }
        if !(0.0..=1.0).contains(&self.contact.penetration_recovery) {
            return Err(SimError::InvalidParameter("penetration_recovery must be in [0, 1]".into()));
        }
        if self.contact.max_iterations == 0 {
            return Err(SimError::InvalidParameter("max_iterations must be >= 1".into()));
        }
        if !(self.fall.min_base_height.is_finite() && self.fall.max_tilt.is_finite()) {
            return Err(SimError::InvalidParameter("fall criteria must be finite".into()));
        }
        Ok(())
    }
}
