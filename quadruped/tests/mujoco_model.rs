//! The MuJoCo backend (feature `mujoco`): the generated MJCF is the robot description (masses,
//! inertias, frames, limits, armature), and the state conventions survive the round trip.
#![cfg(feature = "mujoco")]

use nalgebra::{Matrix3, Quaternion, UnitQuaternion, Vector3};
use quadruped::robot::solo12::{q0_standing, solo12, ARMATURE, FOOT_FRAMES, FOOT_RADIUS};
use quadruped::sim::{mjcf, MujocoParams, MujocoSimulator, SimConfig, Simulator};

fn sim(config: SimConfig) -> MujocoSimulator {
    MujocoSimulator::solo12(config, MujocoParams::default()).unwrap()
}

/// Every body's mass, centre of mass and rotational inertia (MuJoCo stores the principal moments and
/// their axes: `R diag(I) Rᵀ` is compared), and every joint's limits and armature, equal the
/// description's.
#[test]
fn generated_model_has_the_description_inertias() {
    let config = SimConfig { armature: ARMATURE, ..SimConfig::default() };
    let s = sim(config);
    let (ours, m) = (solo12(), s.mj_model());
    assert_eq!(m.ffi().nbody as usize, ours.bodies.len() + 1, "world + the model's bodies");
    let mut worst: f64 = 0.0;
    for (i, b) in ours.bodies.iter().enumerate() {
        let k = i + 1; // body 0 is MuJoCo's world
        assert!((m.body_mass()[k] - b.inertia.mass).abs() < 1e-12, "{} mass", b.name);
        let ipos = Vector3::from_column_slice(&m.body_ipos()[k]);
        assert!((ipos - b.inertia.com).norm() < 1e-12, "{} com", b.name);
        let iq = m.body_iquat()[k];
        let r = UnitQuaternion::from_quaternion(Quaternion::new(iq[0], iq[1], iq[2], iq[3])).to_rotation_matrix();
        let d = m.body_inertia()[k];
        let full = r.matrix() * Matrix3::from_diagonal(&Vector3::new(d[0], d[1], d[2])) * r.matrix().transpose();
        worst = worst.max((full - b.inertia.inertia).abs().max());
        let pos = Vector3::from_column_slice(&m.body_pos()[k]);
        assert!((pos - b.placement.translation).norm() < 1e-12, "{} placement", b.name);
    }
    println!("worst rotational inertia entry difference: {worst:.2e} kg·m²");
    assert!(worst < 1e-12);
    let total: f64 = m.body_mass().iter().sum();
    assert!((total - ours.total_mass()).abs() < 1e-12);
    // Joints: limits and armature (joint 0 is the free joint).
    for (j, b) in ours.bodies.iter().skip(1).enumerate() {
        let range = m.jnt_range()[j + 1];
        assert_eq!((range[0], range[1]), (b.limits.lower, b.limits.upper), "{} range", b.joint_name);
        assert_eq!(m.dof_armature()[6 + j], ARMATURE, "{} armature", b.joint_name);
    }
    // Feet: spheres of the foot radius.
    for f in FOOT_FRAMES {
        assert!(s.mjcf().contains(&format!("<geom name=\"{f}\" type=\"sphere\" size=\"{FOOT_RADIUS:.17e}\"")));
    }
}

/// `(q, v)` set by `reset` reads back unchanged: the quaternion order and the base velocity frame
/// (MuJoCo's linear velocity is in world axes) are converted both ways.
#[test]
fn state_round_trip_and_ballistic_flight() {
    let mut s = sim(SimConfig::default());
    let mut q = q0_standing();
    q[2] = 2.0;
    let uq = UnitQuaternion::from_euler_angles(0.3, -0.2, 0.7);
    q[3..7].copy_from_slice(&[uq.i, uq.j, uq.k, uq.w]);
    let vb = Vector3::new(0.8, -0.4, 1.5);
    let mut v = [0.0; 18];
    v[..3].copy_from_slice(vb.as_slice());
    s.reset(&q, &v).unwrap();
    assert!(s.q().iter().zip(&q).all(|(a, b)| (a - b).abs() < 1e-15));
    assert_eq!(s.v(), &v);
    // Ballistic: p(t) = p₀ + R v_B t − ½gt² ẑ, with the base velocity in base axes staying R⁻¹(R v_B − g t ẑ).
    for _ in 0..200 {
        s.step(&[0.0; 12]).unwrap();
    }
    let t = 0.2;
    let vw = uq * vb;
    let p = Vector3::new(q[0], q[1], q[2]) + vw * t - Vector3::new(0.0, 0.0, 0.5 * 9.81 * t * t);
    let err = (Vector3::new(s.q()[0], s.q()[1], s.q()[2]) - p).norm();
    let vexp = uq.inverse() * (vw - Vector3::new(0.0, 0.0, 9.81 * t));
    let verr = (Vector3::new(s.v()[0], s.v()[1], s.v()[2]) - vexp).norm();
    println!("ballistic after 0.2 s: position error {err:.2e} m, base velocity error {verr:.2e} m/s");
    // Semi-implicit Euler: O(h) position error, g·h·t/2 = 9.81e-4 m at the default h = 1 ms.
    assert!(err < 1e-3 && verr < 1e-9, "{err} {verr}");
    assert!(s.contacts().iter().all(|c| !c.active && c.force.norm() == 0.0));
}

/// Bad inputs are typed errors, not panics.
#[test]
fn bad_inputs_are_errors() {
    let mut s = sim(SimConfig::default());
    assert!(s.step(&[0.0; 11]).is_err());
    assert!(s.step(&[f64::NAN; 12]).is_err());
    assert!(s.reset(&[0.0; 18], &[0.0; 18]).is_err());
    let bad = MujocoParams { solref: [-1.0, 1.0], ..MujocoParams::default() };
    assert!(MujocoSimulator::solo12(SimConfig::default(), bad).is_err());
    let no_feet = mjcf(&solo12(), &["NOPE"], &SimConfig::default(), &MujocoParams::default());
    assert!(no_feet.is_err());
}

/// A step that blows up (an absurd base force) is an error, not a MuJoCo reset in disguise: the
/// state is rolled back to the step's start and the robot counts as fallen.
#[test]
fn a_diverging_step_is_an_error_and_rolls_back() {
    let mut s = sim(SimConfig::default());
    let q = q0_standing();
    s.reset(&q, &[0.0; 18]).unwrap();
    s.apply_base_wrench(quadruped::sim::BaseWrench {
        force: Vector3::new(0.0, 0.0, 1e300),
        torque: Vector3::new(1e300, 0.0, 0.0),
        frame: quadruped::sim::WrenchFrame::World,
        start: 0.0,
        duration: 1.0,
    })
    .unwrap();
    let e = s.step(&[0.0; 12]).unwrap_err();
    assert!(matches!(e, quadruped::sim::SimError::Diverged { .. }), "{e}");
    assert_eq!(s.q(), &q);
    assert!(s.has_fallen());
}
