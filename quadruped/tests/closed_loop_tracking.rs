//! Velocity tracking over the speed range: with the integral action on the velocity command
//! (`closed_loop::VelocityIntegral`) the trot's mean forward velocity over a steady window is
//! within 3 % of the command from 0.1 to 0.8 m/s; without it the footstep controller settles 10–12 %
//! short and the linear one 5–9 % (docs/closed-loop.md, "Velocity tracking").

use quadruped::closed_loop::{run, IntegralGains, LoopConfig};
use quadruped::mpc::OcpKind;
use quadruped::planning::RampParams;

/// A trot at `vx` under `ocp`: the command ramps from 0.5 s at 0.5 m/s², then 3 s are averaged.
fn mean_forward_velocity(ocp: OcpKind, vx: f64, integral: IntegralGains) -> f64 {
    let mut c = LoopConfig::trot(ocp, vx, 1.0).unwrap();
    c.ramp = RampParams { start_time: 0.5, linear_ticks_per_unit: 2000.0, ..RampParams::default() };
    c.velocity_integral = integral;
    c.duration = c.steady_from().unwrap() + 3.0;
    let m = run(&c).unwrap();
    assert!(!m.fell, "{ocp:?} at {vx} m/s fell at t = {} s", m.time);
    m.vx_mean
}

#[test]
fn the_footstep_and_linear_controllers_track_the_forward_command_within_3_percent() {
    for ocp in [OcpKind::Footstep, OcpKind::Linear] {
        for vx in [0.1, 0.5, 0.8] {
            let v = mean_forward_velocity(ocp, vx, IntegralGains::default());
            println!("{ocp:?} {vx}: {v}");
            assert!((v / vx - 1.0).abs() <= 0.03, "{ocp:?}: mean {v} m/s for {vx} commanded");
        }
    }
}

#[test]
fn without_the_integral_action_the_footstep_controller_falls_short() {
    let v = mean_forward_velocity(OcpKind::Footstep, 0.5, IntegralGains::OFF);
    assert!(v / 0.5 < 0.95, "mean {v} m/s for 0.5 commanded");
}
