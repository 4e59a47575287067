//! Robots from URDF files: [`model_from_urdf_str`] and [`model_from_urdf_file`] read a URDF (parsed
//! by `urdf-rs`) into a [`Model`], as Pinocchio's `buildModel` does.
//!
//! - **Root.** The one link without a parent joint is body 0, attached to the world by the
//!   [`RootJoint`]: `FreeFlyer` (Pinocchio's `buildModel(urdf, JointModelFreeFlyer())`; a frame
//!   `root_joint` sits at the root link) or `Fixed` (`buildModel(urdf)`: welded at the origin).
//! - **Order.** Depth-first from the root; the joints out of one link in byte order of their names.
//!   This is Pinocchio's order (urdfdom keeps a link's children in a map keyed by joint name), not
//!   the file order.
//! - **Joints.** `revolute` and `prismatic` map to [`JointType::Revolute`] and
//!   [`JointType::Prismatic`]; `continuous` maps to [`JointType::Revolute`] with unbounded position
//!   limits. Pinocchio makes a continuous joint a `JointModelRevoluteUnbounded` with `nq = 2`
//!   (`cos q`, `sin q`) and `nv = 1`; here its coordinate is the angle itself (`nq = nv = 1`), so
//!   configuration vectors differ from Pinocchio's for robots with continuous joints. A `fixed` joint
//!   merges its child link into the parent body ([`ModelBuilder::add_fixed_link`]) and keeps its
//!   frame. `floating`, `planar` and `spherical` joints are rejected. The axis (default `1 0 0`) is
//!   normalised; a zero axis is an error.
//! - **Inertias.** `<inertial>`'s origin gives the centre of mass (`xyz`) and the axes (`rpy`) of
//!   the tensor: in link axes `I = R I_urdf Rᵀ`, `R = Rz(yaw) Ry(pitch) Rx(roll)`. A link without
//!   `<inertial>` is massless. A positive mass needs a positive-definite rotational inertia.
//! - **Frames.** One per link (named by the link, merged links included) and one per joint (named
//!   by the joint, at the joint, which is its child link's frame). Joint and link names share one
//!   namespace: a joint named like its own child link has the one frame (the two coincide); a joint
//!   named like any other link is an error, and so is the name `root_joint`.
//! - **Limits.** `<limit lower upper velocity effort>` of revolute and prismatic joints. A missing
//!   `<limit>` (which `urdf-rs` reads as zeros), `lower = upper`, and a zero velocity or effort mean
//!   no limit (Pinocchio keeps them as written, so 0 stays 0); a continuous joint's position is
//!   unbounded. Negative velocity or effort and `lower > upper` are errors.
//! - **Ignored.** Visuals, collisions, materials, `<dynamics>` (damping, friction), `<mimic>` (a
//!   mimic joint is an independent joint), calibration, safety controllers, transmissions, Gazebo
//!   tags.
//!
//! Errors are [`UrdfError`]s naming the offending element; no input makes the loader panic.
//!
//! ```
//! use ocp_models::multibody::urdf::{model_from_urdf_str, RootJoint};
//! let urdf = r#"<robot name="pendulum">
//!   <link name="base"/>
//!   <link name="arm">
//!     <inertial>
//!       <origin xyz="0 0 -0.5"/> <mass value="1"/>
//!       <inertia ixx="0.02" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.001"/>
//!     </inertial>
//!   </link>
//!   <link name="tip"/>
//!   <joint name="hinge" type="continuous">
//!     <parent link="base"/> <child link="arm"/> <axis xyz="0 1 0"/>
//!   </joint>
//!   <joint name="tip_joint" type="fixed">
//!     <parent link="arm"/> <child link="tip"/> <origin xyz="0 0 -1"/>
//!   </joint>
//! </robot>"#;
//! let model = model_from_urdf_str(urdf, RootJoint::Fixed).unwrap();
//! assert_eq!((model.nq, model.nv), (1, 1));
//! assert_eq!(model.bodies[1].limits.upper, f64::INFINITY);
//! let tip = &model.frames[model.frame_id("tip").unwrap()];
//! assert_eq!((tip.body, tip.placement.translation.z), (1, -1.0));
//! assert!(model.frame_id("hinge").is_ok() && model.frame_id("tip_joint").is_ok());
//! ```

mod error;
mod topology;
mod xml_check;

use std::path::Path;

use nalgebra::{Matrix3, Rotation3, Vector3};
use urdf_rs::{Joint, JointType as UrdfJointType, Link, Pose, Robot};

use super::builder::{JointSpec, ModelBuilder};
use super::error::MultibodyError;
use super::inertia::SpatialInertia;
use super::model::{Frame, JointLimits, JointType, Model};
use super::se3::Se3;
pub use error::UrdfError;

/// How the URDF's root link is attached to the world.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RootJoint {
    /// A six-DoF floating base (Pinocchio's `JointModelFreeFlyer`): `nq = 7 + n`, `nv = 6 + n`.
    FreeFlyer,
    /// Welded to the world at the origin: `nq = nv = n`.
    Fixed,
}

/// Reads the URDF text `urdf` into a [`Model`] (see the [module documentation](self)).
pub fn model_from_urdf_str(urdf: &str, root: RootJoint) -> Result<Model, UrdfError> {
    xml_check::check_structure(urdf)?;
    let robot = urdf_rs::read_from_string(urdf)
        .map_err(|e| UrdfError::Parse(xml_check::diagnose(urdf).unwrap_or_else(|| urdf_rs_message(&e))))?;
    build(&robot, root)
}

/// Reads the URDF file at `path` into a [`Model`] (see the [module documentation](self)).
pub fn model_from_urdf_file(path: impl AsRef<Path>, root: RootJoint) -> Result<Model, UrdfError> {
    let path = path.as_ref();
    let text = std::fs::read_to_string(path)
        .map_err(|e| UrdfError::Io { path: path.display().to_string(), message: e.to_string() })?;
    model_from_urdf_str(&text, root)
}

/// `urdf-rs`'s message, without serde's `custom: ` prefix.
fn urdf_rs_message(e: &urdf_rs::UrdfError) -> String {
    let m = e.to_string();
    m.strip_prefix("custom: ").map(str::to_string).unwrap_or(m)
}

fn build(robot: &Robot, root: RootJoint) -> Result<Model, UrdfError> {
    let tree = topology::tree(robot)?;
    let root_link = tree.root;
    let root_inertia = link_inertia(root_link)?;
    let mut b = match root {
        RootJoint::FreeFlyer => {
            let mut b = ModelBuilder::new(&robot.name, &root_link.name, root_inertia);
            b.add_frame("root_joint", &root_link.name, Se3::identity()).map_err(in_joint("root_joint"))?;
            b
        }
        RootJoint::Fixed => ModelBuilder::fixed_base(&robot.name, &root_link.name, root_inertia),
    };
    // Frames of movable joints, added once the builder (which has claimed their names) is done.
    let mut joint_frames = Vec::new();
    for &j in &tree.order {
        let child = tree.links[j.child.link.as_str()];
        let inertia = link_inertia(child)?;
        let placement = pose(&j.origin);
        let axis = Vector3::from(j.axis.xyz.0);
        let joint = match j.joint_type {
            UrdfJointType::Revolute | UrdfJointType::Continuous => JointType::Revolute { axis },
            UrdfJointType::Prismatic => JointType::Prismatic { axis },
            UrdfJointType::Fixed => {
                b.add_fixed_link(&child.name, &j.parent.link, placement, inertia).map_err(in_joint(&j.name))?;
                if j.name != child.name {
                    b.add_frame(&j.name, &child.name, Se3::identity()).map_err(in_joint(&j.name))?;
                }
                continue;
            }
            UrdfJointType::Floating | UrdfJointType::Planar | UrdfJointType::Spherical => {
                let kind = topology::kind_name(&j.joint_type).to_string();
                return Err(UrdfError::UnsupportedJointType { joint: j.name.clone(), kind });
            }
        };
        let spec = JointSpec {
            joint_name: &j.name,
            body_name: &child.name,
            parent: &j.parent.link,
            placement,
            joint,
            inertia,
            limits: limits(j),
        };
        let body = b.add_joint(spec).map_err(in_joint(&j.name))?;
        if j.name != child.name {
            joint_frames.push(Frame { name: j.name.clone(), body, placement: Se3::identity() });
        }
    }
    let mut model = b.build();
    model.frames.extend(joint_frames);
    Ok(model)
}

fn in_joint(name: &str) -> impl Fn(MultibodyError) -> UrdfError + '_ {
    move |source| UrdfError::Model { element: format!("joint `{name}`"), source }
}

/// `urdf-rs`'s pose as a transform.
fn pose(p: &Pose) -> Se3 {
    let r = Rotation3::from_euler_angles(p.rpy[0], p.rpy[1], p.rpy[2]);
    Se3::new(r.into_inner(), Vector3::from(p.xyz.0))
}

/// The link's inertia in its own frame, checked.
fn link_inertia(link: &Link) -> Result<SpatialInertia, UrdfError> {
    let bad = |reason: String| UrdfError::NotPositiveDefinite { link: link.name.clone(), reason };
    let inertial = &link.inertial;
    let i = &inertial.inertia;
    let tensor = Matrix3::new(i.ixx, i.ixy, i.ixz, i.ixy, i.iyy, i.iyz, i.ixz, i.iyz, i.izz);
    let origin = pose(&inertial.origin);
    let rotated = origin.rotation * tensor * origin.rotation.transpose();
    // Symmetric to round-off; made exactly so for SpatialInertia's check.
    let rotated = (rotated + rotated.transpose()) * 0.5;
    let mass = inertial.mass.value;
    let inertia = SpatialInertia::new(mass, origin.translation, rotated).map_err(|e| {
        bad(match e {
            MultibodyError::InvalidParameter(s) => s,
            e => e.to_string(),
        })
    })?;
    if mass > 0.0 {
        let ev = rotated.symmetric_eigenvalues();
        if ev.min() <= 0.0 {
            let ev: Vec<f64> = ev.iter().copied().collect();
            return Err(bad(format!("mass {mass} > 0 but the rotational inertia has eigenvalues {ev:?}")));
        }
    }
    Ok(inertia)
}

/// Position, velocity and effort limits (see the module documentation for the conventions).
fn limits(j: &Joint) -> JointLimits {
    let l = &j.limit;
    let or_unbounded = |x: f64| if x == 0.0 { f64::INFINITY } else { x };
    let (lower, upper) = if j.joint_type == UrdfJointType::Continuous || l.lower == l.upper {
        (f64::NEG_INFINITY, f64::INFINITY)
    } else {
        (l.lower, l.upper)
    };
    JointLimits { lower, upper, velocity: or_unbounded(l.velocity), effort: or_unbounded(l.effort) }
}
