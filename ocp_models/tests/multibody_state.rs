//! The multibody state manifold through the public checker (Jacobians of `diff` and `integrate`
//! against central differences, transport, identities) at random points, covering the SE(3)
//! branches: rotations of the base difference and step below and above the series threshold
//! θ = 0.5, near θ = π, and zero; plus Pinocchio's values of `log6` and `Jexp6` at a known twist.

use std::sync::Arc;

use approx::assert_relative_eq;
use nalgebra::{Matrix3, Vector3};
use ocp_core::{check_state, CheckOptions, StateManifold};
use ocp_models::multibody::{
    exp3, jexp6, jlog6, log6, write_base, JointLimits, JointSpec, JointType, Model, ModelBuilder, Motion,
    MultibodyState, Se3, SpatialInertia,
};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn model(fixed: bool) -> Model {
    let body = SpatialInertia::new(1.0, Vector3::zeros(), Matrix3::identity() * 0.01).unwrap();
    let mut b = if fixed { ModelBuilder::fixed_base("m", "base", body) } else { ModelBuilder::new("m", "base", body) };
    b.add_joint(JointSpec {
        joint_name: "j1",
        body_name: "l1",
        parent: "base",
        placement: Se3::from_translation(Vector3::new(0.1, 0.0, 0.0)),
        joint: JointType::Revolute { axis: Vector3::z() },
        inertia: body,
        limits: JointLimits { lower: -1.0, upper: 1.0, ..JointLimits::UNBOUNDED },
    })
    .unwrap();
    b.add_joint(JointSpec {
        joint_name: "j2",
        body_name: "l2",
        parent: "l1",
        placement: Se3::from_translation(Vector3::new(0.1, 0.0, 0.0)),
        joint: JointType::Prismatic { axis: Vector3::x() },
        inertia: body,
        limits: JointLimits::UNBOUNDED,
    })
    .unwrap();
    b.build()
}

/// `x` with its base rotated from `x_ref`'s by an angle `angle` about a random axis.
fn rotated_from(state: &MultibodyState, x_ref: &[f64], angle: f64, rng: &mut ChaCha8Rng) -> Vec<f64> {
    let mut x = state.random(rng).as_slice().to_vec();
    let axis = Vector3::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0), 0.3).normalize();
    let q = nalgebra::UnitQuaternion::new_normalize(nalgebra::Quaternion::new(x_ref[6], x_ref[3], x_ref[4], x_ref[5]));
    let r = q.to_rotation_matrix().into_inner() * exp3(&(axis * angle));
    write_base(&Se3::new(r, Vector3::new(x[0], x[1], x[2])), &mut x);
    x
}

#[test]
fn floating_base_state_passes_the_checker_on_every_branch() {
    let state = MultibodyState::new(Arc::new(model(false)));
    assert_eq!((state.nx(), state.ndx()), (17, 16));
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let opt = CheckOptions::default();
    // Relative rotation of x1 against x0, and the rotation of the step dx.
    for (angle, step) in [(0.0, 0.0), (1e-6, 1e-7), (0.2, 0.3), (0.49, 0.51), (1.3, 2.0), (3.1, 3.0), (2.5, 0.01)] {
        for _ in 0..3 {
            let x0 = state.random(&mut rng).as_slice().to_vec();
            let x1 = rotated_from(&state, &x0, angle, &mut rng);
            let mut dx: Vec<f64> = (0..state.ndx()).map(|_| rng.random_range(-1.0..1.0)).collect();
            let w = Vector3::new(dx[3], dx[4], dx[5]).normalize() * step;
            dx[3..6].copy_from_slice(w.as_slice());
            let report = check_state(&state, &x0, &x1, &dx, &opt).unwrap();
            assert!(report.passed(), "angle {angle}, step {step}: {report:?}");
        }
    }
}

#[test]
fn fixed_base_state_is_a_vector_space() {
    let state = MultibodyState::new(Arc::new(model(true)));
    assert!(state.is_vector_space());
    assert_eq!((state.nx(), state.ndx()), (4, 4));
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    for _ in 0..20 {
        let (x0, x1, dx) = (state.random(&mut rng), state.random(&mut rng), state.random(&mut rng));
        let report =
            check_state(&state, x0.as_slice(), x1.as_slice(), dx.as_slice(), &CheckOptions::default()).unwrap();
        assert!(report.passed(), "{report:?}");
        for (k, b) in state.model().bodies[1..].iter().enumerate() {
            assert!(
                x0[k] >= b.limits.lower.max(-std::f64::consts::PI) && x0[k] <= b.limits.upper.min(std::f64::consts::PI)
            );
        }
    }
}

#[test]
fn se3_tangent_maps_are_consistent() {
    let mut rng = ChaCha8Rng::seed_from_u64(9);
    for scale in [1e-9, 1e-3, 0.3, 0.6, 2.0, 3.1] {
        for _ in 0..5 {
            let v = Vector3::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0));
            let w = Vector3::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0))
                .normalize()
                * scale;
            let xi = Motion::new(v, w);
            let m = Se3::exp(&xi);
            let back = log6(&m);
            assert_relative_eq!(back.linear, v, epsilon = 1e-9);
            assert_relative_eq!(back.angular, w, epsilon = 1e-12);
            let prod = jlog6(&m) * jexp6(&xi);
            assert_relative_eq!(prod, nalgebra::Matrix6::identity(), epsilon = 1e-10);
        }
    }
}

/// Values printed by Pinocchio 4.1.0 (pip `pin`): `exp6`, `Jexp6`, `log6`, `Jlog6`, and the
/// free-flyer's `difference`, `dDifference`, `integrate`, `dIntegrate` (quaternions x, y, z, w).
#[test]
fn matches_pinocchio_values() {
    let tol = 1e-14;
    let xi = Motion::new(Vector3::new(0.3, -0.2, 0.5), Vector3::new(0.4, 1.1, -0.7));
    let m = Se3::exp(&xi);
    assert_relative_eq!(m.rotation[(1, 2)], -0.6159387362363828, epsilon = tol);
    assert_relative_eq!(
        m.translation,
        Vector3::new(0.36307623343812234, -0.39380673566566393, 0.23149012020431234),
        epsilon = tol
    );
    let j = jexp6(&xi);
    let row0 = [
        0.7418793800385358,
        -0.23219637047691516,
        -0.5123775078702748,
        0.16142914896203436,
        0.23139925443986878,
        0.04560739091496552,
    ];
    let row2 = [
        0.4273495389417925,
        -0.2877729203334027,
        0.79198514744282,
        -0.05248619889082425,
        -0.04189103184264238,
        0.02096772126770283,
    ];
    let row4 = [0.0, 0.0, 0.0, 0.3658117502216731, 0.9013068217794402, 0.0539460057800763];
    for (r, row) in [(0, row0), (2, row2), (4, row4)] {
        for c in 0..6 {
            assert_relative_eq!(j[(r, c)], row[c], epsilon = tol);
        }
    }
    let rpy = nalgebra::Rotation3::from_euler_angles(0.3, -1.2, 2.9).into_inner();
    let m2 = Se3::new(rpy, Vector3::new(0.5, -0.1, 0.2));
    // θ = 3.11 is near π, where Pinocchio's log3 is accurate to ~1e-13 (exp6 of its log6 misses
    // M by 1.2e-13; of ours by 1.2e-15), so the comparison is at 1e-12.
    let l = log6(&m2);
    let expected = [
        0.11299578993524609,
        -0.4395733199886058,
        0.49132870831924846,
        1.7714677417678222,
        0.1717034146640057,
        2.5533747666702555,
    ];
    assert_relative_eq!(l.to_vector6().as_slice(), &expected[..], epsilon = 1e-12);
    let round_trip = Se3::exp(&l);
    assert_relative_eq!(round_trip.rotation, m2.rotation, epsilon = 1e-14);
    let jl = jlog6(&m2);
    let row1 = [
        1.3073736966943146,
        0.02565744334059603,
        -0.8415029451007008,
        0.17105194713134514,
        -0.35668956814250136,
        -0.15835370347309852,
    ];
    let row5 = [0.0, 0.0, 0.0, 0.3704796846022138, 0.9299647966671214, 0.6804343208803431];
    for (r, row) in [(1, row1), (5, row5)] {
        for c in 0..6 {
            assert_relative_eq!(jl[(r, c)], row[c], epsilon = 1e-12);
        }
    }

    let body = SpatialInertia::new(1.0, Vector3::zeros(), Matrix3::identity()).unwrap();
    let state = MultibodyState::new(Arc::new(ModelBuilder::new("ff", "base", body).build()));
    let mut x0 = vec![0.0; 13];
    let mut x1 = vec![0.0; 13];
    x0[..7].copy_from_slice(&[
        0.1,
        0.2,
        0.3,
        0.10760083907197167,
        0.02892915190771612,
        -0.20231989871464848,
        0.97296033947176,
    ]);
    x1[..7].copy_from_slice(&[
        -0.4,
        0.5,
        1.0,
        -0.4656952532036686,
        -0.2452805805973475,
        0.7820280298039225,
        0.3337626829446253,
    ]);
    let d = state.diff_vec(&x0, &x1);
    let expected = [
        0.08678089279147147,
        0.2497174221291073,
        1.0245653584777812,
        -1.3583907686971501,
        -0.759664534542195,
        2.4736326915571443,
    ];
    assert_relative_eq!(&d.as_slice()[..6], &expected[..], epsilon = 1e-13);
    let (j0, j1) = state.jdiff_mats(&x0, &x1);
    let d0_row3 = [0.0, 0.0, 0.0, -0.34202006501102955, -1.3382184792700302, -0.04964490035752273];
    let d1_row0 = [
        0.34202006501103,
        -1.1354142122871131,
        -0.7100196341846717,
        -0.5265811852581431,
        -0.5419568917035591,
        -0.02381684788541133,
    ];
    for c in 0..6 {
        assert_relative_eq!(j0[(3, c)], d0_row3[c], epsilon = 1e-13);
        assert_relative_eq!(j1[(0, c)], d1_row0[c], epsilon = 1e-13);
    }
    let mut dx = vec![0.0; 12];
    dx[..6].copy_from_slice(&[0.3, -0.2, 0.5, 0.4, 1.1, -0.7]);
    let y = state.integrate_vec(&x0, &dx);
    let expected = [
        0.2782043610627931,
        -0.34431015661598124,
        0.4116486954619467,
        0.35688792943757663,
        0.5144777340485013,
        -0.42247500250542486,
        0.655330862426088,
    ];
    assert_relative_eq!(&y.as_slice()[..7], &expected[..], epsilon = tol);
    let (i0, i1) = state.jintegrate_mats(&x0, &dx);
    let i0_row2 = [
        0.6697426179537203,
        -0.6159387362363828,
        0.4148063390306672,
        -0.02076979821723923,
        0.00443247595454607,
        0.04011643773118748,
    ];
    let i1_row1 = [
        0.3658117502216731,
        0.9013068217794402,
        0.0539460057800763,
        -0.1494438474968301,
        0.06538482872715155,
        0.24085848028826673,
    ];
    for c in 0..6 {
        assert_relative_eq!(i0[(2, c)], i0_row2[c], epsilon = tol);
        assert_relative_eq!(i1[(1, c)], i1_row1[c], epsilon = tol);
    }
}

#[test]
fn configuration_space_passes_the_checker() {
    use ocp_models::multibody::ConfigurationSpace;
    let space = ConfigurationSpace::new(Arc::new(model(false)));
    assert_eq!((space.nx(), space.ndx()), (9, 8));
    let mut rng = ChaCha8Rng::seed_from_u64(17);
    for _ in 0..20 {
        let (x0, x1) = (space.random(&mut rng), space.random(&mut rng));
        let dx: Vec<f64> = (0..space.ndx()).map(|_| rng.random_range(-1.0..1.0)).collect();
        let report = check_state(&space, x0.as_slice(), x1.as_slice(), &dx, &CheckOptions::default()).unwrap();
        assert!(report.passed(), "{report:?}");
    }
}
