//! Built-in simulator in flight (no contact): free fall and ballistic motion against the closed forms,
//! linear momentum change m·g·t, angular momentum about the CoM conserved with the joints moving,
//! and an external base impulse.

use nalgebra::{UnitQuaternion, Vector3};
use quadruped::robot::{center_of_mass, centroidal_momentum, solo12::q0_standing, Data};
use quadruped::sim::{BaseWrench, BuiltinSimulator, SimConfig, Simulator, WrenchFrame};

fn sim_at(q: &[f64], v: &[f64]) -> BuiltinSimulator {
    let mut sim = BuiltinSimulator::solo12(SimConfig::default()).unwrap();
    sim.reset(q, v).unwrap();
    sim
}

fn momentum(sim: &BuiltinSimulator, data: &mut Data) -> (Vector3<f64>, Vector3<f64>, Vector3<f64>) {
    let h = centroidal_momentum(sim.model(), data, sim.q(), sim.v()).unwrap();
    (h.linear, h.angular, center_of_mass(sim.model(), data, sim.q()).unwrap())
}

/// Released at rest, the robot falls with z(t) = z₀ − ½gt² (to round-off: the midpoint scheme is exact
/// for constant acceleration) and its joints stay still.
#[test]
fn free_fall_matches_closed_form() {
    let mut q = q0_standing();
    q[2] = 1.2;
    let mut sim = sim_at(&q, &[0.0; 18]);
    let mut worst: f64 = 0.0;
    for k in 1..=400 {
        sim.step(&[0.0; 12]).unwrap();
        let t = k as f64 * 1e-3;
        let z = 1.2 - 0.5 * 9.81 * t * t;
        worst = worst.max((sim.q()[2] - z).abs()).max(sim.q()[0].abs()).max(sim.q()[1].abs());
        worst = worst.max((sim.v()[2] + 9.81 * t).abs());
    }
    println!("free fall: worst error {worst:.3e}");
    assert!(worst < 1e-6);
    assert!(sim.q()[7..].iter().zip(&q[7..]).all(|(a, b)| (a - b).abs() < 1e-9));
    assert!(sim.contacts().iter().all(|c| !c.active && c.force.norm() == 0.0));
}

/// Thrown with a linear velocity from a tilted orientation: p(t) = p₀ + R v_B t − ½gt² ẑ, and the total
/// linear momentum changes by m·g·t, both to 1e-6.
#[test]
fn ballistic_flight_and_linear_momentum() {
    let mut q = q0_standing();
    q[2] = 1.0;
    let uq = UnitQuaternion::from_euler_angles(0.3, -0.2, 0.7);
    q[3..7].copy_from_slice(&[uq.i, uq.j, uq.k, uq.w]);
    let vb = Vector3::new(0.8, -0.4, 1.5);
    let mut v = [0.0; 18];
    v[..3].copy_from_slice(vb.as_slice());
    let mut sim = sim_at(&q, &v);
    let mut data = Data::new(sim.model());
    let m = sim.model().total_mass();
    let (p0, _, _) = momentum(&sim, &mut data);
    let x0 = Vector3::new(q[0], q[1], q[2]);
    let vw = uq * vb;
    let (mut worst_x, mut worst_p): (f64, f64) = (0.0, 0.0);
    for k in 1..=500 {
        sim.step(&[0.0; 12]).unwrap();
        let t = k as f64 * 1e-3;
        let x = x0 + vw * t + Vector3::new(0.0, 0.0, -0.5 * 9.81 * t * t);
        worst_x = worst_x.max((Vector3::new(sim.q()[0], sim.q()[1], sim.q()[2]) - x).norm());
        let (p, _, _) = momentum(&sim, &mut data);
        worst_p = worst_p.max((p - p0 - Vector3::new(0.0, 0.0, -m * 9.81 * t)).norm());
    }
    println!("ballistic: trajectory error {worst_x:.3e} m, momentum error {worst_p:.3e} N·s");
    assert!(worst_x < 1e-6 && worst_p < 1e-6);
}

/// Tumbling flight with all joints driven by sinusoidal torques; returns the worst linear-momentum
/// error against m·g·t, the worst angular-momentum drift about the CoM, the worst CoM error, |L_G|.
fn tumbling(substeps: usize) -> (f64, f64, f64, f64) {
    let mut q = q0_standing();
    q[2] = 2.0;
    let mut v = [0.0; 18];
    v[0] = 0.5;
    v[2] = 2.0;
    v[3] = 1.5;
    v[4] = -2.0;
    v[5] = 1.0;
    for (j, x) in v.iter_mut().skip(6).enumerate() {
        *x = 2.0 * ((j as f64) * 0.7).cos();
    }
    // The joints sweep up to ~10 rad/s for 0.5 s, past Solo-12's position limits: this measures the
    // integrator on free joints, so the limits (inelastic stops, tested in sim_joint_limits.rs) are off.
    let config = SimConfig { substeps, joint_limits: false, ..SimConfig::default() };
    let mut sim = BuiltinSimulator::solo12(config).unwrap();
    sim.reset(&q, &v).unwrap();
    let mut data = Data::new(sim.model());
    let m = sim.model().total_mass();
    let (p0, l0, c0) = momentum(&sim, &mut data);
    let (mut worst_l, mut worst_p, mut worst_c): (f64, f64, f64) = (0.0, 0.0, 0.0);
    let mut tau = [0.0; 12];
    for k in 1..=500 {
        let t = (k - 1) as f64 * 1e-3;
        for (j, x) in tau.iter_mut().enumerate() {
            *x = 0.02 * (12.0 * t + j as f64).sin();
        }
        sim.step(&tau).unwrap();
        let t = k as f64 * 1e-3;
        let (p, l, c) = momentum(&sim, &mut data);
        worst_l = worst_l.max((l - l0).norm());
        worst_p = worst_p.max((p - p0 - Vector3::new(0.0, 0.0, -m * 9.81 * t)).norm());
        let c_exp = c0 + p0 / m * t + Vector3::new(0.0, 0.0, -0.5 * 9.81 * t * t);
        worst_c = worst_c.max((c - c_exp).norm());
    }
    let vmax = sim.v()[6..].iter().fold(0.0f64, |a, b| a.max(b.abs()));
    println!(
        "tumbling, {substeps} substep(s): |L_G| {:.4} N·m·s, drift {worst_l:.3e}; momentum error {worst_p:.3e} N·s; \
         CoM error {worst_c:.3e} m; max joint speed {vmax:.1} rad/s",
        l0.norm()
    );
    (worst_p, worst_l, worst_c, l0.norm())
}

/// Tumbling in flight with the joints moving (up to ~10 rad/s): the angular momentum about the CoM is
/// conserved and the linear momentum changes by m·g·t, up to the O(h²) error of the midpoint scheme
/// (exact to round-off without rotation, see above). With the default 1 ms step the relative errors
/// are ~1e-5 (angular) and ~2e-6 (linear); with 4 substeps they are < 1e-6, and the error ratio
/// shows second-order convergence.
#[test]
fn angular_momentum_about_com_is_conserved_with_joints_moving() {
    let mgt = solo12_mass() * 9.81 * 0.5;
    let (p1, l1, c1, lg) = tumbling(1);
    assert!(l1 < 2e-5 * lg && p1 < 5e-6 * mgt && c1 < 1e-5, "1 substep: {p1} {l1} {c1}");
    let (p4, l4, c4, lg) = tumbling(4);
    assert!(p4 < 1e-6 * mgt, "linear momentum error {p4} (m·g·t = {mgt})");
    assert!(l4 < 1e-6 * lg, "angular momentum drift {l4}");
    assert!(c4 < 1e-6, "CoM error {c4}");
    assert!(p1 / p4 > 8.0 && l1 / l4 > 8.0, "not second order: {} {}", p1 / p4, l1 / l4);
}

fn solo12_mass() -> f64 {
    quadruped::robot::solo12().total_mass()
}

/// The perturbation of the reference study: −165 N lateral (base frame) for 11 ms, in flight, changes
/// the CoM velocity by F·T/m = 0.726 m/s, and only during the window.
#[test]
fn base_impulse_changes_momentum_by_force_times_duration() {
    let mut q = q0_standing();
    q[2] = 1.5;
    let mut sim = sim_at(&q, &[0.0; 18]);
    let mut data = Data::new(sim.model());
    let m = sim.model().total_mass();
    sim.apply_base_wrench(BaseWrench {
        force: Vector3::new(0.0, -165.0, 0.0),
        torque: Vector3::zeros(),
        frame: WrenchFrame::Base,
        start: 0.010,
        duration: 0.011,
    })
    .unwrap();
    for _ in 0..10 {
        sim.step(&[0.0; 12]).unwrap();
    }
    assert!(momentum(&sim, &mut data).0.y.abs() < 1e-12);
    for _ in 0..30 {
        sim.step(&[0.0; 12]).unwrap();
    }
    let (p, _, _) = momentum(&sim, &mut data);
    println!("lateral ΔV = {:.4} m/s", p.y / m);
    // The force acts at the base origin, off the CoM, so the base also starts rotating: the base-frame
    // force is integrated at substep midpoints (second order), hence a 1e-5 N·s tolerance on 1.815 N·s.
    assert!((p.y - (-165.0 * 0.011)).abs() < 1e-5, "impulse {}", p.y);
}
