//! Built-in simulator with ground contact: passive drop (energy never increases), standing under a
//! joint PD (settling, drift, normal forces), and Coulomb friction (stick below the limit, slip above).

#![allow(clippy::needless_range_loop)]

use nalgebra::Vector3;
use quadruped::robot::solo12::{q0_standing, FOOT_FRAMES, Q0_JOINTS};
use quadruped::robot::{frame_jacobian, generalized_gravity, kinetic_energy, potential_energy, Data, ReferenceFrame};
use quadruped::sim::{BaseWrench, BuiltinSimulator, ContactParams, SimConfig, Simulator, WrenchFrame};

const KP: f64 = 6.0;
const KD: f64 = 0.3;

fn pd_gains(sim: &BuiltinSimulator, tau: &mut [f64; 12], kp: f64, kd: f64) {
    let (q, v) = (sim.q(), sim.v());
    for j in 0..12 {
        tau[j] = kp * (Q0_JOINTS[j] - q[7 + j]) - kd * v[6 + j];
    }
}

fn pd(sim: &BuiltinSimulator, tau: &mut [f64; 12]) {
    pd_gains(sim, tau, KP, KD);
}

fn total_energy(sim: &BuiltinSimulator, data: &mut Data) -> f64 {
    let m = sim.model();
    kinetic_energy(m, data, sim.q(), sim.v()).unwrap() + potential_energy(m, data, sim.q()).unwrap()
}

fn base(sim: &BuiltinSimulator) -> Vector3<f64> {
    Vector3::new(sim.q()[0], sim.q()[1], sim.q()[2])
}

/// Standing under the PD from a perturbed start (dropped from 5 mm, lateral and roll velocity): after 2 s
/// of settling the base moves < 1 mm over the next 10 s (really simulated), and the four normal forces
/// sum to m·g within 1 % at every step.
#[test]
fn standing_pd_settles_without_drift() {
    let mut sim = BuiltinSimulator::solo12(SimConfig::default()).unwrap();
    let mut q0 = q0_standing();
    q0[2] += 0.005;
    let mut v0 = [0.0; 18];
    v0[1] = 0.05;
    v0[3] = 0.3;
    sim.reset(&q0, &v0).unwrap();
    let mut tau = [0.0; 12];
    for _ in 0..2000 {
        pd(&sim, &mut tau);
        sim.step(&tau).unwrap();
    }
    let p_settled = base(&sim);
    let mut max_drift: f64 = 0.0;
    let mut worst_force_err: f64 = 0.0;
    let mg = sim.model().total_mass() * 9.81;
    for _ in 0..10_000 {
        pd(&sim, &mut tau);
        sim.step(&tau).unwrap();
        max_drift = max_drift.max((base(&sim) - p_settled).norm());
        let fz: f64 = sim.contacts().iter().map(|c| c.force.z).sum();
        worst_force_err = worst_force_err.max((fz - mg).abs() / mg);
    }
    println!(
        "settled base at {:?}; drift over 10 s {:.3e} m; worst |Σf_z − mg|/mg {:.3e}; normal forces {:?}",
        p_settled.as_slice(),
        max_drift,
        worst_force_err,
        sim.contacts().iter().map(|c| c.force.z).collect::<Vec<_>>()
    );
    assert!((sim.time() - 12.0).abs() < 1e-9);
    assert!(!sim.has_fallen());
    assert!(max_drift < 1e-3, "drift {max_drift}");
    assert!(worst_force_err < 0.01, "normal force error {worst_force_err}");
    assert!(sim.contacts().iter().all(|c| c.active && c.gap.abs() < 1e-4));
}

/// Passive drop from 6 cm (feet above the ground) with joint damping and zero torques: the total
/// mechanical energy T + V never increases (impacts are inelastic, friction and damping dissipate).
#[test]
fn passive_drop_energy_never_increases() {
    let config = SimConfig { joint_damping: 0.05, ..SimConfig::default() };
    let mut sim = BuiltinSimulator::solo12(config).unwrap();
    let mut data = Data::new(sim.model());
    let mut q0 = q0_standing();
    q0[2] += 0.06;
    let mut v0 = [0.0; 18];
    v0[0] = 0.2;
    v0[4] = 0.5;
    for (j, x) in v0.iter_mut().skip(6).enumerate() {
        *x = 0.5 * ((j as f64) * 1.3).sin();
    }
    sim.reset(&q0, &v0).unwrap();
    let mut e_prev = total_energy(&sim, &mut data);
    let e0 = e_prev;
    let mut max_increase = f64::NEG_INFINITY;
    let mut touched = false;
    for _ in 0..600 {
        sim.step(&[0.0; 12]).unwrap();
        let e = total_energy(&sim, &mut data);
        max_increase = max_increase.max(e - e_prev);
        e_prev = e;
        touched |= sim.contacts().iter().any(|c| c.active);
    }
    println!("E0 {e0:.6} J, E_end {e_prev:.6} J, largest per-step change {max_increase:.3e} J");
    assert!(touched, "the feet never touched the ground");
    assert!(max_increase <= 1e-9, "energy increased by {max_increase} J in one step");
    assert!(e_prev < e0 - 0.1);
}

/// Static feed-forward at q0 with the weight shared equally by the four feet (vertical forces only):
/// `τ_ff = g_j(q0) − Σ_c J_c,zᵀ·(m g / 4)`. With it the robot stands at q0 with no internal tangential
/// forces, so friction is only loaded by the push.
fn standing_feedforward(sim: &BuiltinSimulator) -> [f64; 12] {
    let model = sim.model();
    let mut data = Data::new(model);
    let q0 = q0_standing();
    let g = generalized_gravity(model, &mut data, &q0).unwrap().clone();
    let fz = model.total_mass() * 9.81 / 4.0;
    let mut tau = [0.0; 12];
    for j in 0..12 {
        tau[j] = g[6 + j];
    }
    for name in FOOT_FRAMES {
        let jac =
            frame_jacobian(model, &data, model.frame_id(name).unwrap(), ReferenceFrame::LocalWorldAligned).unwrap();
        for j in 0..12 {
            tau[j] -= jac[(2, 6 + j)] * fz;
        }
    }
    tau
}

fn friction_run(push_ratio: f64) -> (f64, f64, f64) {
    let mu = 0.3;
    let config =
        SimConfig { contact: ContactParams { friction: mu, ..ContactParams::default() }, ..Default::default() };
    let mut sim = BuiltinSimulator::solo12(config).unwrap();
    sim.reset(&q0_standing(), &[0.0; 18]).unwrap();
    let ff = standing_feedforward(&sim);
    let mut tau = [0.0; 12];
    // Stiffer than the standing test so the push does not tilt the robot much.
    let control = |sim: &BuiltinSimulator, tau: &mut [f64; 12]| {
        pd_gains(sim, tau, 20.0, 0.5);
        for j in 0..12 {
            tau[j] += ff[j];
        }
    };
    for _ in 0..500 {
        control(&sim, &mut tau);
        sim.step(&tau).unwrap();
    }
    let ratio_before = sim.contacts().iter().map(|c| c.force.xy().norm() / c.force.z).fold(0.0, f64::max);
    assert!(ratio_before < 1e-6, "internal tangential forces before the push: {ratio_before}");
    let mg = sim.model().total_mass() * 9.81;
    let f = push_ratio * mu * mg;
    sim.apply_base_wrench(BaseWrench {
        force: Vector3::new(f, 0.0, 0.0),
        torque: Vector3::zeros(),
        frame: WrenchFrame::World,
        start: sim.time(),
        duration: 0.3,
    })
    .unwrap();
    let x0 = base(&sim).x;
    let (mut slip, mut max_ratio) = (0.0, 0.0f64);
    for _ in 0..300 {
        control(&sim, &mut tau);
        sim.step(&tau).unwrap();
        for c in sim.contacts() {
            slip += c.contact_velocity.xy().norm() * sim.control_period();
            if c.force.z > 1e-9 {
                max_ratio = max_ratio.max(c.force.xy().norm() / c.force.z);
            }
        }
    }
    assert!(!sim.has_fallen());
    (slip, base(&sim).x - x0, max_ratio)
}

/// A horizontal push below the friction limit (μ = 0.3): the feet stick (no slip at the contact
/// points). At 1.5× the limit the robot slides along the push and the forces sit on the cone.
#[test]
fn feet_stick_below_the_friction_limit_and_slide_above() {
    // Step push at 35 % of the whole-robot limit: with the load transfer and the transient, the most
    // loaded foot still demands less than μ, so no foot may slip.
    let (slip, dx, ratio) = friction_run(0.35);
    println!("push 0.35·μmg: slip {slip:.3e} m, base dx {dx:.3e} m, max |f_t|/f_n {ratio:.3}");
    assert!(ratio < 0.3 - 0.02, "a foot reached the cone: {ratio}");
    assert!(slip < 1e-6, "feet slipped {slip} m below the friction limit");
    let (slip, dx, ratio) = friction_run(1.5);
    println!("push 1.5·μmg: slip {slip:.3e} m, base dx {dx:.3e} m, max |f_t|/f_n {ratio:.3}");
    assert!(slip > 0.02 && dx > 0.02, "no sliding above the limit (slip {slip}, dx {dx})");
    assert!((ratio - 0.3).abs() < 1e-6, "friction not at the cone: {ratio}");
}
