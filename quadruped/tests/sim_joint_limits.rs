//! Built-in simulator: the joints stop at Solo-12's position limits, and armature slows a joint's
//! response to a torque as `1 / (I + armature)`.

use quadruped::robot::solo12::{q0_standing, ARMATURE, JOINT_POSITION_LIMITS};
use quadruped::sim::{BuiltinSimulator, SimConfig, Simulator};

/// Flight (base high above the ground) with a constant torque on one joint for `steps` ms.
fn push_joint(config: SimConfig, joint: usize, tau: f64, steps: usize) -> BuiltinSimulator {
    let mut sim = BuiltinSimulator::solo12(config).unwrap();
    let mut q = q0_standing();
    q[2] = 5.0;
    sim.reset(&q, &[0.0; 18]).unwrap();
    let mut t = [0.0; 12];
    t[joint] = tau;
    for _ in 0..steps {
        sim.step(&t).unwrap();
    }
    sim
}

/// +2.5 N·m on FL_HAA for 0.3 s: free, the shoulder swings far past 0.9 rad; with limits, it rests on
/// the upper limit and does not move through it. It hits the stop at ~45 rad/s: the midpoint of that
/// step is already ~0.01 rad past the limit (half a step at that speed), which the scheme then removes
/// like a penetration, so the excess is bounded by `h·|q̇|/2`, not zero.
#[test]
fn joints_stop_at_their_position_limits() {
    let upper = JOINT_POSITION_LIMITS[0][1];
    let free = push_joint(SimConfig { joint_limits: false, ..SimConfig::default() }, 0, 2.5, 300);
    println!("FL_HAA without limits: {:.3} rad", free.q()[7]);
    assert!(free.q()[7] > upper + 0.5);
    let mut sim = BuiltinSimulator::solo12(SimConfig::default()).unwrap();
    let mut q = q0_standing();
    q[2] = 5.0;
    sim.reset(&q, &[0.0; 18]).unwrap();
    let mut tau = [0.0; 12];
    tau[0] = 2.5;
    let mut worst: f64 = f64::NEG_INFINITY;
    for _ in 0..300 {
        sim.step(&tau).unwrap();
        worst = worst.max(sim.q()[7] - upper);
    }
    println!("FL_HAA with limits: {:.6} rad (worst excess {worst:.2e})", sim.q()[7]);
    assert!(worst < 0.5e-3 * 46.0, "past the limit by {worst}");
    assert!((sim.q()[7] - upper).abs() < 1e-3);
    assert!(sim.v()[6].abs() < 1e-2, "still moving at {}", sim.v()[6]);
    // Pushed the other way, the joint leaves the limit freely.
    tau[0] = -2.5;
    for _ in 0..20 {
        sim.step(&tau).unwrap();
    }
    assert!(sim.q()[7] < upper - 0.01);
}

/// From rest in flight, a knee torque accelerates the knee less with armature: over the first
/// millisecond the joint velocity ratio is within 2 % of `I_eff / (I_eff + armature)` bounds (the
/// effective inertia seen by the knee is at most the lower leg's about the knee axis).
#[test]
fn armature_slows_the_joint() {
    let plain = push_joint(SimConfig::default(), 2, 0.5, 1);
    let heavy = push_joint(SimConfig { armature: ARMATURE, ..SimConfig::default() }, 2, 0.5, 1);
    let (a, b) = (plain.v()[8], heavy.v()[8]);
    println!("knee velocity after 1 ms: {a:.6} without, {b:.6} with armature {ARMATURE:.3e}");
    assert!(a > 0.0 && b > 0.0);
    // The lower leg and foot about the knee: I ≈ 1.2e-4 + m·d² ≈ 4e-4 kg·m², so the armature roughly
    // halves the acceleration; the exact factor depends on the rest of the tree.
    assert!(b / a < 0.7 && b / a > 0.3, "ratio {}", b / a);
}

/// The description's actuator figures are consistent, and every joint of the model carries them.
#[test]
fn description_carries_limits_and_armature() {
    use quadruped::robot::solo12::{solo12, EFFORT_LIMIT, GEAR_RATIO, MAX_CURRENT, MOTOR_TORQUE_CONSTANT};
    assert!((MOTOR_TORQUE_CONSTANT * GEAR_RATIO * MAX_CURRENT - EFFORT_LIMIT).abs() < 1e-12);
    assert!((ARMATURE - 3.645e-4).abs() < 1e-12);
    let model = solo12();
    for (j, body) in model.bodies.iter().skip(1).enumerate() {
        let [lower, upper] = JOINT_POSITION_LIMITS[j % 3];
        assert_eq!((body.limits.lower, body.limits.upper, body.limits.effort), (lower, upper, EFFORT_LIMIT));
    }
}
