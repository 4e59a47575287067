//! MJCF (MuJoCo's XML) generated from a [`Model`]: the robot that the built-in simulator steps,
//! written for MuJoCo, so that both simulators read one description.
//!
//! What is carried over, per body: the placement in its parent (`pos`, `quat`), the joint (a free
//! joint at the root, hinge or slide joints with the model's axis, position limits as `range`, the
//! [`SimConfig`]'s armature and damping), and the inertia (`<inertial>` with the mass, centre of mass
//! and full rotational inertia about it: MuJoCo diagonalises it, the tests compare the result). Each
//! foot frame becomes a sphere geom of radius [`super::ContactParams::foot_radius`] at the frame's
//! place; only the feet collide, and only with the floor plane. Each joint gets a `motor` actuator
//! (gear 1, control range the torque limit). Gravity is the model's. The contact and solver
//! settings are [`MujocoParams`], chosen in docs/simulator.md.
//!
//! This module only writes text; the simulator that loads it is `super::mujoco` (feature `mujoco`).

use std::fmt::Write as _;

use nalgebra::{Matrix3, Rotation3, UnitQuaternion};

use super::config::SimConfig;
use super::error::SimError;
use crate::robot::{JointType, Model};

/// MuJoCo's friction cone.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Cone {
    /// The exact Coulomb disc (the built-in simulator's).
    Elliptic,
    /// MuJoCo's default pyramid of 2·dim edges.
    Pyramidal,
}

/// MuJoCo's time integrator.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Integrator {
    /// Semi-implicit Euler (joint damping implicit), MuJoCo's default.
    Euler,
    /// Implicit in the velocity-dependent forces, without their Coriolis derivatives.
    ImplicitFast,
    /// Fourth-order Runge–Kutta (for flight accuracy; contacts are then explicit in each stage).
    Rk4,
}

/// MuJoCo-specific settings: the soft-contact model, the solver and the integrator.
#[derive(Clone, Debug, PartialEq)]
pub struct MujocoParams {
    /// Contact `solref = [timeconst (s), dampratio]`: the constraint behaves like a mass–spring–damper
    /// of this time constant and damping ratio. Default `[0.004, 1.0]` (critically damped, 4 ms: at
    /// least twice the 0.5 ms default step, MuJoCo's stability rule).
    pub solref: [f64; 2],
    /// Contact `solimp = [d0, dwidth, width (m), midpoint, power]`: the impedance (fraction of the
    /// constraint enforced) grows from `d0` to `dwidth` over `width` of penetration. Default
    /// `[0.95, 0.99, 0.001, 0.5, 2.0]`.
    pub solimp: [f64; 5],
    /// Joint-limit `solreflimit` (same meaning as `solref`). Default `[0.004, 1.0]`.
    pub solref_limit: [f64; 2],
    /// The friction cone. Default elliptic (Coulomb's disc, as the built-in simulator).
    pub cone: Cone,
    /// Ratio of frictional to normal constraint impedance (> 1 makes friction harder, less soft
    /// slip). Default 10.
    pub impratio: f64,
    /// Iterations of the no-slip post-solver, which removes the slip left by soft friction. Default 5.
    pub noslip_iterations: usize,
    /// Main solver iterations. Default 100.
    pub iterations: usize,
    /// Main solver tolerance. Default 1e-10.
    pub tolerance: f64,
    /// The integrator. Default [`Integrator::ImplicitFast`].
    pub integrator: Integrator,
}

impl Default for MujocoParams {
    fn default() -> Self {
        Self {
            solref: [0.004, 1.0],
            solimp: [0.95, 0.99, 0.001, 0.5, 2.0],
            solref_limit: [0.004, 1.0],
            cone: Cone::Elliptic,
            impratio: 10.0,
            noslip_iterations: 5,
            iterations: 100,
            tolerance: 1e-10,
            integrator: Integrator::ImplicitFast,
        }
    }
}

impl MujocoParams {
    /// Checks ranges.
    pub fn validate(&self) -> Result<(), SimError> {
        let bad = |what: String| Err(SimError::InvalidParameter(what));
        for (name, r) in [("solref", self.solref), ("solref_limit", self.solref_limit)] {
            if !(r.iter().all(|x| x.is_finite()) && r[0] > 0.0 && r[1] > 0.0) {
                return bad(format!("{name} must be two finite positive numbers, got {r:?}"));
            }
        }
        let s = self.solimp;
        let ok = s.iter().all(|x| x.is_finite())
            && (0.0..1.0).contains(&s[0])
            && (0.0..1.0).contains(&s[1])
            && s[2] > 0.0
            && (0.0..=1.0).contains(&s[3])
            && s[4] >= 1.0;
        if !ok {
            return bad(format!(
                "solimp must have d0, dwidth in [0, 1), width > 0, midpoint in [0, 1], power >= 1; got {s:?}"
            ));
        }
        if !(self.impratio.is_finite() && self.impratio >= 1.0) {
            return bad(format!("impratio must be finite and >= 1, got {}", self.impratio));
        }
        if self.iterations == 0 || self.iterations > 10_000 || self.noslip_iterations > 10_000 {
            return bad("iterations must be in 1..=10000 and noslip_iterations in 0..=10000".into());
        }
        if !(self.tolerance.is_finite() && self.tolerance >= 0.0) {
            return bad(format!("tolerance must be finite and >= 0, got {}", self.tolerance));
        }
        Ok(())
    }
}

/// Name of the free joint of the root in the generated MJCF.
pub const ROOT_JOINT: &str = "root";
/// Name of the floor geom.
pub const FLOOR_GEOM: &str = "floor";

fn quat_wxyz(r: &Matrix3<f64>) -> [f64; 4] {
    let q = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(*r));
    [q.w, q.i, q.j, q.k]
}

fn join(x: &[f64]) -> String {
    x.iter().map(|v| format!("{v:.17e}")).collect::<Vec<_>>().join(" ")
}

/// Writes the MJCF of `model` (a floating base) with sphere feet at the frames `feet`, the simulator
/// settings `config` (step, torque limit, damping, armature, joint limits, foot radius, friction) and
/// the MuJoCo settings `params`.
pub fn mjcf(model: &Model, feet: &[&str], config: &SimConfig, params: &MujocoParams) -> Result<String, SimError> {
    config.validate(model.effort_limits().fold(f64::INFINITY, f64::min))?;
    params.validate()?;
    if !model.has_floating_base() {
        return Err(SimError::InvalidParameter(format!("model {} has no floating base", model.name)));
    }
    let feet: Vec<usize> = feet.iter().map(|f| model.frame_id(f)).collect::<Result<_, _>>()?;
    let timestep = config.control_period / config.substeps as f64;
    let g = model.gravity;
    let cone = match params.cone {
        Cone::Elliptic => "elliptic",
        Cone::Pyramidal => "pyramidal",
    };
    let integrator = match params.integrator {
        Integrator::Euler => "Euler",
        Integrator::ImplicitFast => "implicitfast",
        Integrator::Rk4 => "RK4",
    };
    let mu = config.contact.friction;
    let contact = format!(
        "condim=\"3\" friction=\"{mu:e} 0 0\" solref=\"{}\" solimp=\"{}\"",
        join(&params.solref),
        join(&params.solimp)
    );
    let mut x = String::new();
    // `write!` to a String cannot fail; the results are ignored through `let _`.
    let _ = writeln!(x, "<mujoco model=\"{}\">", model.name);
    let _ = writeln!(x, "  <compiler angle=\"radian\" autolimits=\"true\" boundmass=\"0\" boundinertia=\"0\"/>");
    let _ = writeln!(
        x,
        "  <option timestep=\"{timestep:.17e}\" gravity=\"{}\" integrator=\"{integrator}\" cone=\"{cone}\" \
         impratio=\"{:e}\" iterations=\"{}\" tolerance=\"{:e}\" noslip_iterations=\"{}\"/>",
        join(g.as_slice()),
        params.impratio,
        params.iterations,
        params.tolerance,
        params.noslip_iterations
    );
    let _ = writeln!(x, "  <worldbody>");
    let _ = writeln!(
        x,
        "    <geom name=\"{FLOOR_GEOM}\" type=\"plane\" size=\"0 0 1\" contype=\"0\" conaffinity=\"1\" {contact}/>"
    );
    // Bodies in topological order: open each body, close it when the next body is not a descendant.
    let mut open: Vec<usize> = Vec::new();
    for (i, body) in model.bodies.iter().enumerate() {
        while let Some(&top) = open.last() {
            if body.parent == Some(top) {
                break;
            }
            open.pop();
            let _ = writeln!(x, "{}</body>", "  ".repeat(open.len() + 2));
        }
        let ind = "  ".repeat(open.len() + 2);
        let p = &body.placement;
        let _ = writeln!(
            x,
            "{ind}<body name=\"{}\" pos=\"{}\" quat=\"{}\">",
            body.name,
            join(p.translation.as_slice()),
            join(&quat_wxyz(&p.rotation))
        );
        let inertia = &body.inertia;
        if inertia.mass.is_nan() || inertia.mass <= 0.0 {
            return Err(SimError::InvalidParameter(format!("body {} has no mass; MuJoCo needs one", body.name)));
        }
        let c = &inertia.inertia;
        let _ = writeln!(
            x,
            "{ind}  <inertial pos=\"{}\" mass=\"{:.17e}\" fullinertia=\"{}\"/>",
            join(inertia.com.as_slice()),
            inertia.mass,
            join(&[c[(0, 0)], c[(1, 1)], c[(2, 2)], c[(0, 1)], c[(0, 2)], c[(1, 2)]])
        );
        match body.joint {
            JointType::FreeFlyer => {
                let _ = writeln!(x, "{ind}  <freejoint name=\"{ROOT_JOINT}\"/>");
            }
            JointType::Fixed => {}
            JointType::Revolute { axis } | JointType::Prismatic { axis } => {
                let kind = if matches!(body.joint, JointType::Revolute { .. }) { "hinge" } else { "slide" };
                let l = body.limits;
                let range = if config.joint_limits && l.lower.is_finite() && l.upper.is_finite() {
                    format!(
                        " limited=\"true\" range=\"{:.17e} {:.17e}\" solreflimit=\"{}\"",
                        l.lower,
                        l.upper,
                        join(&params.solref_limit)
                    )
                } else {
                    " limited=\"false\"".to_string()
                };
                let _ = writeln!(
                    x,
                    "{ind}  <joint name=\"{}\" type=\"{kind}\" axis=\"{}\" armature=\"{:.17e}\" damping=\"{:.17e}\"{range}/>",
                    body.joint_name,
                    join(axis.as_slice()),
                    config.armature,
                    config.joint_damping
                );
            }
        }
        for &f in &feet {
            let frame = &model.frames[f];
            if frame.body == i {
                let _ = writeln!(
                    x,
                    "{ind}  <geom name=\"{}\" type=\"sphere\" size=\"{:.17e}\" pos=\"{}\" contype=\"1\" conaffinity=\"0\" {contact}/>",
                    frame.name,
                    config.contact.foot_radius,
                    join(frame.placement.translation.as_slice())
                );
            }
        }
        open.push(i);
    }
    while open.pop().is_some() {
        let _ = writeln!(x, "{}</body>", "  ".repeat(open.len() + 2));
    }
    let _ = writeln!(x, "  </worldbody>");
    let _ = writeln!(x, "  <actuator>");
    let lim = config.torque_limit;
    for body in model.bodies.iter().skip(1) {
        if matches!(body.joint, JointType::Revolute { .. } | JointType::Prismatic { .. }) {
            let _ = writeln!(
                x,
                "    <motor name=\"{0}\" joint=\"{0}\" gear=\"1\" ctrlrange=\"{1:e} {2:e}\" forcerange=\"{1:e} {2:e}\"/>",
                body.joint_name, -lim, lim
            );
        }
    }
    let _ = writeln!(x, "  </actuator>");
    let _ = writeln!(x, "</mujoco>");
    Ok(x)
}
