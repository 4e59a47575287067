//! Kinematics of the Solo-12 model: published figures, Jacobians and acceleration bias against finite
//! differences of forward kinematics, CoM Jacobian, leg IK.

#![allow(clippy::needless_range_loop)]

use nalgebra::{DMatrix, UnitQuaternion, Vector3};
use quadruped::robot::{
    center_of_mass, com_jacobian_into, forward_kinematics, forward_kinematics_vel, frame_acceleration_bias,
    frame_jacobian, frame_velocity, integrate, log3, solo12, Data, LegGeometry, Model, MultibodyError, ReferenceFrame,
};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn random_state(model: &Model, rng: &mut ChaCha8Rng) -> (Vec<f64>, Vec<f64>) {
    let mut q = vec![0.0; model.nq];
    for k in 0..3 {
        q[k] = rng.random_range(-1.0..1.0);
    }
    let uq = UnitQuaternion::from_euler_angles(
        rng.random_range(-3.0..3.0),
        rng.random_range(-1.5..1.5),
        rng.random_range(-3.0..3.0),
    );
    q[3] = uq.i;
    q[4] = uq.j;
    q[5] = uq.k;
    q[6] = uq.w;
    for k in 7..model.nq {
        q[k] = rng.random_range(-2.0..2.0);
    }
    let v = (0..model.nv).map(|_| rng.random_range(-2.0..2.0)).collect();
    (q, v)
}

fn unit(nv: usize, k: usize, s: f64) -> Vec<f64> {
    let mut e = vec![0.0; nv];
    e[k] = s;
    e
}

#[test]
fn solo12_figures_match_the_reference() {
    let model = solo12();
    let mut data = Data::new(&model);
    assert_eq!((model.nq, model.nv, model.n_joints()), (19, 18, 12));
    assert!((model.total_mass() - 2.50000279).abs() < 1e-9);
    let names: Vec<&str> = model.joint_names().collect();
    assert_eq!(names[0..3], ["FL_HAA", "FL_HFE", "FL_KFE"]);
    assert_eq!(names[9..12], ["HR_HAA", "HR_HFE", "HR_KFE"]);
    // Zero pose: feet at (±0.1946, ±0.14695, −0.32).
    let q = quadruped::robot::neutral(&model);
    forward_kinematics(&model, &mut data, &q).unwrap();
    for (leg, name) in quadruped::robot::solo12::FOOT_FRAMES.iter().enumerate() {
        let sx = if leg < 2 { 1.0 } else { -1.0 };
        let sy = if leg % 2 == 0 { 1.0 } else { -1.0 };
        let p = data.o_m_f[model.frame_id(name).unwrap()].translation;
        assert!((p - Vector3::new(0.1946 * sx, 0.14695 * sy, -0.32)).norm() < 1e-12, "{name}: {p:?}");
    }
    // Nominal pose: feet at z = −0.222946, CoM offset (0, 0, −0.024035) (pinocchio figures).
    let mut q0 = quadruped::robot::solo12::q0_standing().to_vec();
    q0[2] = 0.0;
    forward_kinematics(&model, &mut data, &q0).unwrap();
    for name in quadruped::robot::solo12::FOOT_FRAMES {
        let p = data.o_m_f[model.frame_id(name).unwrap()].translation;
        assert!(
            (p.z + 0.222946).abs() < 1e-6 && (p.y.abs() - 0.14695).abs() < 1e-12 && (p.x.abs() - 0.1946).abs() < 1e-9
        );
    }
    let c = center_of_mass(&model, &mut data, &q0).unwrap();
    assert!((c - Vector3::new(0.0, 0.0, -0.024035)).norm() < 2e-6, "com {c:?}");
}

/// Central differences of frame placements along each tangent direction `e_k` of the configuration
/// manifold, compared with the analytic Jacobian columns (local and world-aligned).
#[test]
fn frame_jacobians_match_finite_differences_of_fk() {
    let model = solo12();
    let mut data = Data::new(&model);
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let frames = ["FL_FOOT", "FR_FOOT", "HL_FOOT", "HR_FOOT", "HR_UPPER_LEG", "base_link"];
    let eps = 1e-6;
    let (mut qp, mut qm) = (vec![0.0; model.nq], vec![0.0; model.nq]);
    for _ in 0..5 {
        let (q, _) = random_state(&model, &mut rng);
        forward_kinematics(&model, &mut data, &q).unwrap();
        for name in frames {
            let f = model.frame_id(name).unwrap();
            let jw = frame_jacobian(&model, &data, f, ReferenceFrame::LocalWorldAligned).unwrap();
            let jl = frame_jacobian(&model, &data, f, ReferenceFrame::Local).unwrap();
            let r0 = data.o_m_f[f].rotation;
            for k in 0..model.nv {
                integrate(&model, &q, &unit(model.nv, k, 1.0), eps, &mut qp).unwrap();
                integrate(&model, &q, &unit(model.nv, k, 1.0), -eps, &mut qm).unwrap();
                forward_kinematics(&model, &mut data, &qp).unwrap();
                let mp = data.o_m_f[f];
                forward_kinematics(&model, &mut data, &qm).unwrap();
                let mm = data.o_m_f[f];
                let dp = (mp.translation - mm.translation) / (2.0 * eps);
                let dw_world = log3(&(mp.rotation * mm.rotation.transpose())) / (2.0 * eps);
                let dw_local = log3(&(mm.rotation.transpose() * mp.rotation)) / (2.0 * eps);
                let dp_local = r0.transpose() * dp;
                for r in 0..3 {
                    assert!((jw[(r, k)] - dp[r]).abs() < 1e-7, "{name} col {k} lin world");
                    assert!((jw[(r + 3, k)] - dw_world[r]).abs() < 1e-7, "{name} col {k} ang world");
                    assert!((jl[(r, k)] - dp_local[r]).abs() < 1e-7, "{name} col {k} lin local");
                    assert!((jl[(r + 3, k)] - dw_local[r]).abs() < 1e-7, "{name} col {k} ang local");
                }
            }
            forward_kinematics(&model, &mut data, &q).unwrap();
        }
    }
}

#[test]
fn frame_velocity_is_jacobian_times_v() {
    let model = solo12();
    let mut data = Data::new(&model);
    let mut rng = ChaCha8Rng::seed_from_u64(8);
    let (q, v) = random_state(&model, &mut rng);
    forward_kinematics_vel(&model, &mut data, &q, &v).unwrap();
    let vv = nalgebra::DVector::from_column_slice(&v);
    for rf in [ReferenceFrame::Local, ReferenceFrame::LocalWorldAligned] {
        for name in quadruped::robot::solo12::FOOT_FRAMES {
            let f = model.frame_id(name).unwrap();
            let jv = frame_jacobian(&model, &data, f, rf).unwrap() * &vv;
            let m = frame_velocity(&model, &data, f, rf).unwrap().to_vector6();
            assert!((jv - nalgebra::DVector::from_column_slice(m.as_slice())).norm() < 1e-12);
        }
    }
}

/// The classical acceleration bias `J̇v` equals `d/dt (J(q) v)` along `q(t) = q ⊕ t·v` with constant `v`.
#[test]
fn foot_acceleration_bias_matches_finite_difference() {
    let model = solo12();
    let mut data = Data::new(&model);
    let mut rng = ChaCha8Rng::seed_from_u64(9);
    let eps = 1e-6;
    let (mut qp, mut qm) = (vec![0.0; model.nq], vec![0.0; model.nq]);
    for _ in 0..5 {
        let (q, v) = random_state(&model, &mut rng);
        let vv = nalgebra::DVector::from_column_slice(&v);
        integrate(&model, &q, &v, eps, &mut qp).unwrap();
        integrate(&model, &q, &v, -eps, &mut qm).unwrap();
        for name in quadruped::robot::solo12::FOOT_FRAMES {
            let f = model.frame_id(name).unwrap();
            forward_kinematics(&model, &mut data, &qp).unwrap();
            let vp = frame_jacobian(&model, &data, f, ReferenceFrame::LocalWorldAligned).unwrap() * &vv;
            forward_kinematics(&model, &mut data, &qm).unwrap();
            let vm = frame_jacobian(&model, &data, f, ReferenceFrame::LocalWorldAligned).unwrap() * &vv;
            let fd = (vp - vm) / (2.0 * eps);
            let bw = frame_acceleration_bias(&model, &mut data, &q, &v, f, ReferenceFrame::LocalWorldAligned).unwrap();
            let bl = frame_acceleration_bias(&model, &mut data, &q, &v, f, ReferenceFrame::Local).unwrap();
            let r = data.o_m_f[f].rotation;
            for k in 0..3 {
                assert!((bw.linear[k] - fd[k]).abs() < 1e-6 * (1.0 + fd[k].abs()), "{name} lin {k}");
                assert!((bw.angular[k] - fd[k + 3]).abs() < 1e-6 * (1.0 + fd[k + 3].abs()), "{name} ang {k}");
            }
            assert!((r * bl.linear - bw.linear).norm() < 1e-10);
        }
    }
}

#[test]
fn com_jacobian_matches_finite_differences() {
    let model = solo12();
    let mut data = Data::new(&model);
    let mut rng = ChaCha8Rng::seed_from_u64(10);
    let (q, _) = random_state(&model, &mut rng);
    let mut jc = DMatrix::zeros(3, model.nv);
    com_jacobian_into(&model, &mut data, &q, &mut jc).unwrap();
    let eps = 1e-6;
    let (mut qp, mut qm) = (vec![0.0; model.nq], vec![0.0; model.nq]);
    for k in 0..model.nv {
        integrate(&model, &q, &unit(model.nv, k, 1.0), eps, &mut qp).unwrap();
        integrate(&model, &q, &unit(model.nv, k, 1.0), -eps, &mut qm).unwrap();
        let d = (center_of_mass(&model, &mut data, &qp).unwrap() - center_of_mass(&model, &mut data, &qm).unwrap())
            / (2.0 * eps);
        for r in 0..3 {
            assert!((jc[(r, k)] - d[r]).abs() < 1e-8, "col {k}");
        }
    }
}

#[test]
fn leg_ik_inverts_the_model_fk() {
    let model = solo12();
    let mut data = Data::new(&model);
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    for _ in 0..50 {
        let mut q = quadruped::robot::neutral(&model);
        let mut joints = [[0.0; 3]; 4];
        for (leg, j) in joints.iter_mut().enumerate() {
            let knee = if leg < 2 { -1.0 } else { 1.0 };
            *j = [rng.random_range(-0.8..0.8), rng.random_range(-1.5..1.5), knee * rng.random_range(0.2..2.8)];
            q[7 + 3 * leg..10 + 3 * leg].copy_from_slice(j);
        }
        forward_kinematics(&model, &mut data, &q).unwrap();
        for (leg, name) in quadruped::robot::solo12::FOOT_FRAMES.iter().enumerate() {
            let geo = LegGeometry::solo12(leg).unwrap();
            let p = data.o_m_f[model.frame_id(name).unwrap()].translation;
            assert!((geo.foot_position(&joints[leg]) - p).norm() < 1e-12);
            let sol = geo.inverse(&p).unwrap();
            // The foot-below-hip branch: compare positions, and angles when the foot is below the hip.
            assert!((geo.foot_position(&sol) - p).norm() < 1e-10, "leg {leg}");
            let below = {
                let d = p - geo.hip;
                let z2 = d.y * d.y + d.z * d.z - geo.lateral * geo.lateral;
                let (s, c) = joints[leg][0].sin_cos();
                // shoulder-frame z of the foot
                -s * d.y + c * d.z < 0.0 && z2 > 0.0
            };
            if below {
                for k in 0..3 {
                    assert!(
                        (sol[k] - joints[leg][k]).abs() < 1e-9,
                        "leg {leg} joint {k}: {sol:?} vs {:?}",
                        joints[leg]
                    );
                }
            }
        }
    }
    let geo = LegGeometry::solo12(0).unwrap();
    assert!(matches!(geo.inverse(&Vector3::new(0.6, 0.1, -0.2)), Err(MultibodyError::Unreachable(_))));
    assert!(matches!(geo.inverse(&Vector3::new(f64::NAN, 0.1, -0.2)), Err(MultibodyError::NonFinite { .. })));
    assert!(LegGeometry::solo12(4).is_err());
}

#[test]
fn bad_inputs_are_typed_errors() {
    let model = solo12();
    let mut data = Data::new(&model);
    let mut q = quadruped::robot::neutral(&model);
    assert!(matches!(forward_kinematics(&model, &mut data, &q[..5]), Err(MultibodyError::WrongSize { .. })));
    q[8] = f64::NAN;
    assert!(matches!(forward_kinematics(&model, &mut data, &q), Err(MultibodyError::NonFinite { .. })));
    q[8] = 0.0;
    q[6] = 2.0;
    assert!(matches!(forward_kinematics(&model, &mut data, &q), Err(MultibodyError::BadQuaternion { .. })));
    assert!(matches!(model.frame_id("nope"), Err(MultibodyError::UnknownName(_))));
    q[6] = 1.0;
    forward_kinematics(&model, &mut data, &q).unwrap();
    assert!(frame_jacobian(&model, &data, 999, ReferenceFrame::Local).is_err());
    let v = vec![0.0; 3];
    assert!(forward_kinematics_vel(&model, &mut data, &q, &v).is_err());
}
