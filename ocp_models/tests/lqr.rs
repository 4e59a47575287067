//! LQR model: derivatives, values, terminal use and input validation.

mod common;

use common::*;
use nalgebra::{DMatrix, DVector};
use ocp_core::{ActionModel, ControlBounds, OcpError};
use ocp_models::LqrModel;

#[test]
fn random_lqr_passes_the_derivative_checker() {
    for (nx, nu, seed) in [(4, 2, 1), (12, 12, 2), (3, 5, 3)] {
        let m = LqrModel::random(nx, nu, seed);
        check_running(&m, 10 + seed, 1.0, 1.0, &Default::default());
        check_terminal(&m, 20 + seed, 1.0, &Default::default());
    }
}

#[test]
fn lqr_without_cross_term_passes_the_checker() {
    let mut r = rng(5);
    let m = LqrModel::from_ab(random_mat(&mut r, 3, 3), random_mat(&mut r, 3, 2)).unwrap();
    check_model(&m, 6);
}

#[test]
fn lqr_values_match_the_formulas() {
    let m = LqrModel::random(5, 3, 7);
    let mut r = rng(8);
    for _ in 0..POINTS {
        let x = random_vec(&mut r, 5, 2.0);
        let u = random_vec(&mut r, 3, 2.0);
        let d = eval(&m, x.as_slice(), u.as_slice());
        let xn = m.a() * &x + m.b() * &u + m.f();
        let cost = 0.5 * x.dot(&(m.q() * &x))
            + 0.5 * u.dot(&(m.r() * &u))
            + x.dot(&(m.n() * &u))
            + m.q_vec().dot(&x)
            + m.r_vec().dot(&u);
        assert!(max_diff(d.xnext.as_slice(), xn.as_slice()) < 1e-12);
        assert!((d.cost - cost).abs() < 1e-12 * (1.0 + cost.abs()));
        let lx = m.q() * &x + m.n() * &u + m.q_vec();
        let lu = m.r() * &u + m.n().transpose() * &x + m.r_vec();
        assert!(max_diff(d.l.lx.as_slice(), lx.as_slice()) < 1e-12);
        assert!(max_diff(d.l.lu.as_slice(), lu.as_slice()) < 1e-12);
        assert_eq!(&d.fx, m.a());
        assert_eq!(&d.fu, m.b());
        assert_eq!(&d.l.lxx, m.q());
        assert_eq!(&d.l.lxu, m.n());
        assert_eq!(&d.l.luu, m.r());
        // Terminal: ½xᵀQx + qᵀx, x⁺ = x.
        let mut t = m.create_data();
        m.calc_terminal(&mut t, x.as_slice());
        m.calc_diff_terminal(&mut t, x.as_slice());
        let tc = 0.5 * x.dot(&(m.q() * &x)) + m.q_vec().dot(&x);
        assert!((t.cost - tc).abs() < 1e-12 * (1.0 + tc.abs()));
        assert_eq!(t.xnext, x);
        assert!(max_diff(t.l.lx.as_slice(), (m.q() * &x + m.q_vec()).as_slice()) < 1e-12);
    }
}

#[test]
fn lqr_random_is_reproducible_and_stable_enough() {
    let (a, b) = (LqrModel::random(12, 12, 42), LqrModel::random(12, 12, 42));
    assert_eq!(a.a(), b.a());
    assert_eq!(a.q(), b.q());
    assert_ne!(LqrModel::random(12, 12, 43).a(), a.a());
    let q_eigs = a.q().clone().symmetric_eigenvalues();
    assert!(q_eigs.min() >= 1.0 - 1e-12);
    let r_eigs = a.r().clone().symmetric_eigenvalues();
    assert!(r_eigs.min() >= 1.0 - 1e-12);
}

fn sized(nx: usize, nu: usize) -> [DMatrix<f64>; 5] {
    [
        DMatrix::identity(nx, nx),
        DMatrix::zeros(nx, nu),
        DMatrix::identity(nx, nx),
        DMatrix::identity(nu, nu),
        DMatrix::zeros(nx, nu),
    ]
}

fn build(m: [DMatrix<f64>; 5], f: usize, q: usize, r: usize) -> Result<LqrModel, OcpError> {
    let [a, b, qm, rm, n] = m;
    LqrModel::new(a, b, qm, rm, n, DVector::zeros(f), DVector::zeros(q), DVector::zeros(r))
}

#[test]
fn mismatched_sizes_are_typed_errors_naming_the_matrix() {
    // (which matrix of [A, B, Q, R, N], its wrong value, the size named in the error).
    let cases = [
        (0, DMatrix::zeros(3, 2), "columns of A", 3, 2),
        (1, DMatrix::zeros(2, 2), "rows of B", 3, 2),
        (2, DMatrix::identity(2, 2), "rows of Q", 3, 2),
        (3, DMatrix::identity(3, 3), "rows of R", 2, 3),
        (4, DMatrix::zeros(3, 1), "columns of N", 2, 1),
    ];
    for (index, wrong, what_expected, expected, found) in cases {
        let mut m = sized(3, 2);
        m[index] = wrong;
        let err = build(m, 3, 3, 2).unwrap_err();
        match &err {
            OcpError::Dimension { what, expected: e, found: f, .. } => {
                assert_eq!(*what, what_expected);
                assert_eq!((*e, *f), (expected, found));
            }
            other => panic!("expected a dimension error, got {other:?}"),
        }
        let msg = err.to_string();
        assert!(
            msg.contains(what_expected) && msg.contains("LQR") && msg.contains(&format!("expected {expected}")),
            "{msg}"
        );
    }
    for (f, q, r, name) in [(2, 3, 2, "f"), (3, 4, 2, "q"), (3, 3, 1, "r")] {
        let err = build(sized(3, 2), f, q, r).unwrap_err();
        let msg = err.to_string();
        assert!(matches!(err, OcpError::Dimension { what, .. } if what == name), "{msg}");
        assert!(msg.starts_with(&format!("{name} of the LQR model")), "{msg}");
    }
}

#[test]
fn nan_in_a_is_rejected() {
    let mut m = sized(3, 2);
    m[0][(1, 2)] = f64::NAN;
    let err = build(m, 3, 3, 2).unwrap_err();
    assert!(matches!(err, OcpError::NonFinite { what: "A", index: 7, .. }), "{err:?}");
    let msg = err.to_string();
    assert!(msg.contains("A of the LQR model is not finite") && msg.contains("entry 7"), "{msg}");
    let mut m = sized(3, 2);
    m[3][(0, 0)] = f64::INFINITY;
    assert!(matches!(build(m, 3, 3, 2), Err(OcpError::NonFinite { what: "R", .. })));
}

#[test]
fn asymmetric_q_is_rejected() {
    let mut m = sized(3, 2);
    m[2][(0, 1)] = 0.5;
    let msg = build(m, 3, 3, 2).unwrap_err().to_string();
    assert!(msg.contains("Q of the LQR model must be symmetric"), "{msg}");
}

#[test]
fn bounds_are_checked_and_exposed() {
    let m = LqrModel::random(3, 2, 1);
    let err = m.clone().with_bounds(ControlBounds::symmetric(3, 1.0).unwrap()).err().unwrap();
    assert!(err.to_string().contains("control bounds of the LQR model has size 3, expected 2"), "{err}");
    let m = m.with_bounds(ControlBounds::symmetric(2, 1.0).unwrap()).unwrap();
    assert_eq!(m.control_bounds().unwrap().ub()[0], 1.0);
}

#[test]
fn lqr_in_a_shooting_problem_rolls_out_linearly() {
    use std::sync::Arc;
    let m = Arc::new(LqrModel::random(4, 2, 3));
    let running: Vec<Arc<dyn ActionModel>> = vec![m.clone(); 5];
    let mut p = ocp_core::ShootingProblem::new(DVector::from_element(4, 0.5), running, m.clone()).unwrap();
    let us: Vec<DVector<f64>> = (0..5).map(|k| DVector::from_element(2, 0.1 * k as f64)).collect();
    let xs = p.rollout_vec(&us).unwrap();
    for k in 0..5 {
        let expect = m.a() * &xs[k] + m.b() * &us[k] + m.f();
        assert!(max_diff(xs[k + 1].as_slice(), expect.as_slice()) < 1e-12);
    }
    let cost = p.calc(&xs, &us).unwrap();
    assert!(cost.is_finite());
    p.calc_diff(&xs, &us).unwrap();
}
