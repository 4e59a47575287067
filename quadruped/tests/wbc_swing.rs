//! Swing-foot trajectories: boundary conditions of the quintic and of the height bump, apex height,
//! continuity of re-planning, lock behaviour, and typed errors.

use approx::assert_abs_diff_eq;
use quadruped::wbc::{bump, SwingLock, SwingParams, SwingTrajectory, WbcError};

const T: f64 = 0.3;

fn traj(lock: SwingLock) -> SwingTrajectory {
    SwingTrajectory::new(SwingParams { apex: 0.05, ground: 0.01, lock }, T).unwrap()
}

#[test]
fn quintic_meets_both_boundary_conditions() {
    let mut s = traj(SwingLock::Fraction(0.9));
    let (p0, v0, a0, target) = ([0.1, -0.2], [0.4, -0.3], [2.0, 5.0], [0.25, -0.1]);
    s.replan(0.0, p0, v0, a0, target).unwrap();
    let start = s.sample(0.0);
    let end = s.sample(T);
    for i in 0..2 {
        assert_abs_diff_eq!(start.position[i], p0[i], epsilon = 1e-12);
        assert_abs_diff_eq!(start.velocity[i], v0[i], epsilon = 1e-12);
        assert_abs_diff_eq!(start.acceleration[i], a0[i], epsilon = 1e-12);
        assert_abs_diff_eq!(end.position[i], target[i], epsilon = 1e-12);
        assert_abs_diff_eq!(end.velocity[i], 0.0, epsilon = 1e-10);
        assert_abs_diff_eq!(end.acceleration[i], 0.0, epsilon = 1e-8);
    }
    // after touchdown the sample stays at the target at rest
    let after = s.sample(T + 0.05);
    assert_abs_diff_eq!(after.position.x, target[0], epsilon = 1e-12);
    assert_abs_diff_eq!(after.velocity.norm(), 0.0, epsilon = 1e-10);
}

#[test]
fn height_bump_boundary_conditions_and_apex() {
    let s = {
        let mut s = traj(SwingLock::Fraction(0.9));
        s.replan(0.0, [0.0; 2], [0.0; 2], [0.0; 2], [0.1, 0.0]).unwrap();
        s
    };
    for t in [0.0, T] {
        let x = s.sample(t);
        assert_abs_diff_eq!(x.position.z, 0.01, epsilon = 1e-15);
        assert_abs_diff_eq!(x.velocity.z, 0.0, epsilon = 1e-15);
        assert_abs_diff_eq!(x.acceleration.z, 0.0, epsilon = 1e-12);
    }
    assert_abs_diff_eq!(s.sample(T / 2.0).position.z, 0.06, epsilon = 1e-15);
    assert_abs_diff_eq!(s.sample(T / 2.0).velocity.z, 0.0, epsilon = 1e-12);
    let max = (0..=1000).map(|i| s.sample(T * i as f64 / 1000.0).position.z).fold(f64::MIN, f64::max);
    assert_abs_diff_eq!(max, 0.06, epsilon = 1e-12);
}

/// The analytic derivatives agree with central differences (x, y and z).
#[test]
fn derivatives_match_finite_differences() {
    let mut s = traj(SwingLock::Fraction(1.0));
    s.replan(0.05, [0.0, 0.1], [0.2, 0.0], [-1.0, 3.0], [0.12, 0.05]).unwrap();
    let h = 1e-5;
    for t in [0.07, 0.15, 0.22, 0.29] {
        let (m, c, p) = (s.sample(t - h), s.sample(t), s.sample(t + h));
        for i in 0..3 {
            assert_abs_diff_eq!(c.velocity[i], (p.position[i] - m.position[i]) / (2.0 * h), epsilon = 1e-6);
            assert_abs_diff_eq!(c.acceleration[i], (p.velocity[i] - m.velocity[i]) / (2.0 * h), epsilon = 1e-4);
        }
    }
    let (z, dz, ddz) = bump(0.05, T, 0.1);
    let (zp, _, _) = bump(0.05, T, 0.1 + h);
    let (zm, _, _) = bump(0.05, T, 0.1 - h);
    assert!(z > 0.0);
    assert_abs_diff_eq!(dz, (zp - zm) / (2.0 * h), epsilon = 1e-7);
    assert_abs_diff_eq!(ddz, (zp - 2.0 * z + zm) / (h * h), epsilon = 1e-3);
}

/// Re-planning every tick from the previous sample keeps the trajectory C² (continuous position,
/// velocity and acceleration) and still lands on a target that moved mid-swing.
#[test]
fn replanning_from_previous_sample_is_continuous() {
    let mut s = traj(SwingLock::Fraction(1.0));
    let dt = 0.001;
    let mut state = ([0.0, 0.0], [0.0, 0.0], [0.0, 0.0]);
    let mut prev: Option<(nalgebra::Vector3<f64>, nalgebra::Vector3<f64>)> = None;
    let steps = (T / dt).round() as usize;
    for k in 0..steps {
        let t = k as f64 * dt;
        let target = if t < 0.1 { [0.10, 0.0] } else { [0.14, 0.02] };
        s.replan(t, state.0, state.1, state.2, target).unwrap();
        let x = s.sample(t + dt);
        if let Some((pp, pv)) = prev {
            let jump = (x.position - pp).norm();
            let vjump = (x.velocity - pv).norm();
            assert!(jump < 0.01 && vjump < 0.1, "jump {jump} {vjump} at {t}");
        }
        prev = Some((x.position, x.velocity));
        state = ([x.position.x, x.position.y], [x.velocity.x, x.velocity.y], [x.acceleration.x, x.acceleration.y]);
    }
    let end = s.sample(T);
    assert_abs_diff_eq!(end.position.x, 0.14, epsilon = 1e-9);
    assert_abs_diff_eq!(end.position.y, 0.02, epsilon = 1e-9);
}

#[test]
fn lock_fraction_freezes_the_target() {
    let mut s = traj(SwingLock::Fraction(0.9));
    s.replan(0.0, [0.0; 2], [0.0; 2], [0.0; 2], [0.1, 0.0]).unwrap();
    s.replan(0.2, [0.05, 0.0], [0.4, 0.0], [0.0; 2], [0.12, 0.0]).unwrap();
    assert!(!s.is_locked());
    let before = s.sample(0.28);
    // at 90 % of the swing a new target is ignored
    s.replan(0.9 * T, [0.0; 2], [0.0; 2], [0.0; 2], [0.5, 0.5]).unwrap();
    assert!(s.is_locked());
    assert_eq!(s.sample(0.28), before);
    assert_abs_diff_eq!(s.sample(T).position.x, 0.12, epsilon = 1e-12);
    // a restart clears the lock
    s.restart(T).unwrap();
    assert!(!s.is_locked());
}

#[test]
fn lock_before_touchdown_uses_remaining_time() {
    let mut s = traj(SwingLock::BeforeTouchdown(0.1));
    s.replan(0.0, [0.0; 2], [0.0; 2], [0.0; 2], [0.1, 0.0]).unwrap();
    s.replan(0.19, [0.0; 2], [0.0; 2], [0.0; 2], [0.2, 0.0]).unwrap();
    assert!(!s.is_locked());
    s.replan(0.21, [0.0; 2], [0.0; 2], [0.0; 2], [0.3, 0.0]).unwrap();
    assert!(s.is_locked());
    assert_abs_diff_eq!(s.sample(T).position.x, 0.2, epsilon = 1e-12);
    assert!(s.lock_reached(0.2 + 1e-9) && !s.lock_reached(0.19));
}

#[test]
fn bad_inputs_are_typed_errors() {
    assert!(matches!(SwingTrajectory::new(SwingParams::default(), 0.0), Err(WbcError::InvalidParameter(_))));
    let bad = SwingParams { lock: SwingLock::Fraction(1.5), ..SwingParams::default() };
    assert!(matches!(SwingTrajectory::new(bad, T), Err(WbcError::InvalidParameter(_))));
    let mut s = traj(SwingLock::Fraction(0.9));
    assert!(matches!(s.replan(0.0, [f64::NAN, 0.0], [0.0; 2], [0.0; 2], [0.1, 0.0]), Err(WbcError::NonFinite { .. })));
    assert!(matches!(s.replan(T, [0.0; 2], [0.0; 2], [0.0; 2], [0.1, 0.0]), Err(WbcError::InvalidParameter(_))));
    assert!(s.sample(f64::NAN).position.iter().all(|x| x.is_finite()));
}
