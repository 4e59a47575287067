//! The link tree of a parsed URDF: names, parents, cycles, the root, and Pinocchio's visiting order.

use std::collections::{HashMap, HashSet};

use urdf_rs::{Joint, JointType, Link, Robot};

use super::error::UrdfError;

/// A checked URDF tree.
pub(super) struct Tree<'a> {
    /// The root link (the one link without a parent joint).
    pub root: &'a Link,
    /// Links by name.
    pub links: HashMap<&'a str, &'a Link>,
    /// Every joint, depth-first from the root, the joints out of one link in byte order of their
    /// names.
    pub order: Vec<&'a Joint>,
}

/// The URDF name of a joint type.
pub(super) fn kind_name(t: &JointType) -> &'static str {
    match t {
        JointType::Revolute => "revolute",
        JointType::Continuous => "continuous",
        JointType::Prismatic => "prismatic",
        JointType::Fixed => "fixed",
        JointType::Floating => "floating",
        JointType::Planar => "planar",
        JointType::Spherical => "spherical",
    }
}

/// Checks names, joint types and the parent relation, and orders the joints.
pub(super) fn tree(robot: &Robot) -> Result<Tree<'_>, UrdfError> {
    let mut links = HashMap::new();
    for l in &robot.links {
        if l.name == "root_joint" {
            return Err(UrdfError::ReservedName { kind: "link" });
        }
        if links.insert(l.name.as_str(), l).is_some() {
            return Err(UrdfError::DuplicateName { kind: "link", name: l.name.clone() });
        }
    }
    let mut joint_names = HashSet::new();
    let mut parent_joint: HashMap<&str, &Joint> = HashMap::new();
    for j in &robot.joints {
        if j.name == "root_joint" {
            return Err(UrdfError::ReservedName { kind: "joint" });
        }
        if !joint_names.insert(j.name.as_str()) {
            return Err(UrdfError::DuplicateName { kind: "joint", name: j.name.clone() });
        }
        if matches!(j.joint_type, JointType::Floating | JointType::Planar | JointType::Spherical) {
            let kind = kind_name(&j.joint_type).to_string();
            return Err(UrdfError::UnsupportedJointType { joint: j.name.clone(), kind });
        }
        if !links.contains_key(j.parent.link.as_str()) {
            return Err(UrdfError::MissingParent { joint: j.name.clone(), link: j.parent.link.clone() });
        }
        if !links.contains_key(j.child.link.as_str()) {
            return Err(UrdfError::MissingChild { joint: j.name.clone(), link: j.child.link.clone() });
        }
        if links.contains_key(j.name.as_str()) && j.name != j.child.link {
            return Err(UrdfError::NameClash { name: j.name.clone(), child: j.child.link.clone() });
        }
        if let Some(first) = parent_joint.insert(j.child.link.as_str(), j) {
            return Err(UrdfError::MultipleParents {
                link: j.child.link.clone(),
                first: first.name.clone(),
                second: j.name.clone(),
            });
        }
    }
    check_cycles(robot, &parent_joint)?;
    let roots: Vec<&Link> = robot.links.iter().filter(|l| !parent_joint.contains_key(l.name.as_str())).collect();
    let root = match roots.as_slice() {
        [] => return Err(UrdfError::NoRoot),
        [root] => *root,
        _ => return Err(UrdfError::MultipleRoots { links: roots.iter().map(|l| l.name.clone()).collect() }),
    };
    let mut children: HashMap<&str, Vec<&Joint>> = HashMap::new();
    for j in &robot.joints {
        children.entry(j.parent.link.as_str()).or_default().push(j);
    }
    // Pinocchio visits `link->child_links`, which urdfdom fills from a std::map keyed by joint name.
    for list in children.values_mut() {
        list.sort_by(|a, b| a.name.cmp(&b.name));
    }
    let mut order = Vec::with_capacity(robot.joints.len());
    let mut stack: Vec<&Joint> = children.get(root.name.as_str()).into_iter().flatten().rev().copied().collect();
    while let Some(j) = stack.pop() {
        order.push(j);
        stack.extend(children.get(j.child.link.as_str()).into_iter().flatten().rev());
    }
    Ok(Tree { root, links, order })
}

/// Follows parents from every link; a link met twice on one walk closes a cycle.
fn check_cycles(robot: &Robot, parent_joint: &HashMap<&str, &Joint>) -> Result<(), UrdfError> {
    let file_index: HashMap<&str, usize> = robot.links.iter().enumerate().map(|(i, l)| (l.name.as_str(), i)).collect();
    let mut done: HashSet<&str> = HashSet::new();
    for l in &robot.links {
        let mut path: Vec<&str> = Vec::new();
        let mut on_path: HashMap<&str, usize> = HashMap::new();
        let mut link = l.name.as_str();
        while !done.contains(link) {
            if let Some(&start) = on_path.get(link) {
                // `path` runs child → parent; report parent → child from the cycle's first link in
                // file order, that link repeated at the end.
                let mut links: Vec<&str> = path[start..].iter().rev().copied().collect();
                let first = (0..links.len()).min_by_key(|&i| file_index[links[i]]).unwrap_or(0);
                links.rotate_left(first);
                links.push(links[0]);
                let links = links.into_iter().map(String::from).collect();
                return Err(UrdfError::Cycle { links });
            }
            on_path.insert(link, path.len());
            path.push(link);
            match parent_joint.get(link) {
                Some(j) => link = j.parent.link.as_str(),
                None => break,
            }
        }
        done.extend(path);
    }
    Ok(())
}
