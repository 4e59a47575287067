//! Malformed URDFs give typed errors whose messages name the culprit (joint, link, element), and
//! never a panic.

use ocp_models::multibody::urdf::{model_from_urdf_file, model_from_urdf_str, RootJoint, UrdfError};

const INERTIAL: &str =
    r#"<inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>"#;
const LIMIT: &str = r#"<limit lower="-1" upper="1" effort="1" velocity="1"/>"#;

fn link(name: &str) -> String {
    format!(r#"<link name="{name}">{INERTIAL}</link>"#)
}
fn joint(name: &str, kind: &str, parent: &str, child: &str) -> String {
    format!(r#"<joint name="{name}" type="{kind}"><parent link="{parent}"/><child link="{child}"/>{LIMIT}</joint>"#)
}
fn robot(parts: &[String]) -> String {
    format!(r#"<robot name="r">{}</robot>"#, parts.concat())
}

/// Loads `urdf` (both roots), expects an error, and checks its message mentions every `needle`.
fn error(urdf: &str, needles: &[&str]) -> UrdfError {
    let e = model_from_urdf_str(urdf, RootJoint::Fixed).expect_err("the URDF should be rejected");
    assert_eq!(model_from_urdf_str(urdf, RootJoint::FreeFlyer).unwrap_err(), e);
    let msg = e.to_string();
    println!("{msg}");
    for n in needles {
        assert!(msg.contains(n), "message `{msg}` should name `{n}`");
    }
    e
}

#[test]
fn unknown_joint_type() {
    let urdf = robot(&[link("a"), link("b"), joint("knee", "hinge", "a", "b")]);
    let e = error(&urdf, &["`knee`", "`hinge`"]);
    assert_eq!(e, UrdfError::UnknownJointType { joint: "knee".into(), kind: "hinge".into() });
}

#[test]
fn floating_planar_and_spherical_joints_are_unsupported() {
    for kind in ["floating", "planar", "spherical"] {
        let urdf = robot(&[link("a"), link("b"), joint("free", kind, "a", "b")]);
        let e = error(&urdf, &["`free`", kind]);
        assert!(matches!(e, UrdfError::UnsupportedJointType { .. }));
    }
}

#[test]
fn cycle() {
    let urdf = robot(&[
        link("root"),
        link("a"),
        link("b"),
        joint("ra", "revolute", "root", "a"),
        joint("ab", "revolute", "a", "b"),
        joint("b_back", "revolute", "b", "root"),
    ]);
    let e = error(&urdf, &["cycle", "`root`", "`a`", "`b`"]);
    assert!(matches!(e, UrdfError::Cycle { .. }));
    // A cycle away from the root link, and a joint onto its own parent.
    let urdf = robot(&[
        link("root"),
        link("a"),
        link("b"),
        joint("ab", "revolute", "a", "b"),
        joint("ba", "revolute", "b", "a"),
    ]);
    assert_eq!(
        error(&urdf, &["`a` → `b` → `a`"]),
        UrdfError::Cycle { links: vec!["a".into(), "b".into(), "a".into()] }
    );
    let urdf = robot(&[link("root"), link("a"), joint("aa", "fixed", "a", "a")]);
    error(&urdf, &["`a` → `a`"]);
}

#[test]
fn missing_parent_and_child_links() {
    let urdf = robot(&[link("a"), link("b"), joint("j1", "revolute", "a", "b"), joint("j2", "revolute", "arm", "c")]);
    let e = error(&urdf, &["`j2`", "`arm`", "parent"]);
    assert_eq!(e, UrdfError::MissingParent { joint: "j2".into(), link: "arm".into() });
    let urdf = robot(&[link("a"), joint("j1", "fixed", "a", "hand")]);
    assert_eq!(
        error(&urdf, &["`j1`", "`hand`", "child"]),
        UrdfError::MissingChild { joint: "j1".into(), link: "hand".into() }
    );
}

#[test]
fn two_roots_and_no_root() {
    let urdf = robot(&[link("a"), link("b"), link("c"), joint("ab", "revolute", "a", "b")]);
    let e = error(&urdf, &["`a`", "`c`", "root"]);
    assert_eq!(e, UrdfError::MultipleRoots { links: vec!["a".into(), "c".into()] });
    assert_eq!(error(r#"<robot name="empty"/>"#, &["no link"]), UrdfError::NoRoot);
}

#[test]
fn a_link_with_two_parents() {
    let urdf =
        robot(&[link("a"), link("b"), link("c"), joint("ac", "revolute", "a", "c"), joint("bc", "fixed", "b", "c")]);
    error(&urdf, &["`c`", "`ac`", "`bc`"]);
}

#[test]
fn duplicate_clashing_and_reserved_names() {
    let urdf = robot(&[link("a"), link("a")]);
    assert_eq!(error(&urdf, &["link", "`a`", "twice"]), UrdfError::DuplicateName { kind: "link", name: "a".into() });
    let urdf =
        robot(&[link("a"), link("b"), link("c"), joint("j", "revolute", "a", "b"), joint("j", "revolute", "b", "c")]);
    error(&urdf, &["joint", "`j`", "twice"]);
    let urdf =
        robot(&[link("a"), link("b"), link("c"), joint("c", "revolute", "a", "b"), joint("bc", "fixed", "b", "c")]);
    error(&urdf, &["joint `c`", "link `c`", "`b`"]);
    let urdf = robot(&[link("a"), link("b"), joint("root_joint", "revolute", "a", "b")]);
    assert_eq!(error(&urdf, &["root_joint", "reserved"]), UrdfError::ReservedName { kind: "joint" });
}

fn with_inertia(mass: &str, tensor: &str) -> String {
    format!(
        r#"<robot name="r"><link name="base"/><link name="thigh"><inertial><mass value="{mass}"/><inertia {tensor}/></inertial></link>{}</robot>"#,
        joint("hip", "revolute", "base", "thigh")
    )
}

#[test]
fn non_positive_definite_inertias() {
    let zero = r#"ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0""#;
    let indefinite = r#"ixx="1" ixy="2" ixz="0" iyy="1" iyz="0" izz="1""#;
    let triangle = r#"ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="3""#;
    let ok = r#"ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1""#;
    for (mass, tensor) in [("2", zero), ("2", indefinite), ("2", triangle), ("-1", ok), ("nan", ok)] {
        let e = error(&with_inertia(mass, tensor), &["`thigh`", "positive definite"]);
        assert!(matches!(e, UrdfError::NotPositiveDefinite { .. }));
    }
    // A massless link may have no rotational inertia.
    model_from_urdf_str(&with_inertia("0", zero), RootJoint::Fixed).unwrap();
}

#[test]
fn malformed_xml() {
    let cases: [(&str, &[&str]); 6] = [
        (
            r#"<robot name="r"><link name="a"><inertial></link></robot>"#,
            &["</link>", "<inertial>", "<link name=\"a\">"],
        ),
        (r#"<robot name="r"><link name="a">"#, &["<link name=\"a\">", "not closed"]),
        (r#"<robot name="r"><link name="a"/><joint name="j" type=revolute></joint></robot>"#, &["line 1"]),
        ("", &["no <robot>"]),
        (r#"<urdf name="r"/>"#, &["<urdf>", "<robot>"]),
        (r#"<robot name="r"><link name="a"/><joint name="j"><parent link="a"/></joint></robot>"#, &["`j`", "type"]),
    ];
    for (urdf, needles) in cases {
        assert!(matches!(error(urdf, needles), UrdfError::Parse(_)));
    }
}

#[test]
fn unreadable_values_name_their_element() {
    let bad_mass = r#"<robot name="r"><link name="base"><inertial><mass value="heavy"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link></robot>"#;
    error(bad_mass, &["link `base`", "heavy"]);
    let no_mass = r#"<robot name="r"><link name="base"><inertial><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link></robot>"#;
    error(no_mass, &["link `base`", "<mass>"]);
    let no_parent = r#"<robot name="r"><link name="a"/><link name="b"/><joint name="j" type="fixed"><child link="b"/></joint></robot>"#;
    error(no_parent, &["joint `j`", "<parent>"]);
    let bad_origin = r#"<robot name="r"><link name="a"/><link name="b"/><joint name="j" type="fixed"><origin xyz="0 0"/><parent link="a"/><child link="b"/></joint></robot>"#;
    error(bad_origin, &["joint `j`", "xyz"]);
    let no_velocity = r#"<robot name="r"><link name="a"/><link name="b"/><joint name="j" type="revolute"><parent link="a"/><child link="b"/><limit lower="0" upper="1" effort="1"/></joint></robot>"#;
    error(no_velocity, &["joint `j`", "velocity"]);
    let no_geometry = r#"<robot name="r"><link name="base"><visual><origin xyz="0 0 0"/></visual></link></robot>"#;
    error(no_geometry, &["link `base`", "<visual>", "<geometry>"]);
    let bad_box = r#"<robot name="r"><link name="base"><collision><geometry><box size="1 1"/></geometry></collision></link></robot>"#;
    error(bad_box, &["link `base`", "<collision>", "size"]);
}

#[test]
fn deep_nesting_is_refused() {
    let urdf =
        format!(r#"<robot name="r"><link name="a">{}{}</link></robot>"#, "<x>".repeat(100_000), "</x>".repeat(100_000));
    error(&urdf, &["nested deeper", "<robot name=\"r\">"]);
}

#[test]
fn invalid_values_name_their_joint() {
    let j = |limit: &str, axis: &str| {
        format!(
            r#"<robot name="r">{}{}<joint name="knee" type="revolute"><parent link="a"/><child link="b"/>{limit}{axis}</joint></robot>"#,
            link("a"),
            link("b")
        )
    };
    let cases = [
        (j(r#"<limit lower="1" upper="-1" effort="1" velocity="1"/>"#, ""), "position limits"),
        (j(r#"<limit lower="0" upper="1" effort="1" velocity="-2"/>"#, ""), "velocity"),
        (j(r#"<limit lower="0" upper="1" effort="-1" velocity="1"/>"#, ""), "effort"),
        (j(LIMIT, r#"<axis xyz="0 0 0"/>"#), "zero axis"),
    ];
    for (urdf, what) in cases {
        let e = error(&urdf, &["joint `knee`", what]);
        assert!(matches!(e, UrdfError::Model { .. }));
    }
}

#[test]
fn missing_file() {
    let e = model_from_urdf_file("/nonexistent/robot.urdf", RootJoint::Fixed).unwrap_err();
    assert!(e.to_string().contains("/nonexistent/robot.urdf"), "{e}");
    assert!(matches!(e, UrdfError::Io { .. }));
}
