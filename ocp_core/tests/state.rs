//! State manifold identities and Jacobians.
mod common;
use common::*;
use ocp_core::*;
use std::sync::Arc;

#[test]
fn vector_state_passes_all_checks_at_random_points() {
    let s = VectorState::new(5);
    let mut r = rng(1);
    for _ in 0..20 {
        let (x0, x1) = (s.random(&mut r), s.random(&mut r));
        let dx = random_vec(&mut r, 5);
        check_state(&s, x0.as_slice(), x1.as_slice(), &dx, &CheckOptions::default()).unwrap().assert_passed();
    }
}

#[test]
fn product_state_passes_all_checks_and_is_blockwise() {
    let s = ProductState::augmented(Arc::new(VectorState::new(3)), 2);
    assert_eq!((s.nx(), s.ndx()), (5, 5));
    let mut r = rng(2);
    for _ in 0..20 {
        let (x0, x1) = (s.random(&mut r), s.random(&mut r));
        let dx = random_vec(&mut r, 5);
        let rep = check_state(&s, x0.as_slice(), x1.as_slice(), &dx, &CheckOptions::default()).unwrap();
        rep.assert_passed();
        // integrate(x, diff(x, y)) = y exactly for vector factors
        let d = s.diff_vec(x0.as_slice(), x1.as_slice());
        let y = s.integrate_vec(x0.as_slice(), d.as_slice());
        approx::assert_relative_eq!(y, x1, epsilon = 1e-14);
    }
    // Set mode clears off-diagonal blocks that held garbage.
    let mut j = DMatrix::from_element(5, 5, 7.0);
    s.jdiff(&[0.0; 5], &[1.0; 5], None, Some(linalg::mview_mut(&mut j)), AssignOp::Set);
    assert_eq!(j, DMatrix::identity(5, 5));
}

#[test]
fn nested_products_work() {
    let inner: Arc<dyn StateManifold> = Arc::new(ProductState::augmented(Arc::new(VectorState::new(2)), 1));
    let s = ProductState::new(inner, Arc::new(VectorState::new(2)));
    let mut r = rng(3);
    let (x0, x1) = (s.random(&mut r), s.random(&mut r));
    let dx = random_vec(&mut r, 5);
    check_state(&s, x0.as_slice(), x1.as_slice(), &dx, &CheckOptions::default()).unwrap().assert_passed();
}

#[test]
fn check_state_rejects_wrong_sizes() {
    let s = VectorState::new(3);
    let e = check_state(&s, &[0.0; 2], &[0.0; 3], &[0.0; 3], &CheckOptions::default()).unwrap_err();
    assert_eq!(e.to_string(), "x0 of the state check has size 2, expected 3");
}
