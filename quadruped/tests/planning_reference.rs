//! Reference trajectory and velocity ramp against closed forms and hand-picked values.

use quadruped::planning::{
    BaseVelocity, RampParams, ReferenceError, ReferenceIntegration, ReferenceParams, ReferenceTrajectory,
    VelocityCommand, STATE_DIM,
};

const DT: f64 = 0.02;
const H: f64 = 0.2027682;

fn current() -> [f64; STATE_DIM] {
    [0.01, -0.02, 0.21, 0.03, -0.01, 0.0, 0.25, 0.05, 0.01, 0.1, -0.2, 0.3]
}

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol
}

#[test]
fn straight_reference() {
    let mut r = ReferenceTrajectory::new(16, ReferenceParams::default()).unwrap();
    assert_eq!(r.nodes(), 16);
    let x0 = current();
    r.update(&x0, BaseVelocity::new(0.3, 0.1, 0.0)).unwrap();
    assert_eq!(r.states().len(), 17);
    assert_eq!(r.state(0).unwrap(), &x0);
    for j in 1..=16 {
        let s = r.state(j).unwrap();
        let t = j as f64 * DT;
        let expected = [x0[0] + 0.3 * t, x0[1] + 0.1 * t, H, 0.0, 0.0, 0.0, 0.3, 0.1, 0.0, 0.0, 0.0, 0.0];
        for i in 0..STATE_DIM {
            assert!(close(s[i], expected[i], 1e-14), "node {j} entry {i}: {} vs {}", s[i], expected[i]);
        }
    }
    assert_eq!(r.state(17), None);
}

#[test]
fn turning_reference_original_scheme() {
    // Original getRefStates: v_j = R(ω (j−1) dt)·v*, p_j = p₀ + dt Σ_{i=1..j} v_i, ψ_j = ω j dt.
    // Closed form of the sum: dt · Re/Im[(vx + i vy) (1 − e^{i j θ}) / (1 − e^{i θ})], θ = ω dt.
    let (vx, vy, w) = (0.3, -0.1, 0.8);
    let mut r = ReferenceTrajectory::new(16, ReferenceParams::default()).unwrap();
    let x0 = current();
    r.update(&x0, BaseVelocity::new(vx, vy, w)).unwrap();
    let th = w * DT;
    let (den_re, den_im) = (1.0 - th.cos(), -th.sin());
    for j in 1..=16 {
        let s = r.state(j).unwrap();
        let a = (j - 1) as f64 * th;
        assert!(close(s[6], vx * a.cos() - vy * a.sin(), 1e-15));
        assert!(close(s[7], vx * a.sin() + vy * a.cos(), 1e-15));
        assert!(close(s[5], w * j as f64 * DT, 1e-15));
        assert!(close(s[11], w, 0.0));
        assert!(close(s[2], H, 0.0));
        let jt = j as f64 * th;
        let (num_re, num_im) = (1.0 - jt.cos(), -jt.sin());
        let d2 = den_re * den_re + den_im * den_im;
        let (q_re, q_im) = ((num_re * den_re + num_im * den_im) / d2, (num_im * den_re - num_re * den_im) / d2);
        let (sx, sy) = (vx * q_re - vy * q_im, vx * q_im + vy * q_re);
        assert!(close(s[0], x0[0] + DT * sx, 1e-14), "node {j}");
        assert!(close(s[1], x0[1] + DT * sy, 1e-14), "node {j}");
        for i in [3, 4, 8, 9, 10] {
            assert_eq!(s[i], 0.0);
        }
    }
}

#[test]
fn turning_reference_exact_scheme() {
    // Exact: v_j = R(ω t_j)·v*, p_j = p₀ + ((vx sin ωt + vy (cos ωt − 1))/ω, (vy sin ωt − vx (cos ωt − 1))/ω).
    let (vx, vy, w) = (0.5, 0.2, -1.5);
    let params = ReferenceParams { integration: ReferenceIntegration::Exact, ..Default::default() };
    let mut r = ReferenceTrajectory::new(20, params).unwrap();
    let x0 = current();
    r.update(&x0, BaseVelocity::new(vx, vy, w)).unwrap();
    for j in 1..=20 {
        let s = r.state(j).unwrap();
        let t = j as f64 * DT;
        let a = w * t;
        assert!(close(s[0], x0[0] + (vx * a.sin() + vy * (a.cos() - 1.0)) / w, 1e-14));
        assert!(close(s[1], x0[1] + (vy * a.sin() - vx * (a.cos() - 1.0)) / w, 1e-14));
        assert!(close(s[5], a, 1e-15));
        assert!(close(s[6], vx * a.cos() - vy * a.sin(), 1e-15));
        assert!(close(s[7], vx * a.sin() + vy * a.cos(), 1e-15));
        assert!(close(s[11], w, 0.0));
    }
    // The two schemes agree on a straight line.
    let mut o = ReferenceTrajectory::new(20, ReferenceParams::default()).unwrap();
    r.update(&x0, BaseVelocity::new(vx, vy, 0.0)).unwrap();
    o.update(&x0, BaseVelocity::new(vx, vy, 0.0)).unwrap();
    for j in 0..=20 {
        for i in 0..STATE_DIM {
            assert!(close(r.states()[j][i], o.states()[j][i], 1e-14));
        }
    }
}

#[test]
fn reference_errors() {
    assert_eq!(ReferenceTrajectory::new(0, ReferenceParams::default()).unwrap_err(), ReferenceError::EmptyHorizon);
    let err = ReferenceTrajectory::new(4, ReferenceParams { dt: 0.0, ..Default::default() }).unwrap_err();
    assert_eq!(err.to_string(), "invalid reference parameter `dt` = 0: must be positive and finite");
    let mut r = ReferenceTrajectory::new(4, ReferenceParams::default()).unwrap();
    let mut x = current();
    x[4] = f64::NAN;
    let err = r.update(&x, BaseVelocity::default()).unwrap_err();
    assert_eq!(err.to_string(), "reference input `current state` is not finite");
    assert!(r.update(&current(), BaseVelocity::new(0.0, f64::INFINITY, 0.0)).is_err());
    assert!(r.states().iter().all(|s| s.iter().all(|&v| v == 0.0)), "unchanged on error");
}

#[test]
fn ramp_values_at_hand_picked_times() {
    // vx = 0.3: β = 3000 ticks (3 s); vy = 0.005: β = max(50, 100) = 100 ticks; ω = 1: β = 2500 ticks.
    let cmd = VelocityCommand::with_default_ramp(BaseVelocity::new(0.3, 0.005, 1.0)).unwrap();
    let d = cmd.ramp_durations();
    assert!(close(d[0], 3.0, 1e-12) && close(d[1], 0.1, 1e-12) && close(d[2], 2.5, 1e-12));
    for t in [0.0, 0.5, 0.96] {
        assert_eq!(cmd.value_at(t), BaseVelocity::default());
    }
    let v = cmd.value_at(0.96 + 1.5);
    assert!(close(v.vx, 0.15, 1e-12));
    assert!(close(v.vy, 0.005, 0.0));
    assert!(close(v.wz, 0.6, 1e-12));
    let v = cmd.value_at(1.01);
    assert!(close(v.vy, 0.0025, 1e-12));
    assert!(close(v.vx, 0.3 * 50.0 / 3000.0, 1e-12));
    let v = cmd.value_at(10.0);
    assert_eq!((v.vx, v.vy, v.wz), (0.3, 0.005, 1.0));
    assert_eq!(cmd.value_at(f64::NAN), BaseVelocity::default());
    // Ticks as the original: at tick 960 + 1500 exactly half of vx.
    assert_eq!(cmd.value_at_tick(2460).vx, 0.15);
    assert_eq!(cmd.value_at_tick(960).vx, 0.0);
}

#[test]
fn ramp_truncates_to_whole_ticks_and_handles_signs() {
    // vx = 1/14 (the 29×29 grid step): |V|·10000 = 714.28… → 714 ticks; half at tick 960 + 357.
    let cmd = VelocityCommand::with_default_ramp(BaseVelocity::new(1.0 / 14.0, -0.5, -2.7)).unwrap();
    assert!(close(cmd.ramp_durations()[0], 0.714, 1e-12));
    assert!(close(cmd.value_at_tick(960 + 357).vx, 1.0 / 28.0, 1e-15));
    // vy = −0.5: 5000 ticks; ω = −2.7: 6750 ticks.
    let v = cmd.value_at_tick(960 + 2500);
    assert!(close(v.vy, -0.25, 1e-15));
    assert!(close(v.wz, -2.7 * 2500.0 / 6750.0, 1e-15));
    let exact = RampParams { whole_ticks: false, ..Default::default() };
    let cmd = VelocityCommand::new(BaseVelocity::new(1.0 / 14.0, 0.0, 0.0), exact).unwrap();
    assert!(close(cmd.ramp_durations()[0], 1.0 / 14.0 * 10.0, 1e-12));
}

#[test]
fn ramp_parametrised_by_accelerations() {
    // a = 0.2 m/s², 0.8 rad/s²: vx 0.3 ramps in 1.5 s, ω 1.0 in 1.25 s.
    let cmd = VelocityCommand::new(BaseVelocity::new(0.3, 0.0, 1.0), RampParams::with_accelerations(0.2, 0.8)).unwrap();
    let d = cmd.ramp_durations();
    assert!(close(d[0], 1.5, 2e-3) && close(d[2], 1.25, 2e-3));
    let v = cmd.value_at(0.96 + 0.75);
    assert!(close(v.vx, 0.15, 1e-3));
    let start = RampParams { start_time: 0.0, ..Default::default() };
    let cmd = VelocityCommand::new(BaseVelocity::new(0.2, 0.0, 0.0), start).unwrap();
    assert!(close(cmd.value_at(1.0).vx, 0.1, 1e-12));
}

#[test]
fn ramp_errors() {
    let err = VelocityCommand::with_default_ramp(BaseVelocity::new(f64::NAN, 0.0, 0.0)).unwrap_err();
    assert_eq!(err.to_string(), "reference input `target` is not finite");
    let err =
        VelocityCommand::new(BaseVelocity::default(), RampParams { tick: 0.0, ..Default::default() }).unwrap_err();
    assert_eq!(err.to_string(), "invalid reference parameter `tick` = 0: must be positive and finite");
    let bad = RampParams { start_time: f64::INFINITY, ..Default::default() };
    assert!(matches!(
        VelocityCommand::new(BaseVelocity::default(), bad),
        Err(ReferenceError::InvalidParameter { name: "start_time", .. })
    ));
}
