//! Incremental, validating construction of a [`Model`].

use std::collections::HashSet;

use nalgebra::Vector3;

use super::error::{MultibodyError, Result};
use super::inertia::SpatialInertia;
use super::model::{Body, Frame, JointLimits, JointType, Model};
use super::se3::Se3;

/// Builds a [`Model`] body by body; every call validates its input and names stay unique.
#[derive(Clone, Debug)]
pub struct ModelBuilder {
    model: Model,
    names: HashSet<String>,
}

/// Description of a one-DoF joint and its child body, for [`ModelBuilder::add_joint`].
#[derive(Clone, Debug)]
pub struct JointSpec<'a> {
    /// Joint name.
    pub joint_name: &'a str,
    /// Child body name.
    pub body_name: &'a str,
    /// Name of the parent body, or of a frame attached to it.
    pub parent: &'a str,
    /// Joint frame in the parent's frame at zero joint coordinate.
    pub placement: Se3,
    /// [`JointType::Revolute`] or [`JointType::Prismatic`]; the axis is normalised by the builder
    /// and must be non-zero.
    pub joint: JointType,
    /// Child body inertia in the joint frame.
    pub inertia: SpatialInertia,
    /// Position, velocity and effort limits.
    pub limits: JointLimits,
}

impl ModelBuilder {
    /// Starts a floating-base model whose root body (free-flyer) has the given name and inertia.
    pub fn new(robot_name: &str, root_name: &str, root_inertia: SpatialInertia) -> Self {
        Self::with_root(robot_name, root_name, root_inertia, JointType::FreeFlyer)
    }

    /// Starts a fixed-base model: the root body is welded to the world at the origin.
    pub fn fixed_base(robot_name: &str, root_name: &str, root_inertia: SpatialInertia) -> Self {
        Self::with_root(robot_name, root_name, root_inertia, JointType::Fixed)
    }

    fn with_root(robot_name: &str, root_name: &str, root_inertia: SpatialInertia, joint: JointType) -> Self {
        let root = Body {
            name: root_name.into(),
            joint_name: "root_joint".into(),
            parent: None,
            joint,
            placement: Se3::identity(),
            inertia: root_inertia,
            idx_q: 0,
            idx_v: 0,
            limits: JointLimits::UNBOUNDED,
        };
        let mut names = HashSet::new();
        names.insert(root_name.to_string());
        let model = Model {
            name: robot_name.into(),
            bodies: vec![root],
            frames: vec![Frame { name: root_name.into(), body: 0, placement: Se3::identity() }],
            gravity: Vector3::new(0.0, 0.0, -9.81),
            nq: joint.nq(),
            nv: joint.nv(),
        };
        Self { model, names }
    }

    fn claim(&mut self, name: &str) -> Result<()> {
        if !self.names.insert(name.to_string()) {
            return Err(MultibodyError::DuplicateName(name.into()));
        }
        Ok(())
    }

    fn check_placement(what: &str, p: &Se3) -> Result<()> {
        let finite = p.rotation.iter().chain(p.translation.iter()).all(|x| x.is_finite());
        let ortho = finite
            && (p.rotation.transpose() * p.rotation - nalgebra::Matrix3::identity()).abs().max() < 1e-9
            && p.rotation.determinant() > 0.0;
        if !ortho {
            return Err(MultibodyError::InvalidParameter(format!(
                "placement of {what} is not a finite proper rigid transform"
            )));
        }
        Ok(())
    }

    /// Sets the gravity vector (world frame).
    pub fn gravity(mut self, g: Vector3<f64>) -> Self {
        self.model.gravity = g;
        self
    }

    /// Adds a body attached to `spec.parent` (a body, or a frame of one) through a revolute or
    /// prismatic joint; returns the new body index.
    pub fn add_joint(&mut self, spec: JointSpec<'_>) -> Result<usize> {
        let parent_frame = self.model.frame_id(spec.parent)?;
        Self::check_placement(spec.joint_name, &spec.placement)?;
        let unit = |axis: Vector3<f64>| {
            let n = axis.norm();
            if !n.is_finite() || n < 1e-12 {
                return Err(MultibodyError::InvalidParameter(format!("joint {} has a zero axis", spec.joint_name)));
            }
            Ok(axis / n)
        };
        let joint = match spec.joint {
            JointType::Revolute { axis } => JointType::Revolute { axis: unit(axis)? },
            JointType::Prismatic { axis } => JointType::Prismatic { axis: unit(axis)? },
            JointType::FreeFlyer | JointType::Fixed => {
                return Err(MultibodyError::InvalidParameter(format!(
                "joint {}: only the root may be a free-flyer or fixed joint (merge fixed links with add_fixed_link)",
                spec.joint_name
            )))
            }
        };
        spec.limits.validate(spec.joint_name)?;
        let inertia = SpatialInertia::new(spec.inertia.mass, spec.inertia.com, spec.inertia.inertia)?;
        self.claim(spec.body_name)?;
        if spec.joint_name != spec.body_name {
            self.claim(spec.joint_name)?;
        }
        let parent_frame = &self.model.frames[parent_frame];
        let parent = parent_frame.body;
        let placement = parent_frame.placement.compose(&spec.placement);
        let id = self.model.bodies.len();
        self.model.bodies.push(Body {
            name: spec.body_name.into(),
            joint_name: spec.joint_name.into(),
            parent: Some(parent),
            joint,
            placement,
            inertia,
            idx_q: self.model.nq,
            idx_v: self.model.nv,
            limits: spec.limits,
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
        let inertia = SpatialInertia::new(inertia.mass, inertia.com, inertia.inertia)?;
        let frame = self.add_frame(name, parent, placement)?;
        let body = self.model.frames[frame].body;
        let in_parent = inertia.transformed(&self.model.frames[frame].placement);
        self.model.bodies[body].inertia = self.model.bodies[body].inertia.add(&in_parent);
        Ok(frame)
    }

    /// Adds a massless frame attached to the body or frame named `parent`; returns the frame index.
    pub fn add_frame(&mut self, name: &str, parent: &str, placement: Se3) -> Result<usize> {
        Self::check_placement(name, &placement)?;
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
