//! Dynamics of the Solo-12 model: CRBA against RNEA, the equation of motion, energy balance, momentum.

#![allow(clippy::needless_range_loop)]

use nalgebra::{DMatrix, DVector, UnitQuaternion, Vector3};
use quadruped::robot::{
    centroidal_momentum, centroidal_momentum_matrix_into, com_jacobian_into, crba, forward_dynamics,
    generalized_gravity, integrate, kinetic_energy, nonlinear_effects, potential_energy, rnea, solo12, Data, Model,
    MultibodyError,
};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn random_state(model: &Model, rng: &mut ChaCha8Rng) -> (Vec<f64>, Vec<f64>) {
    let mut q = vec![0.0; model.nq];
    for x in q.iter_mut().take(3) {
        *x = rng.random_range(-1.0..1.0);
    }
    let uq = UnitQuaternion::from_euler_angles(
        rng.random_range(-3.0..3.0),
        rng.random_range(-1.5..1.5),
        rng.random_range(-3.0..3.0),
    );
    q[3..7].copy_from_slice(&[uq.i, uq.j, uq.k, uq.w]);
    for x in q.iter_mut().skip(7) {
        *x = rng.random_range(-2.0..2.0);
    }
    let v = (0..model.nv).map(|_| rng.random_range(-2.0..2.0)).collect();
    (q, v)
}

/// Column k of M equals RNEA(q, v, e_k) − RNEA(q, v, 0) (RNEA is affine in the acceleration).
#[test]
fn crba_columns_match_rnea_differences() {
    let model = solo12();
    let mut data = Data::new(&model);
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    for _ in 0..5 {
        let (q, v) = random_state(&model, &mut rng);
        let m = crba(&model, &mut data, &q).unwrap().clone();
        assert!((&m - m.transpose()).abs().max() < 1e-14);
        let h = nonlinear_effects(&model, &mut data, &q, &v).unwrap().clone();
        for k in 0..model.nv {
            let mut e = vec![0.0; model.nv];
            e[k] = 1.0;
            let col = rnea(&model, &mut data, &q, &v, &e).unwrap() - &h;
            assert!((col - m.column(k)).abs().max() < 1e-12, "column {k}");
        }
        // Base translational block is m·I; M is positive definite.
        let mt = model.total_mass();
        assert!((m.fixed_view::<3, 3>(0, 0) - nalgebra::Matrix3::identity() * mt).abs().max() < 1e-12);
        assert!(m.clone().cholesky().is_some());
    }
}

#[test]
fn rnea_equals_mass_matrix_times_a_plus_nle() {
    let model = solo12();
    let mut data = Data::new(&model);
    let mut rng = ChaCha8Rng::seed_from_u64(2);
    for _ in 0..5 {
        let (q, v) = random_state(&model, &mut rng);
        let a: Vec<f64> = (0..model.nv).map(|_| rng.random_range(-5.0..5.0)).collect();
        let m = crba(&model, &mut data, &q).unwrap().clone();
        let h = nonlinear_effects(&model, &mut data, &q, &v).unwrap().clone();
        let tau = rnea(&model, &mut data, &q, &v, &a).unwrap().clone();
        let expect = &m * DVector::from_column_slice(&a) + &h;
        assert!((tau - expect).abs().max() < 1e-11);
        // Forward dynamics inverts RNEA.
        let t: Vec<f64> = (0..model.nv).map(|_| rng.random_range(-2.0..2.0)).collect();
        let acc = forward_dynamics(&model, &mut data, &q, &v, &t).unwrap().clone();
        let back = rnea(&model, &mut data, &q, &v, acc.as_slice()).unwrap();
        assert!((back - DVector::from_column_slice(&t)).abs().max() < 1e-10);
    }
}

/// Generalised gravity: the base wrench that holds the robot is m·g upward (in base axes) about the CoM.
#[test]
fn generalized_gravity_holds_the_weight() {
    let model = solo12();
    let mut data = Data::new(&model);
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let (q, _) = random_state(&model, &mut rng);
    let g = generalized_gravity(&model, &mut data, &q).unwrap().clone();
    let r = quadruped::robot::root_placement(&model, &q).unwrap().rotation;
    let f = Vector3::new(g[0], g[1], g[2]);
    let expect = r.transpose() * Vector3::new(0.0, 0.0, model.total_mass() * 9.81);
    assert!((f - expect).norm() < 1e-12);
}

/// d/dt (T + V) = τ·v along the contact-free dynamics v̇ = M⁻¹(τ − h), checked by central differences
/// of the energy along (q ⊕ εv, v + εv̇).
#[test]
fn energy_balance_without_contact() {
    let model = solo12();
    let mut data = Data::new(&model);
    let mut rng = ChaCha8Rng::seed_from_u64(4);
    let eps = 1e-6;
    let (mut qp, mut qm) = (vec![0.0; model.nq], vec![0.0; model.nq]);
    for trial in 0..6 {
        let (q, v) = random_state(&model, &mut rng);
        let mut tau = vec![0.0; model.nv];
        if trial % 2 == 1 {
            for t in tau.iter_mut().skip(6) {
                *t = rng.random_range(-2.5..2.5);
            }
        }
        let a = forward_dynamics(&model, &mut data, &q, &v, &tau).unwrap().clone();
        integrate(&model, &q, &v, eps, &mut qp).unwrap();
        integrate(&model, &q, &v, -eps, &mut qm).unwrap();
        let vp: Vec<f64> = v.iter().zip(a.iter()).map(|(v, a)| v + eps * a).collect();
        let vm: Vec<f64> = v.iter().zip(a.iter()).map(|(v, a)| v - eps * a).collect();
        let e = |data: &mut Data, q: &[f64], v: &[f64]| {
            kinetic_energy(&model, data, q, v).unwrap() + potential_energy(&model, data, q).unwrap()
        };
        let de = (e(&mut data, &qp, &vp) - e(&mut data, &qm, &vm)) / (2.0 * eps);
        let power: f64 = tau.iter().zip(&v).map(|(t, v)| t * v).sum();
        assert!((de - power).abs() < 1e-6 * (1.0 + power.abs()), "trial {trial}: dE/dt {de} vs τ·v {power}");
        // T = ½ vᵀ M v.
        let m = crba(&model, &mut data, &q).unwrap().clone();
        let vv = DVector::from_column_slice(&v);
        let t = kinetic_energy(&model, &mut data, &q, &v).unwrap();
        assert!((t - 0.5 * vv.dot(&(&m * &vv))).abs() < 1e-12);
    }
}

#[test]
fn centroidal_momentum_is_consistent() {
    let model = solo12();
    let mut data = Data::new(&model);
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let (q, v) = random_state(&model, &mut rng);
    let vv = DVector::from_column_slice(&v);
    let h = centroidal_momentum(&model, &mut data, &q, &v).unwrap();
    let mut ag = DMatrix::zeros(6, model.nv);
    centroidal_momentum_matrix_into(&model, &mut data, &q, &mut ag).unwrap();
    let hv = &ag * &vv;
    let mut jc = DMatrix::zeros(3, model.nv);
    com_jacobian_into(&model, &mut data, &q, &mut jc).unwrap();
    let p = (&jc * &vv) * model.total_mass();
    for k in 0..3 {
        assert!((h.linear[k] - hv[k]).abs() < 1e-12);
        assert!((h.angular[k] - hv[k + 3]).abs() < 1e-12);
        assert!((h.linear[k] - p[k]).abs() < 1e-12);
    }
    let mut bad = DMatrix::zeros(5, model.nv);
    assert!(matches!(
        centroidal_momentum_matrix_into(&model, &mut data, &q, &mut bad),
        Err(MultibodyError::WrongSize { .. })
    ));
}
