//! The built-in Solo-12 description against the reference URDF (`shared/data/solo12.urdf`), when present.
//!
//! The URDF is converted into a [`Model`] with the generic [`ModelBuilder`] (fixed links merged into their
//! parent, as Pinocchio does), then every body (parent, joint placement, axis, mass, CoM, inertia) and
//! every foot frame is compared with [`solo12()`]. The file is not needed at run time: if it is absent
//! the test prints a message and returns.

use std::path::PathBuf;

use nalgebra::{Matrix3, Rotation3, Vector3};
use quadruped::robot::{solo12, JointLimits, JointSpec, JointType, Model, ModelBuilder, Se3, SpatialInertia};

fn urdf_path() -> Option<PathBuf> {
    let candidates = [
        std::env::var("SOLO12_URDF").ok().map(PathBuf::from),
        Some(PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../shared/data/solo12.urdf")),
        Some(PathBuf::from("/work/shared/data/solo12.urdf")),
    ];
    candidates.into_iter().flatten().find(|p| p.is_file())
}

fn pose(p: &urdf_rs::Pose) -> Se3 {
    let r = Rotation3::from_euler_angles(p.rpy[0], p.rpy[1], p.rpy[2]);
    Se3::new(*r.matrix(), Vector3::new(p.xyz[0], p.xyz[1], p.xyz[2]))
}

fn inertia(l: &urdf_rs::Link) -> SpatialInertia {
    let i = &l.inertial.inertia;
    let m = Matrix3::new(i.ixx, i.ixy, i.ixz, i.ixy, i.iyy, i.iyz, i.ixz, i.iyz, i.izz);
    let o = pose(&l.inertial.origin);
    SpatialInertia::new(l.inertial.mass.value, o.translation, o.rotation * m * o.rotation.transpose()).unwrap()
}

/// Generic URDF → Model conversion (revolute and fixed joints; the root link becomes the free-flyer).
fn model_from_urdf(robot: &urdf_rs::Robot) -> Model {
    let children: std::collections::HashSet<&str> = robot.joints.iter().map(|j| j.child.link.as_str()).collect();
    let root = robot.links.iter().find(|l| !children.contains(l.name.as_str())).unwrap();
    let mut b = ModelBuilder::new(&robot.name, &root.name, inertia(root));
    // Depth-first in file order from the root (Pinocchio's order).
    fn visit(robot: &urdf_rs::Robot, b: &mut ModelBuilder, parent: &str) {
        for j in robot.joints.iter().filter(|j| j.parent.link == parent) {
            let child = robot.links.iter().find(|l| l.name == j.child.link).unwrap();
            match j.joint_type {
                urdf_rs::JointType::Revolute | urdf_rs::JointType::Continuous => {
                    b.add_joint(JointSpec {
                        joint_name: &j.name,
                        body_name: &child.name,
                        parent,
                        placement: pose(&j.origin),
                        joint: JointType::Revolute { axis: Vector3::new(j.axis.xyz[0], j.axis.xyz[1], j.axis.xyz[2]) },
                        inertia: inertia(child),
                        limits: JointLimits::effort(j.limit.effort),
                    })
                    .unwrap();
                }
                urdf_rs::JointType::Fixed => {
                    b.add_fixed_link(&child.name, parent, pose(&j.origin), inertia(child)).unwrap();
                }
                _ => panic!("unsupported joint type in {}", j.name),
            }
            visit(robot, b, &child.name);
        }
    }
    visit(robot, &mut b, &root.name);
    b.build()
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-12
}

#[test]
fn built_in_description_matches_reference_urdf() {
    let Some(path) = urdf_path() else {
        println!("SKIPPED: reference solo12.urdf not found (set SOLO12_URDF); nothing compared");
        return;
    };
    let robot = urdf_rs::read_file(&path).expect("parse URDF");
    let reference = model_from_urdf(&robot);
    let ours = solo12();
    println!("comparing with {}", path.display());
    assert_eq!(reference.nq, ours.nq);
    assert_eq!(reference.bodies.len(), ours.bodies.len());
    assert!(close(reference.total_mass(), ours.total_mass()));
    assert!((ours.total_mass() - 2.50000279).abs() < 1e-12);
    let ref_joints: Vec<&str> = reference.joint_names().collect();
    let our_joints: Vec<&str> = ours.joint_names().collect();
    assert_eq!(ref_joints, our_joints, "joint order");
    for rb in &reference.bodies {
        let ob = &ours.bodies[ours.body_id(&rb.name).unwrap()];
        let pname = |m: &Model, p: Option<usize>| p.map(|i| m.bodies[i].name.clone());
        assert_eq!(pname(&reference, rb.parent), pname(&ours, ob.parent), "{} parent", rb.name);
        assert_eq!(rb.joint_name, ob.joint_name);
        assert_eq!((rb.idx_q, rb.idx_v), (ob.idx_q, ob.idx_v));
        match (rb.joint, ob.joint) {
            (JointType::Revolute { axis: a }, JointType::Revolute { axis: b }) => assert!((a - b).norm() < 1e-15),
            (JointType::FreeFlyer, JointType::FreeFlyer) => {}
            _ => panic!("{} joint type differs", rb.name),
        }
        assert!((rb.placement.translation - ob.placement.translation).norm() < 1e-15, "{} origin", rb.name);
        assert!((rb.placement.rotation - ob.placement.rotation).abs().max() < 1e-15);
        let (ri, oi) = (&rb.inertia, &ob.inertia);
        assert!(close(ri.mass, oi.mass), "{} mass", rb.name);
        assert!((ri.com - oi.com).norm() < 1e-12, "{} com {:?} vs {:?}", rb.name, ri.com, oi.com);
        assert!((ri.inertia - oi.inertia).abs().max() < 1e-12, "{} inertia", rb.name);
    }
    for name in quadruped::robot::solo12::FOOT_FRAMES {
        let rf = &reference.frames[reference.frame_id(name).unwrap()];
        let of = &ours.frames[ours.frame_id(name).unwrap()];
        assert_eq!(reference.bodies[rf.body].name, ours.bodies[of.body].name);
        assert!((rf.placement.translation - of.placement.translation).norm() < 1e-15);
    }
    // The URDF lists placeholder effort limits (1000); the built-in model uses the actuator figure.
    assert!(ours.effort_limits().all(|e| e == quadruped::robot::solo12::EFFORT_LIMIT));
}
