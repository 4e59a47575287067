//! Fixed- and floating-base trees with revolute and prismatic joints: the algorithms agree with each
//! other (CRBA against RNEA, ½vᵀMv against the body energies, frame Jacobians against finite
//! differences of forward kinematics) at random states.

use approx::assert_relative_eq;
use nalgebra::{DMatrix, Matrix3, Vector3};
use ocp_models::multibody::{
    crba, forward_dynamics, forward_kinematics, frame_jacobian, integrate, kinetic_energy, neutral, rnea, Data,
    JointLimits, JointSpec, JointType, Model, ModelBuilder, ReferenceFrame, Se3, SpatialInertia,
};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn link(mass: f64, com: [f64; 3]) -> SpatialInertia {
    let i = Matrix3::new(0.02, 0.001, 0.0, 0.001, 0.03, 0.002, 0.0, 0.002, 0.025) * mass;
    SpatialInertia::new(mass, Vector3::from(com), i).unwrap()
}

/// root → revolute z → prismatic x → revolute y (on a frame of the prismatic body) → tool frame.
fn tree(fixed: bool) -> Model {
    let mut b = if fixed {
        ModelBuilder::fixed_base("arm", "base", link(2.0, [0.0, 0.0, 0.05]))
    } else {
        ModelBuilder::new("arm", "base", link(2.0, [0.0, 0.0, 0.05]))
    };
    let rot = nalgebra::Rotation3::from_euler_angles(0.3, -0.2, 0.1).into_inner();
    b.add_joint(JointSpec {
        joint_name: "j1",
        body_name: "l1",
        parent: "base",
        placement: Se3::new(rot, Vector3::new(0.0, 0.1, 0.2)),
        joint: JointType::Revolute { axis: Vector3::z() },
        inertia: link(1.0, [0.1, 0.0, 0.02]),
        limits: JointLimits::UNBOUNDED,
    })
    .unwrap();
    b.add_joint(JointSpec {
        joint_name: "slide",
        body_name: "l2",
        parent: "l1",
        placement: Se3::from_translation(Vector3::new(0.3, 0.0, 0.0)),
        joint: JointType::Prismatic { axis: Vector3::new(1.0, 0.5, 0.0) },
        inertia: link(0.7, [0.05, 0.01, 0.0]),
        limits: JointLimits { lower: -0.2, upper: 0.2, velocity: 1.0, effort: 50.0 },
    })
    .unwrap();
    b.add_frame("mount", "l2", Se3::new(rot.transpose(), Vector3::new(0.1, 0.0, 0.05))).unwrap();
    b.add_joint(JointSpec {
        joint_name: "j3",
        body_name: "l3",
        parent: "mount",
        placement: Se3::from_translation(Vector3::new(0.0, 0.0, 0.1)),
        joint: JointType::Revolute { axis: Vector3::y() },
        inertia: link(0.4, [0.0, 0.0, -0.1]),
        limits: JointLimits::effort(5.0),
    })
    .unwrap();
    b.add_frame("tool", "l3", Se3::from_translation(Vector3::new(0.02, 0.0, -0.2))).unwrap();
    b.build()
}

fn random_state(model: &Model, rng: &mut ChaCha8Rng) -> (Vec<f64>, Vec<f64>) {
    let mut q = neutral(model);
    let dq: Vec<f64> = (0..model.nv).map(|_| rng.random_range(-1.0..1.0)).collect();
    let q0 = q.clone();
    integrate(model, &q0, &dq, 1.0, &mut q).unwrap();
    let v = (0..model.nv).map(|_| rng.random_range(-1.0..1.0)).collect();
    (q, v)
}

#[test]
fn sizes_follow_the_root_joint() {
    let fixed = tree(true);
    let floating = tree(false);
    assert_eq!((fixed.nq, fixed.nv, fixed.n_joints()), (3, 3, 3));
    assert_eq!((floating.nq, floating.nv), (10, 9));
    assert_eq!(fixed.bodies[fixed.joint_id("j3").unwrap()].idx_v, 2);
    assert_eq!(floating.bodies[floating.joint_id("j3").unwrap()].idx_q, 9);
}

#[test]
fn crba_equals_rnea_columns_and_energy() {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    for fixed in [true, false] {
        let model = tree(fixed);
        let mut data = Data::new(&model);
        for _ in 0..20 {
            let (q, v) = random_state(&model, &mut rng);
            let m = crba(&model, &mut data, &q).unwrap().clone();
            assert_relative_eq!(m, m.transpose(), epsilon = 1e-14);
            assert!(m.clone().cholesky().is_some(), "M not positive definite");
            let zero = vec![0.0; model.nv];
            let g = rnea(&model, &mut data, &q, &zero, &zero).unwrap().clone();
            for k in 0..model.nv {
                let mut e = zero.clone();
                e[k] = 1.0;
                let col = rnea(&model, &mut data, &q, &zero, &e).unwrap() - &g;
                assert_relative_eq!(col, m.column(k).into_owned(), epsilon = 1e-12);
            }
            let vv = nalgebra::DVector::from_column_slice(&v);
            let t = kinetic_energy(&model, &mut data, &q, &v).unwrap();
            assert_relative_eq!(t, 0.5 * vv.dot(&(&m * &vv)), epsilon = 1e-12);
            // Forward dynamics inverts RNEA.
            let tau: Vec<f64> = (0..model.nv).map(|_| rng.random_range(-2.0..2.0)).collect();
            let a = forward_dynamics(&model, &mut data, &q, &v, &tau).unwrap().clone();
            let back = rnea(&model, &mut data, &q, &v, a.as_slice()).unwrap();
            assert_relative_eq!(back.as_slice(), &tau[..], epsilon = 1e-10);
        }
    }
}

#[test]
fn frame_jacobian_matches_finite_differences() {
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let h = 1e-7;
    for fixed in [true, false] {
        let model = tree(fixed);
        let mut data = Data::new(&model);
        let tool = model.frame_id("tool").unwrap();
        for _ in 0..20 {
            let (q, _) = random_state(&model, &mut rng);
            forward_kinematics(&model, &mut data, &q).unwrap();
            let j = frame_jacobian(&model, &data, tool, ReferenceFrame::LocalWorldAligned).unwrap();
            let p0 = data.o_m_f[tool].translation;
            let r0 = data.o_m_f[tool].rotation;
            let mut fd = DMatrix::zeros(6, model.nv);
            let mut qp = q.clone();
            for k in 0..model.nv {
                let mut dv = vec![0.0; model.nv];
                dv[k] = h;
                integrate(&model, &q, &dv, 1.0, &mut qp).unwrap();
                forward_kinematics(&model, &mut data, &qp).unwrap();
                let dp = (data.o_m_f[tool].translation - p0) / h;
                let dr = ocp_models::multibody::log3(&(data.o_m_f[tool].rotation * r0.transpose())) / h;
                for r in 0..3 {
                    fd[(r, k)] = dp[r];
                    fd[(r + 3, k)] = dr[r];
                }
            }
            assert_relative_eq!(j, fd, epsilon = 1e-6);
        }
    }
}

#[test]
fn prismatic_joint_translates_along_its_axis() {
    let model = tree(true);
    let mut data = Data::new(&model);
    let l2 = model.body_id("l2").unwrap();
    forward_kinematics(&model, &mut data, &[0.4, 0.0, 0.0]).unwrap();
    let at_zero = data.o_m_i[l2];
    forward_kinematics(&model, &mut data, &[0.4, 0.1, 0.0]).unwrap();
    let axis = Vector3::new(1.0, 0.5, 0.0).normalize();
    assert_relative_eq!(
        data.o_m_i[l2].translation - at_zero.translation,
        at_zero.rotation * axis * 0.1,
        epsilon = 1e-15
    );
    assert_relative_eq!(data.o_m_i[l2].rotation, at_zero.rotation, epsilon = 1e-15);
}

#[test]
fn builder_rejects_bad_joints() {
    let mut b = ModelBuilder::fixed_base("arm", "base", link(1.0, [0.0; 3]));
    let spec = |joint, limits| JointSpec {
        joint_name: "j",
        body_name: "l",
        parent: "base",
        placement: Se3::identity(),
        joint,
        inertia: link(1.0, [0.0; 3]),
        limits,
    };
    let msg = |r: Result<usize, _>| format!("{}", r.unwrap_err());
    assert!(msg(b.add_joint(spec(JointType::Revolute { axis: Vector3::zeros() }, JointLimits::UNBOUNDED)))
        .contains("zero axis"));
    assert!(msg(b.add_joint(spec(JointType::FreeFlyer, JointLimits::UNBOUNDED))).contains("only the root"));
    let inverted = JointLimits { lower: 1.0, upper: -1.0, ..JointLimits::UNBOUNDED };
    assert!(msg(b.add_joint(spec(JointType::Prismatic { axis: Vector3::x() }, inverted))).contains("not an interval"));
    let mut s = spec(JointType::Revolute { axis: Vector3::x() }, JointLimits::UNBOUNDED);
    s.parent = "nowhere";
    assert!(msg(b.add_joint(s)).contains("nowhere"));
}
