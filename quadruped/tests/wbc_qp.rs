//! The WBC's QP layers: the Goldfarb–Idnani solver against clarabel on random QPs, the null-space
//! elimination, the inverse-dynamics QP on a standing case with a known solution, and the whole
//! controller on random states (finite torques within the limits, typed errors).

use approx::assert_abs_diff_eq;
use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSettings, DefaultSolver, IPSolver, SolverStatus, SupportedConeT};
use nalgebra::{DMatrix, DVector, UnitQuaternion, Vector3};
use quadruped::robot::solo12::{q0_standing, FOOT_FRAMES, FOOT_RADIUS};
use quadruped::robot::{
    crba, forward_kinematics, frame_jacobian, nonlinear_effects, rnea, shifted_point_jacobian, solo12, Data,
    ReferenceFrame,
};
use quadruped::wbc::{
    BaseReference, DenseQp, ForceLimits, InverseDynamicsQp, NullSpace, SwingSample, WbcError, WbcInput, WbcSettings,
    WholeBodyController,
};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Reference: clarabel on `min ½xᵀHx + gᵀx s.t. Cx ≥ d` (dense data, row-major).
fn clarabel_qp(n: usize, m: usize, h: &[f64], g: &[f64], c: &[f64], d: &[f64]) -> Option<Vec<f64>> {
    let (mut pi, mut pj, mut pv) = (vec![], vec![], vec![]);
    for j in 0..n {
        for i in 0..=j {
            pi.push(i);
            pj.push(j);
            pv.push(h[i * n + j]);
        }
    }
    let p = CscMatrix::new_from_triplets(n, n, pi, pj, pv);
    let (mut ai, mut aj, mut av) = (vec![], vec![], vec![]);
    for i in 0..m {
        for j in 0..n {
            ai.push(i);
            aj.push(j);
            av.push(-c[i * n + j]);
        }
    }
    let a = CscMatrix::new_from_triplets(m, n, ai, aj, av);
    let b: Vec<f64> = d.iter().map(|x| -x).collect();
    let settings = DefaultSettings {
        verbose: false,
        tol_gap_abs: 1e-11,
        tol_gap_rel: 1e-11,
        tol_feas: 1e-11,
        ..DefaultSettings::default()
    };
    let cones = [SupportedConeT::NonnegativeConeT(m)];
    let mut solver = DefaultSolver::new(&p, g, &a, &b, &cones, settings).ok()?;
    solver.solve();
    (solver.solution.status == SolverStatus::Solved).then(|| solver.solution.x.clone())
}

#[test]
fn dense_qp_matches_clarabel_on_random_problems() {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let mut qp = DenseQp::new(16, 40);
    let mut max_active = 0;
    for trial in 0..200 {
        let n = rng.random_range(1..=16);
        let m = rng.random_range(0..=40);
        let b = DMatrix::<f64>::from_fn(n + 2, n, |_, _| rng.random_range(-1.0..1.0));
        let hm = b.transpose() * &b + DMatrix::identity(n, n) * 0.1;
        let h: Vec<f64> = (0..n * n).map(|k| hm[(k / n, k % n)]).collect();
        let g: Vec<f64> = (0..n).map(|_| rng.random_range(-3.0..3.0)).collect();
        let c: Vec<f64> = (0..m * n).map(|_| rng.random_range(-1.0..1.0)).collect();
        // feasible by construction: x0 satisfies every row with slack
        let x0: Vec<f64> = (0..n).map(|_| rng.random_range(-0.5..0.5)).collect();
        let d: Vec<f64> =
            (0..m).map(|i| (0..n).map(|j| c[i * n + j] * x0[j]).sum::<f64>() - rng.random_range(0.0..0.5)).collect();
        let report = qp.solve(n, m, &h, &g, &c, &d).unwrap_or_else(|e| panic!("trial {trial}: {e}"));
        max_active = max_active.max(report.active);
        let x = &qp.solution()[..n];
        for i in 0..m {
            let s: f64 = (0..n).map(|j| c[i * n + j] * x[j]).sum::<f64>() - d[i];
            assert!(s > -1e-8, "trial {trial}: constraint {i} violated by {s}");
        }
        let reference = clarabel_qp(n, m, &h, &g, &c, &d).expect("clarabel solves");
        for j in 0..n {
            assert_abs_diff_eq!(x[j], reference[j], epsilon = 1e-6);
        }
    }
    assert!(max_active >= 5, "the random set should exercise active constraints ({max_active})");
}

#[test]
fn dense_qp_reports_infeasibility_and_bad_hessians() {
    let mut qp = DenseQp::new(2, 4);
    let h = [1.0, 0.0, 0.0, 1.0];
    // x0 ≥ 1 and −x0 ≥ 0
    let c = [1.0, 0.0, -1.0, 0.0];
    assert!(matches!(qp.solve(2, 2, &h, &[0.0, 0.0], &c, &[1.0, 0.0]), Err(WbcError::Infeasible { .. })));
    let bad_h = [1.0, 2.0, 2.0, 1.0];
    assert!(matches!(qp.solve(2, 0, &bad_h, &[0.0, 0.0], &[], &[]), Err(WbcError::NotConvex { .. })));
    assert!(matches!(qp.solve(3, 0, &h, &[0.0; 3], &[], &[]), Err(WbcError::WrongSize { .. })));
    assert!(matches!(qp.solve(2, 0, &[f64::NAN, 0.0, 0.0, 1.0], &[0.0; 2], &[], &[]), Err(WbcError::NonFinite { .. })));
}

#[test]
fn null_space_basis_is_orthonormal_and_particular_solution_exact() {
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let (n, m) = (30, 18);
    let mut ns = NullSpace::new(n, m);
    ns.reset(n, m).unwrap();
    let c = DMatrix::<f64>::from_fn(m, n, |_, _| rng.random_range(-1.0..1.0));
    for i in 0..m {
        ns.set_row(i, c.row(i).transpose().as_slice());
    }
    let e: Vec<f64> = (0..m).map(|_| rng.random_range(-1.0..1.0)).collect();
    ns.factor(&e).unwrap();
    assert_eq!(ns.dim(), 12);
    let xp = DVector::from_column_slice(ns.particular());
    assert!((&c * &xp - DVector::from_vec(e)).amax() < 1e-12);
    let nmat = DMatrix::from_fn(n, 12, |i, k| ns.basis(i, k));
    assert!((&c * &nmat).amax() < 1e-12);
    assert!((nmat.transpose() * &nmat - DMatrix::identity(12, 12)).amax() < 1e-12);
    // a repeated row is rank deficient
    ns.reset(n, 2).unwrap();
    ns.set_row(0, &[1.0; 30]);
    ns.set_row(1, &[1.0; 30]);
    assert!(matches!(ns.factor(&[0.0, 0.0]), Err(WbcError::RankDeficient { .. })));
}

/// Standing at q0 with four stance feet and zero task errors: the QP returns the requested forces
/// when they balance gravity exactly (least-norm static forces), accelerations ≈ 0 and the torques of
/// RNEA with those forces; with the plain m·g/4 request the forces stay within a few mN of it.
#[test]
fn standing_qp_reproduces_the_static_solution() {
    let model = solo12();
    let mut data = Data::new(&model);
    let q = q0_standing();
    let v = [0.0; 18];
    let mass = crba(&model, &mut data, &q).unwrap().clone();
    let nle = nonlinear_effects(&model, &mut data, &q, &v).unwrap().clone();
    forward_kinematics(&model, &mut data, &q).unwrap();
    let d = Vector3::new(0.0, 0.0, -FOOT_RADIUS);
    let mut jc = vec![];
    for name in FOOT_FRAMES {
        let j6 =
            frame_jacobian(&model, &data, model.frame_id(name).unwrap(), ReferenceFrame::LocalWorldAligned).unwrap();
        let mut j = DMatrix::zeros(3, 18);
        shifted_point_jacobian(&j6, &d, &mut j).unwrap();
        jc.push(j);
    }
    // least-norm forces with J_bᵀ f = h_b (base rows of the dynamics at v̇ = 0)
    let jb_t = DMatrix::from_fn(6, 12, |r, k| jc[k / 3][(k % 3, r)]);
    let hb = DVector::from_fn(6, |r, _| nle[r]);
    let f_static = jb_t.clone().pseudo_inverse(1e-12).unwrap() * &hb;
    let mg = model.total_mass() * 9.81;
    for k in 0..4 {
        assert_abs_diff_eq!(f_static[3 * k + 2], mg / 4.0, epsilon = 0.05);
    }
    let mut qp = InverseDynamicsQp::new(18).unwrap();
    for (refs, tol) in
        [(f_static.clone(), 1e-6), (DVector::from_fn(12, |k, _| if k % 3 == 2 { mg / 4.0 } else { 0.0 }), 0.05)]
    {
        qp.begin(&mass, &nle, 4).unwrap();
        for k in 0..4 {
            let fr = Vector3::new(refs[3 * k], refs[3 * k + 1], refs[3 * k + 2]);
            qp.set_contact(k, &jc[k], Vector3::zeros(), fr, 1000.0, ForceLimits::default()).unwrap();
        }
        for j in 0..12 {
            let mut row = [0.0; 18];
            row[6 + j] = 1.0;
            qp.add_acceleration_row(1.0, &row, 0.0).unwrap();
        }
        let report = qp.solve().unwrap();
        assert_eq!(report.active, 0, "no force bound is active when standing");
        for k in 0..4 {
            let f = qp.force(k);
            for i in 0..3 {
                assert_abs_diff_eq!(f[i], refs[3 * k + i], epsilon = tol);
            }
        }
        let a = qp.accelerations();
        assert!(a.iter().all(|x| x.abs() < 20.0 * tol), "accelerations {a:?}");
        // τ = RNEA(q, 0, v̇) − J_cᵀ f on the actuated rows
        let tau_rnea = rnea(&model, &mut data, &q, &v, a).unwrap().clone();
        for j in 0..12 {
            let mut t = tau_rnea[6 + j];
            for k in 0..4 {
                let f = qp.force(k);
                t -= (0..3).map(|i| jc[k][(i, 6 + j)] * f[i]).sum::<f64>();
            }
            assert_abs_diff_eq!(qp.torques()[j], t, epsilon = 1e-9);
        }
    }
}

fn random_state(rng: &mut ChaCha8Rng) -> ([f64; 19], [f64; 18]) {
    let mut q = q0_standing();
    let rot = UnitQuaternion::from_euler_angles(
        rng.random_range(-0.2..0.2),
        rng.random_range(-0.2..0.2),
        rng.random_range(-1.0..1.0),
    );
    q[2] += rng.random_range(-0.03..0.03);
    q[3] = rot.i;
    q[4] = rot.j;
    q[5] = rot.k;
    q[6] = rot.w;
    for j in 0..12 {
        q[7 + j] += rng.random_range(-0.3..0.3);
    }
    let v: [f64; 18] =
        std::array::from_fn(|k| if k < 6 { rng.random_range(-0.5..0.5) } else { rng.random_range(-3.0..3.0) });
    (q, v)
}

fn swing_ref(rng: &mut ChaCha8Rng) -> SwingSample {
    SwingSample {
        position: Vector3::new(rng.random_range(-0.3..0.3), rng.random_range(-0.3..0.3), rng.random_range(0.0..0.06)),
        velocity: Vector3::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0), rng.random_range(-0.5..0.5)),
        acceleration: Vector3::new(
            rng.random_range(-5.0..5.0),
            rng.random_range(-5.0..5.0),
            rng.random_range(-5.0..5.0),
        ),
    }
}

/// Random states, contact sets, MPC forces and swing references: every tick succeeds, torques are
/// finite and within ±2.5 N·m, QP forces satisfy the pyramid and normal bounds, swing forces are zero.
#[test]
fn torques_are_finite_and_within_limits_on_random_states() {
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let mut wbc = WholeBodyController::solo12(WbcSettings::default()).unwrap();
    let mu = 0.9 / 2f64.sqrt();
    let mut saturated = 0;
    for trial in 0..300 {
        let (q, v) = random_state(&mut rng);
        let mut contacts = [false; 4];
        for c in contacts.iter_mut() {
            *c = rng.random_bool(0.6);
        }
        let forces = std::array::from_fn(|_| {
            Vector3::new(rng.random_range(-3.0..3.0), rng.random_range(-3.0..3.0), rng.random_range(0.0..15.0))
        });
        let swing = std::array::from_fn(|_| swing_ref(&mut rng));
        let height = rng.random_bool(0.5).then_some(0.24);
        let input =
            WbcInput { q: &q, v: &v, contacts, forces, swing, base: BaseReference { roll: 0.0, pitch: 0.0, height } };
        if trial % 50 == 0 {
            wbc.reset();
        }
        let out = wbc.step(&input).unwrap_or_else(|e| panic!("trial {trial}: {e}"));
        assert!(out.tau.iter().chain(&out.tau_ff).all(|t| t.is_finite()));
        assert!(out.tau.iter().all(|t| t.abs() <= 2.5));
        saturated += out.saturated as usize;
        for k in 0..4 {
            let f = out.forces[k];
            if contacts[k] {
                assert!(f.z >= 1.0 - 1e-7 && f.z <= 25.0 + 1e-7, "trial {trial}: f_z {}", f.z);
                assert!(f.x.abs() <= mu * f.z + 1e-7 && f.y.abs() <= mu * f.z + 1e-7);
            } else {
                assert_eq!(f, Vector3::zeros());
            }
        }
    }
    println!("{saturated}/300 random ticks saturated at least one joint");
}

#[test]
fn controller_rejects_bad_inputs_with_typed_errors() {
    let mut wbc = WholeBodyController::solo12(WbcSettings::default()).unwrap();
    let q = q0_standing();
    let v = [0.0; 18];
    let swing =
        [SwingSample { position: Vector3::zeros(), velocity: Vector3::zeros(), acceleration: Vector3::zeros() }; 4];
    let forces = [Vector3::new(0.0, 0.0, 6.0); 4];
    let good = WbcInput { q: &q, v: &v, contacts: [true; 4], forces, swing, base: BaseReference::default() };
    assert!(wbc.step(&good).is_ok());
    let short = [0.0; 17];
    assert!(matches!(wbc.step(&WbcInput { v: &short, ..good }), Err(WbcError::WrongSize { .. })));
    let mut qn = q;
    qn[9] = f64::NAN;
    assert!(matches!(wbc.step(&WbcInput { q: &qn, ..good }), Err(WbcError::NonFinite { .. })));
    let mut qb = q;
    qb[6] = 2.0;
    assert!(matches!(wbc.step(&WbcInput { q: &qb, ..good }), Err(WbcError::Robot(_))));
    let mut fb = forces;
    fb[1].x = f64::INFINITY;
    assert!(matches!(wbc.step(&WbcInput { forces: fb, ..good }), Err(WbcError::NonFinite { .. })));
    let bad = WbcSettings { dt: 0.0, ..WbcSettings::default() };
    assert!(matches!(WholeBodyController::solo12(bad), Err(WbcError::InvalidParameter(_))));
    let bad =
        WbcSettings { force_limits: ForceLimits { f_min: 30.0, ..ForceLimits::default() }, ..WbcSettings::default() };
    assert!(matches!(WholeBodyController::solo12(bad), Err(WbcError::InvalidParameter(_))));
}

/// Three stance feet and one swing foot (FR): the swing leg is free, so the QP's foot acceleration
/// `J v̇ + J̇v` follows the PD reference `p̈_ref + K_p(p_ref − p) + K_d(ṗ_ref − ṗ)`, and the stance contact
/// points do not accelerate (hard equality). The leg's reaction on the base needs contact forces away
/// from the MPC's, and its joint accelerations (~30 rad/s²) cost in the posture task: with the
/// original weights the foot acceleration is within 15 % of the reference (a genuine trade-off); with
/// the force and posture weights lowered it is within 1 %.
#[test]
fn swing_foot_acceleration_follows_the_pd_reference() {
    let low = WbcSettings { force_weight: 1.0, ..WbcSettings::default() };
    let low = WbcSettings { posture: quadruped::wbc::TaskGains { weight: 1e-3, ..low.posture }, ..low };
    for (settings, tol) in [(WbcSettings::default(), 0.15), (low, 0.01)] {
        swing_case(settings, tol);
    }
}

fn swing_case(settings: WbcSettings, tol: f64) {
    let model = solo12();
    let mut data = Data::new(&model);
    let mut wbc = WholeBodyController::solo12(settings).unwrap();
    let q = q0_standing();
    let v = [0.0; 18];
    forward_kinematics(&model, &mut data, &q).unwrap();
    let fr = model.frame_id(FOOT_FRAMES[1]).unwrap();
    let p = data.o_m_f[fr].translation - Vector3::new(0.0, 0.0, FOOT_RADIUS);
    let reference = SwingSample {
        position: p + Vector3::new(0.01, 0.0, 0.02),
        velocity: Vector3::new(0.1, 0.0, 0.2),
        acceleration: Vector3::new(0.5, 0.0, 1.0),
    };
    let a_star = reference.acceleration + 100.0 * (reference.position - p) + 20.0 * reference.velocity;
    let mg = model.total_mass() * 9.81;
    let input = WbcInput {
        q: &q,
        v: &v,
        contacts: [true, false, true, true],
        forces: [Vector3::new(0.0, 0.0, mg / 3.0); 4],
        swing: [reference; 4],
        base: BaseReference::default(),
    };
    let out = wbc.step(&input).unwrap().clone();
    let a = DVector::from_column_slice(&out.accelerations);
    // v = 0, so J̇v = 0 and the foot acceleration is J v̇
    let j = frame_jacobian(&model, &data, fr, ReferenceFrame::LocalWorldAligned).unwrap();
    let acc = (j.rows(0, 3) * &a).into_owned();
    let err = (acc - a_star).norm() / a_star.norm();
    println!("relative swing acceleration error {err:.3} (tolerance {tol})");
    assert!(err < tol, "swing acceleration {:?} vs reference {:?}", (j.rows(0, 3) * &a).as_slice(), a_star.as_slice());
    for k in [0, 2, 3] {
        let fk = model.frame_id(FOOT_FRAMES[k]).unwrap();
        let j6 = frame_jacobian(&model, &data, fk, ReferenceFrame::LocalWorldAligned).unwrap();
        let mut jp = DMatrix::zeros(3, 18);
        shifted_point_jacobian(&j6, &Vector3::new(0.0, 0.0, -FOOT_RADIUS), &mut jp).unwrap();
        assert!((&jp * &a).amax() < 1e-9, "stance foot {k} accelerates");
    }
    assert_eq!(out.forces[1], Vector3::zeros());
    assert!(out.feet[1].position.z.abs() < 1e-4, "sole at the ground: {}", out.feet[1].position.z);
}
