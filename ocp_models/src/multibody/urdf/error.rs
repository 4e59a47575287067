//! Typed errors of the URDF loader.

use thiserror::Error;

use super::super::error::MultibodyError;

/// What is wrong with a URDF, and where.
///
/// Every message names the offending file, element, joint or link.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum UrdfError {
    /// The file cannot be read.
    #[error("cannot read URDF file {path}: {message}")]
    Io {
        /// The path given.
        path: String,
        /// The operating system's message.
        message: String,
    },
    /// The text is not well-formed XML, or not a URDF the parser can read (a missing attribute, a
    /// number that does not parse...).
    #[error("malformed URDF: {0}")]
    Parse(String),
    /// A joint's `type` is not a URDF joint type.
    #[error("joint `{joint}` has unknown type `{kind}` (URDF types: revolute, continuous, prismatic, fixed, floating, planar)")]
    UnknownJointType {
        /// Joint name.
        joint: String,
        /// The `type` attribute.
        kind: String,
    },
    /// A joint's type is valid URDF that the loader does not support (floating, planar, spherical).
    #[error("joint `{joint}` has type `{kind}`, which is not supported (revolute, continuous, prismatic and fixed are; the root joint is chosen with RootJoint)")]
    UnsupportedJointType {
        /// Joint name.
        joint: String,
        /// The joint type.
        kind: String,
    },
    /// Two links, or two joints, share a name.
    #[error("{kind} name `{name}` is used twice")]
    DuplicateName {
        /// `"link"` or `"joint"`.
        kind: &'static str,
        /// The repeated name.
        name: String,
    },
    /// A joint has the name of a link other than its own child link (joint and link names share the
    /// model's frame namespace).
    #[error("joint `{name}` has the name of link `{name}`, which is not its child (`{child}`): joint and link names share one frame namespace")]
    NameClash {
        /// The shared name.
        name: String,
        /// The joint's child link.
        child: String,
    },
    /// A link or joint uses the name the loader gives the root joint.
    #[error("{kind} `root_joint`: the name is reserved for the root joint")]
    ReservedName {
        /// `"link"` or `"joint"`.
        kind: &'static str,
    },
    /// A joint's parent link is not defined.
    #[error("joint `{joint}`: parent link `{link}` is not defined")]
    MissingParent {
        /// Joint name.
        joint: String,
        /// The undefined link.
        link: String,
    },
    /// A joint's child link is not defined.
    #[error("joint `{joint}`: child link `{link}` is not defined")]
    MissingChild {
        /// Joint name.
        joint: String,
        /// The undefined link.
        link: String,
    },
    /// A link is the child of two joints.
    #[error("link `{link}` is the child of two joints, `{first}` and `{second}`")]
    MultipleParents {
        /// Link name.
        link: String,
        /// First joint (file order).
        first: String,
        /// Second joint.
        second: String,
    },
    /// The joints form a closed loop.
    #[error("the joints form a cycle through links {}", arrow_list(.links))]
    Cycle {
        /// The links on the cycle, in parent order, the first repeated at the end.
        links: Vec<String>,
    },
    /// The URDF defines no link.
    #[error("the URDF defines no link, so there is no root link")]
    NoRoot,
    /// More than one link has no parent joint.
    #[error("links {} have no parent joint; a URDF tree has exactly one root link", name_list(.links))]
    MultipleRoots {
        /// The parentless links, in file order.
        links: Vec<String>,
    },
    /// A link's inertia is not physical: rejected by
    /// [`SpatialInertia::new`](super::super::SpatialInertia::new), or not positive definite with a
    /// positive mass.
    #[error("link `{link}`: inertia is not positive definite: {reason}")]
    NotPositiveDefinite {
        /// Link name.
        link: String,
        /// What the check found.
        reason: String,
    },
    /// The model builder rejects a value (limits, axis, placement...) of the named element.
    #[error("{element}: {source}")]
    Model {
        /// The element, as ``joint `knee` ``.
        element: String,
        /// The builder's error.
        source: MultibodyError,
    },
}

fn name_list(names: &[String]) -> String {
    names.iter().map(|n| format!("`{n}`")).collect::<Vec<_>>().join(", ")
}

fn arrow_list(names: &[String]) -> String {
    names.iter().map(|n| format!("`{n}`")).collect::<Vec<_>>().join(" → ")
}
