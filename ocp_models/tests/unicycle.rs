//! The unicycle: derivatives, Crocoddyl's values, terminal use, custom costs.

mod common;

use common::*;
use nalgebra::DVector;
use ocp_core::{ActionModel, ControlBounds};
use ocp_models::{StageCosts, Unicycle};
use std::sync::Arc;

#[test]
fn unicycle_passes_the_checker() {
    let m = Unicycle::new();
    check_running(&m, 1, 2.0, 2.0, &Default::default());
    check_terminal(&m, 2, 2.0, &Default::default());
    let m = Unicycle::with_weights(0.05, [3.0, 0.5]).unwrap();
    check_model(&m, 3);
}

#[test]
fn unicycle_matches_crocoddyl_values() {
    let m = Unicycle::new();
    let mut r = rng(4);
    for _ in 0..POINTS {
        let x = random_vec(&mut r, 3, 3.0);
        let u = random_vec(&mut r, 2, 3.0);
        let d = eval(&m, x.as_slice(), u.as_slice());
        let dt = 0.1;
        let expect = [x[0] + x[2].cos() * u[0] * dt, x[1] + x[2].sin() * u[0] * dt, x[2] + u[1] * dt];
        assert!(max_diff(d.xnext.as_slice(), &expect) < 1e-14);
        // r = (10 x, 1 u), ℓ = ½‖r‖².
        let cost = 0.5 * 100.0 * x.norm_squared() + 0.5 * u.norm_squared();
        assert!((d.cost - cost).abs() < 1e-12 * cost.max(1.0));
        assert!(max_diff(d.l.lx.as_slice(), (x.clone() * 100.0).as_slice()) < 1e-12);
        assert!(max_diff(d.l.lu.as_slice(), u.as_slice()) < 1e-12);
        let mut t = m.create_data();
        m.calc_terminal(&mut t, x.as_slice());
        assert!((t.cost - 50.0 * x.norm_squared()).abs() < 1e-12 * cost.max(1.0));
        assert_eq!(t.xnext, x);
    }
}

#[test]
fn unicycle_with_custom_costs_and_bounds() {
    let state = Arc::new(ocp_core::VectorState::new(3));
    let costs = StageCosts::tracking(
        state,
        DVector::from_vec(vec![1.0, -1.0, 0.5]),
        DVector::from_vec(vec![1.0, 2.0, 0.1]),
        DVector::from_vec(vec![0.1, 0.3]),
        DVector::from_vec(vec![10.0, 10.0, 1.0]),
    )
    .unwrap();
    let m = Unicycle::with_costs(0.2, costs).unwrap().with_bounds(ControlBounds::symmetric(2, 1.0).unwrap()).unwrap();
    check_model(&m, 5);
    assert!(m.control_bounds().is_some());
    assert!(Unicycle::with_weights(0.0, [1.0, 1.0])
        .err()
        .unwrap()
        .to_string()
        .contains("dt of the unicycle must be finite and > 0"));
    assert!(Unicycle::new().with_bounds(ControlBounds::symmetric(3, 1.0).unwrap()).is_err());
    let wrong = StageCosts::tracking(
        Arc::new(ocp_core::VectorState::new(3)),
        DVector::zeros(3),
        DVector::zeros(3),
        DVector::zeros(1),
        DVector::zeros(3),
    )
    .unwrap();
    let err = Unicycle::with_costs(0.1, wrong).err().unwrap();
    assert!(err.to_string().contains("cost nu of the unicycle has size 1, expected 2"), "{err}");
}
