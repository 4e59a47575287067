//! Kinematic-tree description: bodies in topological order, the joints that attach them, and frames.
//!
//! Body 0 is the root. It is attached to the world by a [`JointType::FreeFlyer`] (a floating base)
//! or a [`JointType::Fixed`] joint (a fixed base, placed at the world origin). Every other body `i`
//! hangs from its parent `λ(i)` through a one-degree-of-freedom joint: the transform parent → body
//! is `λ(i)M_i(q_i) = placement_i · J(q_i)`, with `J(q) = (Rot(axis, q), 0)` for a revolute joint
//! and `J(q) = (I, q·axis)` for a prismatic one, and the joint motion subspace, in the body frame, is
//! `S_i = (0, axis)` (revolute) or `S_i = (axis, 0)` (prismatic). Rigidly attached links (URDF fixed
//! joints) are merged into their parent's inertia and kept as [`Frame`]s, as Pinocchio does.
//!
//! Configuration and velocity layout (Pinocchio's conventions): a floating base contributes
//! `q = [p (3), quaternion (x, y, z, w) (4)]` — the base placement in the world — and
//! `v = [v_B (3), ω_B (3)]`, the base twist in the **base** frame; a fixed base contributes nothing.
//! The joints follow in body order, one coordinate each. Hence `nq = 7 + n`, `nv = 6 + n` with a
//! floating base and `nq = nv = n` with a fixed one.

use nalgebra::Vector3;

use super::error::{MultibodyError, Result};
use super::inertia::SpatialInertia;
use super::se3::Se3;

/// Kind of joint connecting a body to its parent.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum JointType {
    /// Six-DoF free-flyer (the root of a floating-base model only): `nq = 7`, `nv = 6`.
    FreeFlyer,
    /// The root of a fixed-base model, welded to the world: `nq = nv = 0`.
    Fixed,
    /// One-DoF rotation about a unit axis of the joint (child) frame.
    Revolute {
        /// Unit rotation axis.
        axis: Vector3<f64>,
    },
    /// One-DoF translation along a unit axis of the joint (child) frame.
    Prismatic {
        /// Unit translation axis.
        axis: Vector3<f64>,
    },
}

impl JointType {
    /// Number of configuration coordinates of the joint.
    pub fn nq(&self) -> usize {
        match self {
            JointType::FreeFlyer => 7,
            JointType::Fixed => 0,
            JointType::Revolute { .. } | JointType::Prismatic { .. } => 1,
        }
    }
    /// Number of velocity coordinates of the joint.
    pub fn nv(&self) -> usize {
        match self {
            JointType::FreeFlyer => 6,
            JointType::Fixed => 0,
            JointType::Revolute { .. } | JointType::Prismatic { .. } => 1,
        }
    }
}

/// Limits of a one-DoF joint, in its own units (rad or m, per second, N·m or N).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointLimits {
    /// Lower position limit (`−∞` when unbounded).
    pub lower: f64,
    /// Upper position limit (`+∞` when unbounded).
    pub upper: f64,
    /// Velocity limit `|q̇| ≤ velocity` (`+∞` when unbounded).
    pub velocity: f64,
    /// Effort limit `|τ| ≤ effort` (`+∞` when unbounded).
    pub effort: f64,
}

impl JointLimits {
    /// No limit at all (the root joints', and a continuous joint's position).
    pub const UNBOUNDED: JointLimits =
        JointLimits { lower: f64::NEG_INFINITY, upper: f64::INFINITY, velocity: f64::INFINITY, effort: f64::INFINITY };

    /// Only an effort limit.
    pub fn effort(effort: f64) -> Self {
        JointLimits { effort, ..Self::UNBOUNDED }
    }

    /// Checks `lower ≤ upper` (not NaN) and positive velocity and effort limits.
    pub(crate) fn validate(&self, joint: &str) -> Result<()> {
        let bad = |what: &str| MultibodyError::InvalidParameter(format!("joint {joint}: {what}"));
        if self.lower.is_nan() || self.upper.is_nan() || self.lower > self.upper {
            return Err(bad(&format!("position limits [{}, {}] are not an interval", self.lower, self.upper)));
        }
        if self.velocity.is_nan() || self.velocity <= 0.0 {
            return Err(bad(&format!("velocity limit {} must be > 0", self.velocity)));
        }
        if self.effort.is_nan() || self.effort <= 0.0 {
            return Err(bad(&format!("effort limit {} must be > 0", self.effort)));
        }
        Ok(())
    }
}

/// One body of the tree, with the joint that connects it to its parent.
#[derive(Clone, Debug, PartialEq)]
pub struct Body {
    /// Body (link) name; the joint's name is `joint_name`.
    pub name: String,
    /// Joint name (the root's is `"root_joint"`).
    pub joint_name: String,
    /// Parent index; `None` for the root.
    pub parent: Option<usize>,
    /// Joint kind.
    pub joint: JointType,
    /// Fixed placement of the joint frame in the parent body frame (at zero joint coordinate).
    pub placement: Se3,
    /// Inertia in the body frame (including any merged fixed links).
    pub inertia: SpatialInertia,
    /// First index of this joint in `q`.
    pub idx_q: usize,
    /// First index of this joint in `v`.
    pub idx_v: usize,
    /// Position, velocity and effort limits ([`JointLimits::UNBOUNDED`] for the root).
    pub limits: JointLimits,
}

/// An operational frame rigidly attached to a body (feet, merged fixed links, joint frames...).
#[derive(Clone, Debug, PartialEq)]
pub struct Frame {
    /// Frame name.
    pub name: String,
    /// Body it is attached to.
    pub body: usize,
    /// Placement of the frame in the body frame.
    pub placement: Se3,
}

/// A kinematic tree: a floating or fixed root and one-DoF joints.
#[derive(Clone, Debug, PartialEq)]
pub struct Model {
    /// Robot name.
    pub name: String,
    /// Bodies in topological order; `bodies[0]` is the root.
    pub bodies: Vec<Body>,
    /// Operational frames.
    pub frames: Vec<Frame>,
    /// Gravity vector in the world frame (m/s²), `(0, 0, −9.81)` by default.
    pub gravity: Vector3<f64>,
    /// Configuration size.
    pub nq: usize,
    /// Velocity size.
    pub nv: usize,
}

impl Model {
    /// Number of one-DoF joints `n` (the root excluded).
    pub fn n_joints(&self) -> usize {
        self.bodies.len() - 1
    }
    /// Whether the root is a free-flyer.
    pub fn has_floating_base(&self) -> bool {
        self.bodies[0].joint == JointType::FreeFlyer
    }
    /// Configuration coordinates of the root (7 for a floating base, 0 for a fixed one).
    pub fn root_nq(&self) -> usize {
        self.bodies[0].joint.nq()
    }
    /// Velocity coordinates of the root (6 for a floating base, 0 for a fixed one).
    pub fn root_nv(&self) -> usize {
        self.bodies[0].joint.nv()
    }
    /// Index of a body by (link) name.
    pub fn body_id(&self, name: &str) -> Result<usize> {
        self.bodies.iter().position(|b| b.name == name).ok_or_else(|| MultibodyError::UnknownName(name.into()))
    }
    /// Index of the body moved by the joint named `name`.
    pub fn joint_id(&self, name: &str) -> Result<usize> {
        self.bodies.iter().position(|b| b.joint_name == name).ok_or_else(|| MultibodyError::UnknownName(name.into()))
    }
    /// Index of a frame by name.
    pub fn frame_id(&self, name: &str) -> Result<usize> {
        self.frames.iter().position(|f| f.name == name).ok_or_else(|| MultibodyError::UnknownName(name.into()))
    }
    /// Total mass `Σ m_i`.
    pub fn total_mass(&self) -> f64 {
        self.bodies.iter().map(|b| b.inertia.mass).sum()
    }
    /// Names of the one-DoF joints, in configuration order.
    pub fn joint_names(&self) -> impl Iterator<Item = &str> {
        self.bodies.iter().skip(1).map(|b| b.joint_name.as_str())
    }
    /// Effort limits of the one-DoF joints, in configuration order.
    pub fn effort_limits(&self) -> impl Iterator<Item = f64> + '_ {
        self.bodies.iter().skip(1).map(|b| b.limits.effort)
    }
    /// Whether body `ancestor` is on the path from the root to `body` (a body is its own ancestor).
    pub fn is_ancestor(&self, ancestor: usize, mut body: usize) -> bool {
        loop {
            if body == ancestor {
                return true;
            }
            match self.bodies[body].parent {
                Some(p) => body = p,
                None => return false,
            }
        }
    }
    pub(crate) fn check_frame(&self, frame: usize) -> Result<()> {
        if frame >= self.frames.len() {
            return Err(MultibodyError::IndexOutOfRange { index: frame, count: self.frames.len() });
        }
        Ok(())
    }
}
