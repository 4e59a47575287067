//! Generic kinematic-tree description: a free-flyer root body plus revolute joints, and frames.
//!
//! Bodies are stored in topological order (a parent always precedes its children), body 0 being the
//! floating base. Body `i > 0` is attached to its parent `λ(i)` through a revolute joint: the transform
//! parent → body is `λ(i)M_i(q_i) = placement_i · (Rot(axis_i, q_i), 0)` and the joint motion subspace,
//! in the body frame, is `S_i = (0, axis_i)`. Rigidly attached links (URDF fixed joints) are merged into
//! their parent's inertia and kept as [`Frame`]s, as Pinocchio does.
//!
//! Configuration and velocity layout (Pinocchio's free-flyer convention):
//! `q = [p (3), quaternion (x, y, z, w) (4), q_1 … q_n]` with `p` and the quaternion giving the base
//! placement in the world, `v = [v_B (3), ω_B (3), q̇_1 … q̇_n]` with the base linear and angular
//! velocities expressed in the **base** frame. Hence `nq = 7 + n`, `nv = 6 + n`.

use std::collections::HashSet;

use nalgebra::Vector3;

use super::error::{Result, RobotError};
use super::inertia::SpatialInertia;
use super::se3::Se3;

/// Kind of joint connecting a body to its parent.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum JointType {
    /// Six-DoF free-flyer (only the root body).
    FreeFlyer,
    /// One-DoF revolute joint about a unit axis given in the joint (child) frame.
    Revolute {
        /// Unit rotation axis.
        axis: Vector3<f64>,
    },
}

/// One body of the tree, with the joint that connects it to its parent.
#[derive(Clone, Debug, PartialEq)]
pub struct Body {
    /// Body (link) name; for jointed bodies the joint name is stored in `joint_name`.
    pub name: String,
    /// Joint name (the root's is `"root_joint"`).
    pub joint_name: String,
    /// Parent index; `None` for the root.
    pub parent: Option<usize>,
    /// Joint kind.
    pub joint: JointType,
    /// Fixed placement of the joint frame in the parent body frame (at zero joint angle).
    pub placement: Se3,
    /// Inertia in the body frame (including any merged fixed links).
    pub inertia: SpatialInertia,
    /// First index of this joint in `q`.
    pub idx_q: usize,
    /// First index of this joint in `v`.
    pub idx_v: usize,
    /// Actuator effort limit (N·m); `f64::INFINITY` for the root.
    pub effort_limit: f64,
}

/// An operational frame rigidly attached to a body (feet, merged fixed links...).
#[derive(Clone, Debug, PartialEq)]
pub struct Frame {
    /// Frame name.
    pub name: String,
    /// Body it is attached to.
    pub body: usize,
    /// Placement of the frame in the body frame.
    pub placement: Se3,
}

/// A kinematic tree with a free-flyer root.
#[derive(Clone, Debug, PartialEq)]
pub struct Model {
    /// Robot name.
    pub name: String,
    /// Bodies in topological order; `bodies[0]` is the floating base.
    pub bodies: Vec<Body>,
    /// Operational frames.
    pub frames: Vec<Frame>,
    /// Gravity vector in the world frame (m/s²), `(0, 0, −9.81)` by default.
    pub gravity: Vector3<f64>,
    /// Configuration size `7 + n`.
    pub nq: usize,
    /// Velocity size `6 + n`.
    pub nv: usize,
}

impl Model {
    /// Number of revolute (actuated) joints `n`.
    pub fn n_joints(&self) -> usize {
        self.bodies.len() - 1
    }
    /// Index of a body by (link) name.
    pub fn body_id(&self, name: &str) -> Result<usize> {
        self.bodies.iter().position(|b| b.name == name).ok_or_else(|| RobotError::UnknownName(name.into()))
    }
    /// Index of a frame by name.
    pub fn frame_id(&self, name: &str) -> Result<usize> {
        self.frames.iter().position(|f| f.name == name).ok_or_else(|| RobotError::UnknownName(name.into()))
    }
    /// Total mass `Σ m_i`.
    pub fn total_mass(&self) -> f64 {
        self.bodies.iter().map(|b| b.inertia.mass).sum()
    }
    /// Names of the revolute joints in `q[7..]` order.
    pub fn joint_names(&self) -> impl Iterator<Item = &str> {
        self.bodies.iter().skip(1).map(|b| b.joint_name.as_str())
    }
    /// Effort limits of the revolute joints in `q[7..]` order.
    pub fn effort_limits(&self) -> impl Iterator<Item = f64> + '_ {
        self.bodies.iter().skip(1).map(|b| b.effort_limit)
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
            return Err(RobotError::IndexOutOfRange { index: frame, count: self.frames.len() });
        }
        Ok(())
    }
}

/// Incremental, validating builder of a [`Model`].
#[derive(Clone, Debug)]
pub struct ModelBuilder {
    model: Model,
    names: HashSet<String>,
}

/// Description of a revolute joint and its child body, for [`ModelBuilder::add_revolute`].
#[derive(Clone, Debug)]
pub struct RevoluteSpec<'a> {
    /// Joint name.
    pub joint_name: &'a str,
    /// Child body name.
    pub body_name: &'a str,
    /// Parent body name.
    pub parent: &'a str,
    /// Joint frame in the parent frame at zero angle.
    pub placement: Se3,
    /// Rotation axis in the joint frame (normalised by the builder; must be non-zero).
    pub axis: Vector3<f64>,
    /// Child body inertia in the joint frame.
    pub inertia: SpatialInertia,
    /// Actuator effort limit (N·m), positive.
    pub effort_limit: f64,
}

impl ModelBuilder {
    /// Starts a model whose root body (free-flyer) has the given name and inertia.
    pub fn new(robot_name: &str, root_name: &str, root_inertia: SpatialInertia) -> Self {
        let root = Body {
            name: root_name.into(),
            joint_name: "root_joint".into(),
            parent: None,
            joint: JointType::FreeFlyer,
            placement: Se3::identity(),
            inertia: root_inertia,
            idx_q: 0,
            idx_v: 0,
            effort_limit: f64::INFINITY,
        };
        let mut names = HashSet::new();
        names.insert(root_name.to_string());
        let model = Model {
            name: robot_name.into(),
            bodies: vec![root],
            frames: vec![Frame { name: root_name.into(), body: 0, placement: Se3::identity() }],
            gravity: Vector3::new(0.0, 0.0, -9.81),
            nq: 7,
            nv: 6,
        };
        Self { model, names }
    }

    fn claim(&mut self, name: &str) -> Result<()> {
        if !self.names.insert(name.to_string()) {
            return Err(RobotError::DuplicateName(name.into()));
        }
        Ok(())
    }

    fn check_placement(p: &Se3) -> Result<()> {
        let finite = p.rotation.iter().chain(p.translation.iter()).all(|x| x.is_finite());
        let ortho = (p.rotation.transpose() * p.rotation - nalgebra::Matrix3::identity()).abs().max() < 1e-9
            && p.rotation.determinant() > 0.0;
        if !finite || !ortho {
            return Err(RobotError::InvalidParameter("placement is not a finite proper rigid transform".into()));
        }
        Ok(())
    }

    /// Sets the gravity vector (world frame).
    pub fn gravity(mut self, g: Vector3<f64>) -> Self {
        self.model.gravity = g;
        self
    }

    /// Adds a body attached to `spec.parent` through a revolute joint; returns the new body index.
    pub fn add_revolute(&mut self, spec: RevoluteSpec<'_>) -> Result<usize> {
        let parent = self.model.body_id(spec.parent)?;
        Self::check_placement(&spec.placement)?;
        let n = spec.axis.norm();
        if !n.is_finite() || n < 1e-12 {
            return Err(RobotError::InvalidParameter(format!("joint {} has a zero axis", spec.joint_name)));
        }
        if spec.effort_limit.is_nan() || spec.effort_limit <= 0.0 {
            return Err(RobotError::InvalidParameter(format!("joint {} effort limit must be > 0", spec.joint_name)));
        }
        let inertia = SpatialInertia::new(spec.inertia.mass, spec.inertia.com, spec.inertia.inertia)?;
        self.claim(spec.body_name)?;
        if spec.joint_name != spec.body_name {
            self.claim(spec.joint_name)?;
        }
        let id = self.model.bodies.len();
        self.model.bodies.push(Body {
            name: spec.body_name.into(),
            joint_name: spec.joint_name.into(),
            parent: Some(parent),
            joint: JointType::Revolute { axis: spec.axis / n },
            placement: spec.placement,
            inertia,
            idx_q: self.model.nq,
            idx_v: self.model.nv,
            effort_limit: spec.effort_limit,
        });
        self.model.frames.push(Frame { name: spec.body_name.into(), body: id, placement: Se3::identity() });
        self.model.nq += 1;
        self.model.nv += 1;
        Ok(id)
    }

    /// Adds a link rigidly attached to `parent` (a URDF fixed joint): its inertia, given in its own frame,
    /// is merged into the parent body and a frame named `name` is created. Returns the frame index.
    pub fn add_fixed_link(
        &mut self,
        name: &str,
        parent: &str,
        placement: Se3,
        inertia: SpatialInertia,
    ) -> Result<usize> {
        let frame = self.add_frame(name, parent, placement)?;
        let inertia = SpatialInertia::new(inertia.mass, inertia.com, inertia.inertia)?;
        let body = self.model.frames[frame].body;
        let in_parent = inertia.transformed(&self.model.frames[frame].placement);
        self.model.bodies[body].inertia = self.model.bodies[body].inertia.add(&in_parent);
        Ok(frame)
    }

    /// Adds a massless frame attached to the body or frame named `parent`; returns the frame index.
    pub fn add_frame(&mut self, name: &str, parent: &str, placement: Se3) -> Result<usize> {
        Self::check_placement(&placement)?;
        let pf = self.model.frame_id(parent)?;
        self.claim(name)?;
        let body = self.model.frames[pf].body;
        let placement = self.model.frames[pf].placement.compose(&placement);
        self.model.frames.push(Frame { name: name.into(), body, placement });
        Ok(self.model.frames.len() - 1)
    }

    /// Finishes the model.
    pub fn build(self) -> Model {
        self.model
    }
}
