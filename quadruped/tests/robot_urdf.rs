//! The built-in Solo-12 description against the reference URDF (`shared/data/solo12.urdf`), when present.
//!
//! The URDF is read by the framework's loader ([`model_from_urdf_file`] with a free-flyer root), then
//! every body (name, parent, joint, placement, axis, mass, CoM, inertia) and every frame of
//! [`solo12()`] is compared, and forward kinematics, RNEA and CRBA agree to 1e-12 at 20 random
//! states. The file is not needed at run time: if it is absent the test prints a message and returns.

use std::path::PathBuf;

use ocp_models::multibody::urdf::{model_from_urdf_file, RootJoint};
use quadruped::robot::solo12::{EFFORT_LIMIT, FOOT_FRAMES, LEG_NAMES};
use quadruped::robot::{crba, forward_kinematics, rnea, solo12, Data, JointType, Model};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

const TOL: f64 = 1e-12;

fn urdf_path() -> Option<PathBuf> {
    let candidates = [
        std::env::var("SOLO12_URDF").ok().map(PathBuf::from),
        Some(PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../shared/data/solo12.urdf")),
        Some(PathBuf::from("/work/shared/data/solo12.urdf")),
    ];
    candidates.into_iter().flatten().find(|p| p.is_file())
}

/// The URDF's model, or `None` (with a message) when the file is absent.
fn reference() -> Option<Model> {
    let Some(path) = urdf_path() else {
        println!("SKIPPED: reference solo12.urdf not found (set SOLO12_URDF); nothing compared");
        return None;
    };
    println!("comparing with {}", path.display());
    Some(model_from_urdf_file(&path, RootJoint::FreeFlyer).expect("load solo12.urdf"))
}

#[test]
fn built_in_description_matches_reference_urdf() {
    let Some(reference) = reference() else { return };
    let ours = solo12();
    assert_eq!((reference.nq, reference.nv), (ours.nq, ours.nv));
    assert_eq!(reference.bodies.len(), ours.bodies.len());
    assert!((reference.total_mass() - ours.total_mass()).abs() <= TOL);
    assert!((ours.total_mass() - 2.50000279).abs() < TOL);
    let pname = |m: &Model, p: Option<usize>| p.map(|i| m.bodies[i].name.clone());
    for (rb, ob) in reference.bodies.iter().zip(&ours.bodies) {
        assert_eq!((&rb.name, &rb.joint_name), (&ob.name, &ob.joint_name), "body order");
        assert_eq!(pname(&reference, rb.parent), pname(&ours, ob.parent), "{} parent", rb.name);
        assert_eq!((rb.idx_q, rb.idx_v), (ob.idx_q, ob.idx_v));
        match (rb.joint, ob.joint) {
            (JointType::Revolute { axis: a }, JointType::Revolute { axis: b }) => assert!((a - b).norm() <= TOL),
            (JointType::FreeFlyer, JointType::FreeFlyer) => {}
            _ => panic!("{} joint type differs", rb.name),
        }
        assert!((rb.placement.translation - ob.placement.translation).norm() <= TOL, "{} origin", rb.name);
        assert!((rb.placement.rotation - ob.placement.rotation).abs().max() <= TOL, "{} rotation", rb.name);
        let (ri, oi) = (&rb.inertia, &ob.inertia);
        assert!((ri.mass - oi.mass).abs() <= TOL, "{} mass", rb.name);
        assert!((ri.com - oi.com).norm() <= TOL, "{} com {:?} vs {:?}", rb.name, ri.com, oi.com);
        assert!((ri.inertia - oi.inertia).abs().max() <= TOL, "{} inertia", rb.name);
    }
    // Every built-in frame (links, feet) is in the URDF's model, on the same body and in the same place.
    for of in &ours.frames {
        let rf = &reference.frames[reference.frame_id(&of.name).unwrap()];
        assert_eq!(reference.bodies[rf.body].name, ours.bodies[of.body].name, "frame {}", of.name);
        assert!((rf.placement.translation - of.placement.translation).norm() <= TOL, "frame {}", of.name);
        assert!((rf.placement.rotation - of.placement.rotation).abs().max() <= TOL, "frame {}", of.name);
    }
    // The URDF's model also has a frame per joint: the 12 revolute joints, the ankles and the root.
    for leg in LEG_NAMES {
        for joint in ["HAA", "HFE", "KFE", "ANKLE"] {
            assert!(reference.frame_id(&format!("{leg}_{joint}")).is_ok(), "frame {leg}_{joint}");
        }
    }
    assert!(reference.frame_id("root_joint").is_ok());
    // The URDF lists placeholder limits (±10 rad, 1000 rad/s, 1000 N·m); the built-in model uses the
    // actuator figure and ODRI's position limits (tests/sim_joint_limits.rs).
    for b in &reference.bodies[1..] {
        let l = b.limits;
        assert_eq!((l.lower, l.upper, l.velocity, l.effort), (-10.0, 10.0, 1000.0, 1000.0), "{} limits", b.joint_name);
    }
    assert!(ours.effort_limits().all(|e| e == EFFORT_LIMIT));
}

#[test]
fn urdf_model_gives_the_same_kinematics_and_dynamics() {
    let Some(reference) = reference() else { return };
    let ours = solo12();
    let (mut dr, mut d_ours) = (Data::new(&reference), Data::new(&ours));
    let frames: Vec<(usize, usize)> =
        ours.frames.iter().enumerate().map(|(i, f)| (reference.frame_id(&f.name).unwrap(), i)).collect();
    assert!(FOOT_FRAMES.iter().all(|f| ours.frame_id(f).is_ok()));
    let mut rng = ChaCha8Rng::seed_from_u64(20);
    for _ in 0..20 {
        let mut q: Vec<f64> =
            (0..ours.nq).map(|_| rng.random_range(-std::f64::consts::PI..std::f64::consts::PI)).collect();
        let quat: Vec<f64> = (0..4).map(|_| rng.random_range(-1.0..1.0)).collect();
        let norm = quat.iter().map(|x| x * x).sum::<f64>().sqrt();
        for k in 0..4 {
            q[3 + k] = quat[k] / norm;
        }
        let v: Vec<f64> = (0..ours.nv).map(|_| rng.random_range(-3.0..3.0)).collect();
        let a: Vec<f64> = (0..ours.nv).map(|_| rng.random_range(-3.0..3.0)).collect();
        forward_kinematics(&reference, &mut dr, &q).unwrap();
        forward_kinematics(&ours, &mut d_ours, &q).unwrap();
        for &(r, o) in &frames {
            let (mr, mo) = (&dr.o_m_f[r], &d_ours.o_m_f[o]);
            assert!((mr.translation - mo.translation).norm() <= TOL, "FK of {}", ours.frames[o].name);
            assert!((mr.rotation - mo.rotation).abs().max() <= TOL, "FK of {}", ours.frames[o].name);
        }
        let tau_r = rnea(&reference, &mut dr, &q, &v, &a).unwrap().clone();
        let tau_o = rnea(&ours, &mut d_ours, &q, &v, &a).unwrap();
        assert!((&tau_r - tau_o).amax() <= TOL, "RNEA: {}", (&tau_r - tau_o).amax());
        let m_r = crba(&reference, &mut dr, &q).unwrap().clone();
        let m_o = crba(&ours, &mut d_ours, &q).unwrap();
        assert!((&m_r - m_o).amax() <= TOL, "CRBA: {}", (&m_r - m_o).amax());
    }
}
