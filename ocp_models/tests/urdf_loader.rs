//! The URDF loader on `tests/data/test_arm.urdf` (a fixed-base arm: revolute, continuous, prismatic
//! and fixed joints, inertial origins with rotations) against hand computations — sizes, order,
//! inertias, the merged tool, frames, limits, forward kinematics — and its conventions on small
//! inline URDFs (child order, limits, names, roots).

use nalgebra::{Matrix3, Matrix4, Vector3};
use ocp_models::multibody::urdf::{model_from_urdf_file, model_from_urdf_str, RootJoint};
use ocp_models::multibody::{forward_kinematics, frame_placement, Data, JointType, Model, Se3};

const ARM: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/test_arm.urdf");
const HALF_PI: f64 = std::f64::consts::FRAC_PI_2;

fn arm() -> Model {
    model_from_urdf_file(ARM, RootJoint::Fixed).unwrap()
}

fn rx(a: f64) -> Matrix3<f64> {
    let (s, c) = a.sin_cos();
    Matrix3::new(1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c)
}
fn ry(a: f64) -> Matrix3<f64> {
    let (s, c) = a.sin_cos();
    Matrix3::new(c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c)
}
fn rz(a: f64) -> Matrix3<f64> {
    let (s, c) = a.sin_cos();
    Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0)
}
/// URDF's roll-pitch-yaw: `Rz(y) Ry(p) Rx(r)`.
fn rpy(r: f64, p: f64, y: f64) -> Matrix3<f64> {
    rz(y) * ry(p) * rx(r)
}
fn hom(r: Matrix3<f64>, t: [f64; 3]) -> Matrix4<f64> {
    let mut h = Matrix4::identity();
    h.fixed_view_mut::<3, 3>(0, 0).copy_from(&r);
    h.fixed_view_mut::<3, 1>(0, 3).copy_from(&Vector3::from(t));
    h
}
fn diag(a: f64, b: f64, c: f64) -> Matrix3<f64> {
    Matrix3::from_diagonal(&Vector3::new(a, b, c))
}
fn assert_mat(a: &Matrix3<f64>, b: &Matrix3<f64>, tol: f64, what: &str) {
    assert!((a - b).abs().max() <= tol, "{what}: {a} vs {b}");
}
fn assert_vec(a: &Vector3<f64>, b: &Vector3<f64>, tol: f64, what: &str) {
    assert!((a - b).abs().max() <= tol, "{what}: {a} vs {b}");
}

#[test]
fn arm_sizes_order_and_names() {
    let m = arm();
    assert_eq!(m.name, "test_arm");
    assert!(!m.has_floating_base());
    assert_eq!((m.nq, m.nv, m.n_joints()), (5, 5, 5));
    let bodies: Vec<&str> = m.bodies.iter().map(|b| b.name.as_str()).collect();
    assert_eq!(bodies, ["base", "shoulder", "upper_arm", "forearm", "wrist_link", "carriage"]);
    let joints: Vec<&str> = m.joint_names().collect();
    assert_eq!(joints, ["shoulder_yaw", "shoulder_pitch", "elbow", "wrist", "slide"]);
    let parents: Vec<Option<usize>> = m.bodies.iter().map(|b| b.parent).collect();
    assert_eq!(parents, [None, Some(0), Some(1), Some(2), Some(3), Some(4)]);
    for (i, b) in m.bodies.iter().enumerate().skip(1) {
        assert_eq!((b.idx_q, b.idx_v), (i - 1, i - 1));
    }
    for name in ["base", "shoulder", "upper_arm", "forearm", "wrist_link", "carriage", "tool", "tip"] {
        assert!(m.frame_id(name).is_ok(), "link frame {name}");
    }
    for name in ["shoulder_yaw", "shoulder_pitch", "elbow", "wrist", "slide", "tool_mount", "tip_joint"] {
        assert!(m.frame_id(name).is_ok(), "joint frame {name}");
    }
    assert_eq!(m.frames.len(), 15);
}

#[test]
fn arm_joint_types_axes_and_placements() {
    let m = arm();
    let axis = |i: usize| match m.bodies[i].joint {
        JointType::Revolute { axis } | JointType::Prismatic { axis } => axis,
        other => panic!("body {i}: {other:?}"),
    };
    assert!(matches!(m.bodies[0].joint, JointType::Fixed));
    assert!(matches!(m.bodies[5].joint, JointType::Prismatic { .. }));
    assert!((1..5).all(|i| matches!(m.bodies[i].joint, JointType::Revolute { .. })));
    assert_eq!(axis(1), Vector3::z());
    assert_eq!(axis(2), Vector3::y());
    assert_eq!(axis(3), Vector3::y(), "elbow axis 0 2 0 normalised");
    assert_eq!(axis(4), Vector3::x(), "wrist: default axis");
    assert_vec(&axis(5), &(Vector3::new(1.0, 1.0, 0.0) / 2f64.sqrt()), 1e-16, "slide axis");
    let placement = |i: usize| m.bodies[i].placement;
    assert_vec(&placement(1).translation, &Vector3::new(0.0, 0.0, 0.1), 0.0, "shoulder_yaw origin");
    assert_mat(&placement(1).rotation, &Matrix3::identity(), 0.0, "shoulder_yaw rotation");
    assert_mat(&placement(2).rotation, &rz(HALF_PI), 1e-16, "shoulder_pitch rpy");
    assert_mat(&placement(3).rotation, &rpy(0.1, 0.2, -0.3), 1e-15, "elbow rpy");
    assert_vec(&placement(3).translation, &Vector3::new(0.4, 0.0, 0.0), 0.0, "elbow origin");
    // Frames: the tool and its tip sit on the carriage; joint frames coincide with their child links.
    let frame = |name: &str| m.frames[m.frame_id(name).unwrap()].clone();
    let tool = frame("tool");
    assert_eq!(tool.body, 5);
    assert_mat(&tool.placement.rotation, &ry(HALF_PI), 1e-16, "tool rotation");
    assert_vec(&tool.placement.translation, &Vector3::new(0.05, 0.0, 0.02), 0.0, "tool origin");
    let tip = frame("tip");
    assert_eq!(tip.body, 5);
    assert_vec(&tip.placement.translation, &Vector3::new(0.13, 0.0, 0.02), 1e-16, "tip origin");
    assert_eq!(frame("tool_mount").placement, tool.placement);
    assert_eq!(frame("tip_joint").placement, tip.placement);
    for (joint, link) in [("shoulder_yaw", "shoulder"), ("elbow", "forearm"), ("slide", "carriage")] {
        let (j, l) = (frame(joint), frame(link));
        assert_eq!((j.body, j.placement), (l.body, Se3::identity()), "{joint} frame");
        assert_eq!(l.placement, Se3::identity());
    }
}

#[test]
fn arm_masses_and_inertias_match_hand_computation() {
    let m = arm();
    assert!((m.total_mass() - 5.25).abs() < 1e-14);
    let base = &m.bodies[0].inertia;
    assert_eq!((base.mass, base.com), (2.0, Vector3::new(0.0, 0.0, 0.05)));
    assert_mat(&base.inertia, &diag(0.02, 0.02, 0.01), 0.0, "base");
    // shoulder: diag(a, b, c) seen through Rx(0.3).
    let (s, c) = 0.3f64.sin_cos();
    let (ia, ib, ic) = (0.01, 0.02, 0.012);
    let expected = Matrix3::new(
        ia,
        0.0,
        0.0,
        0.0,
        ib * c * c + ic * s * s,
        (ib - ic) * c * s,
        0.0,
        (ib - ic) * c * s,
        ib * s * s + ic * c * c,
    );
    let sh = &m.bodies[1].inertia;
    assert_eq!((sh.mass, sh.com), (1.2, Vector3::new(0.0, 0.0, 0.15)));
    assert_mat(&sh.inertia, &expected, 1e-17, "shoulder");
    // upper arm: a full tensor through rpy (0, 0.5, 0.2).
    let t = Matrix3::new(0.004, 0.0005, 0.0002, 0.0005, 0.03, -0.0001, 0.0002, -0.0001, 0.031);
    let r = rpy(0.0, 0.5, 0.2);
    let ua = &m.bodies[2].inertia;
    assert_eq!((ua.mass, ua.com), (0.8, Vector3::new(0.2, 0.0, 0.0)));
    assert_mat(&ua.inertia, &(r * t * r.transpose()), 1e-17, "upper arm");
    // carriage + tool (+ massless tip), by the parallel-axis theorem about the joint centre of mass.
    let (m1, c1, i1) = (0.25, Vector3::zeros(), diag(0.0001, 0.0002, 0.0002));
    let r_tool = ry(HALF_PI);
    let (m2, c2) = (0.2, r_tool * Vector3::new(0.0, 0.0, 0.03) + Vector3::new(0.05, 0.0, 0.02));
    let i2 = r_tool * rx(0.2) * diag(0.0002, 0.0002, 0.0001) * rx(0.2).transpose() * r_tool.transpose();
    let mt = m1 + m2;
    let ct = (c1 * m1 + c2 * m2) / mt;
    let shift = |d: Vector3<f64>, mass: f64| (Matrix3::identity() * d.dot(&d) - d * d.transpose()) * mass;
    let it = i1 + shift(c1 - ct, m1) + i2 + shift(c2 - ct, m2);
    let ca = &m.bodies[5].inertia;
    assert!((ca.mass - 0.45).abs() < 1e-15);
    assert_vec(&ca.com, &ct, 1e-16, "carriage + tool com");
    assert_mat(&ca.inertia, &it, 1e-17, "carriage + tool inertia");
}

#[test]
fn arm_limits() {
    let m = arm();
    let l = |i: usize| m.bodies[i].limits;
    let inf = f64::INFINITY;
    assert_eq!((l(1).lower, l(1).upper, l(1).velocity, l(1).effort), (-3.0, 3.0, 2.0, 50.0));
    assert_eq!((l(2).lower, l(2).upper, l(2).velocity, l(2).effort), (-2.0, 2.0, 2.5, 40.0));
    assert_eq!((l(3).lower, l(3).upper, l(3).velocity, l(3).effort), (-inf, inf, 3.0, 20.0), "continuous");
    assert_eq!((l(4).lower, l(4).upper, l(4).velocity, l(4).effort), (-inf, inf, inf, inf), "no <limit>");
    assert_eq!((l(5).lower, l(5).upper, l(5).velocity, l(5).effort), (0.0, 0.1, 0.5, 100.0));
}

/// The tip's world placement by products of 4×4 homogeneous matrices, joint by joint.
fn tip_by_hand(q: &[f64; 5]) -> Matrix4<f64> {
    let u = Vector3::new(1.0, 1.0, 0.0) / 2f64.sqrt() * q[4];
    hom(Matrix3::identity(), [0.0, 0.0, 0.1])
        * hom(rz(q[0]), [0.0; 3])
        * hom(rz(HALF_PI), [0.0, 0.0, 0.3])
        * hom(ry(q[1]), [0.0; 3])
        * hom(rpy(0.1, 0.2, -0.3), [0.4, 0.0, 0.0])
        * hom(ry(q[2]), [0.0; 3])
        * hom(Matrix3::identity(), [0.3, 0.0, 0.0])
        * hom(rx(q[3]), [0.0; 3])
        * hom(Matrix3::identity(), [0.05, 0.0, 0.0])
        * hom(Matrix3::identity(), [u.x, u.y, u.z])
        * hom(ry(HALF_PI), [0.05, 0.0, 0.02])
        * hom(Matrix3::identity(), [0.0, 0.0, 0.08])
}

#[test]
fn arm_forward_kinematics_matches_hand_computation() {
    let m = arm();
    let mut data = Data::new(&m);
    let tip = m.frame_id("tip").unwrap();
    forward_kinematics(&m, &mut data, &[0.0; 5]).unwrap();
    // At q = 0 the shoulder_pitch joint is 0.4 m above the base.
    let pitch = frame_placement(&m, &data, m.frame_id("shoulder_pitch").unwrap()).unwrap();
    assert_vec(&pitch.translation, &Vector3::new(0.0, 0.0, 0.4), 0.0, "shoulder_pitch at q = 0");
    for q in [[0.0; 5], [0.7, -0.4, 1.3, 2.1, 0.06], [-2.5, 1.1, -3.7, -0.3, 0.1]] {
        forward_kinematics(&m, &mut data, &q).unwrap();
        let got = frame_placement(&m, &data, tip).unwrap();
        let h = tip_by_hand(&q);
        let r: Matrix3<f64> = h.fixed_view::<3, 3>(0, 0).into();
        let t: Vector3<f64> = h.fixed_view::<3, 1>(0, 3).into();
        assert_mat(&got.rotation, &r, 1e-14, "tip rotation");
        assert_vec(&got.translation, &t, 1e-14, "tip position");
    }
}

#[test]
fn free_flyer_root() {
    let m = model_from_urdf_file(ARM, RootJoint::FreeFlyer).unwrap();
    assert!(m.has_floating_base());
    assert_eq!((m.nq, m.nv), (12, 11));
    assert_eq!(m.bodies[0].joint_name, "root_joint");
    let root = &m.frames[m.frame_id("root_joint").unwrap()];
    assert_eq!((root.body, root.placement), (0, Se3::identity()));
    let fixed = arm();
    assert_eq!(
        m.bodies[1..],
        fixed.bodies[1..]
            .iter()
            .map(|b| {
                let mut b = b.clone();
                b.idx_q += 7;
                b.idx_v += 6;
                b
            })
            .collect::<Vec<_>>()[..]
    );
}

fn link(name: &str) -> String {
    format!(
        r#"<link name="{name}"><inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>"#
    )
}
fn joint(name: &str, kind: &str, parent: &str, child: &str, extra: &str) -> String {
    format!(r#"<joint name="{name}" type="{kind}"><parent link="{parent}"/><child link="{child}"/>{extra}</joint>"#)
}
fn robot(parts: &[String]) -> String {
    format!(r#"<robot name="r">{}</robot>"#, parts.concat())
}

#[test]
fn children_are_visited_depth_first_in_joint_name_order() {
    let lim = r#"<limit lower="-1" upper="1" effort="1" velocity="1"/>"#;
    let urdf = robot(&[
        link("root"),
        link("p"),
        link("q"),
        link("p_child"),
        joint("z_joint", "revolute", "root", "p", lim),
        joint("p_child_joint", "revolute", "p", "p_child", lim),
        joint("a_joint", "revolute", "root", "q", lim),
    ]);
    let m = model_from_urdf_str(&urdf, RootJoint::Fixed).unwrap();
    let bodies: Vec<&str> = m.bodies.iter().map(|b| b.name.as_str()).collect();
    assert_eq!(bodies, ["root", "q", "p", "p_child"]);
}

#[test]
fn limit_conventions() {
    let urdf = robot(&[
        link("a"),
        link("b"),
        link("c"),
        link("d"),
        joint("none", "revolute", "a", "b", ""),
        joint("zeros", "prismatic", "b", "c", r#"<limit lower="0" upper="0" effort="0" velocity="0"/>"#),
        joint("cont", "continuous", "c", "d", r#"<limit lower="-1" upper="1" effort="5" velocity="0"/>"#),
    ]);
    let m = model_from_urdf_str(&urdf, RootJoint::Fixed).unwrap();
    let inf = f64::INFINITY;
    for (i, effort) in [(1, inf), (2, inf), (3, 5.0)] {
        let l = m.bodies[i].limits;
        assert_eq!((l.lower, l.upper, l.velocity, l.effort), (-inf, inf, inf, effort), "body {i}");
    }
}

#[test]
fn joint_named_like_its_child_link_has_one_frame() {
    let urdf = robot(&[
        link("a"),
        link("b"),
        link("c"),
        joint("b", "continuous", "a", "b", ""),
        joint("c", "fixed", "b", "c", ""),
    ]);
    let m = model_from_urdf_str(&urdf, RootJoint::Fixed).unwrap();
    assert_eq!(m.bodies[1].joint_name, "b");
    let names: Vec<&str> = m.frames.iter().map(|f| f.name.as_str()).collect();
    assert_eq!(names, ["a", "b", "c"]);
}

#[test]
fn link_without_inertial_is_massless_and_single_link_robot_loads() {
    let urdf = robot(&["<link name=\"solo\"/>".to_string()]);
    let m = model_from_urdf_str(&urdf, RootJoint::FreeFlyer).unwrap();
    assert_eq!((m.nq, m.nv, m.bodies.len()), (7, 6, 1));
    assert_eq!(m.bodies[0].inertia, ocp_models::multibody::SpatialInertia::zero());
}
