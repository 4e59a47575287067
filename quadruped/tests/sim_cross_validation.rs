//! The built-in simulator against MuJoCo (feature `mujoco`) on the same robot description: flight
//! under scripted joint torques (rigid-body dynamics, to ~1e-8 with fine steps), standing (per-foot
//! normal forces, drift, penetration), a drop from 0.4 m (touchdown time, bounce) and a 2 s
//! closed-loop trot (base trajectory difference). docs/simulator.md discusses the figures printed.
#![cfg(feature = "mujoco")]
#![allow(clippy::needless_range_loop)]

use nalgebra::{UnitQuaternion, Vector3};
use quadruped::closed_loop::{run_in, LoopConfig};
use quadruped::mpc::OcpKind;
use quadruped::robot::solo12::{q0_standing, solo12, ARMATURE, Q0_JOINTS};
use quadruped::robot::{center_of_mass, centroidal_momentum, Data};
use quadruped::sim::{
    mujoco_settings, BuiltinSimulator, Integrator, MujocoParams, MujocoSimulator, SimConfig, Simulator,
};

fn builtin(config: SimConfig) -> BuiltinSimulator {
    BuiltinSimulator::solo12(config).unwrap()
}

fn mujoco(config: SimConfig, params: MujocoParams) -> MujocoSimulator {
    MujocoSimulator::solo12(config, params).unwrap()
}

/// The tumbling start of the flight test: 3 m up, tilted, spinning, joints moving slowly.
fn tumbling_start() -> ([f64; 19], [f64; 18]) {
    let mut q = q0_standing();
    q[2] = 3.0;
    let uq = UnitQuaternion::from_euler_angles(0.2, -0.3, 0.5);
    q[3..7].copy_from_slice(&[uq.i, uq.j, uq.k, uq.w]);
    let mut v = [0.0; 18];
    v[..6].copy_from_slice(&[0.3, -0.2, 0.5, 1.2, -0.8, 0.6]);
    for j in 0..12 {
        v[6 + j] = 0.5 * ((j as f64) * 0.9).sin();
    }
    (q, v)
}

/// Scripted joint torques at time `t` (well inside the torque limit and, over 0.3 s, the joint limits).
fn scripted_torques(t: f64) -> [f64; 12] {
    std::array::from_fn(|j| 0.05 * (9.0 * t + 0.7 * j as f64).sin())
}

fn fly(sim: &mut dyn Simulator, steps: usize) -> (Vec<f64>, Vec<f64>) {
    let (q, v) = tumbling_start();
    sim.reset(&q, &v).unwrap();
    for k in 0..steps {
        let tau = scripted_torques(k as f64 * sim.control_period());
        sim.step(&tau).unwrap();
    }
    (sim.q().to_vec(), sim.v().to_vec())
}

fn max_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).fold(0.0, |m, (x, y)| m.max((x - y).abs()))
}

/// Flight for 0.3 s under scripted torques, with armature: the built-in midpoint scheme at
/// h = 10 µs (second order) and MuJoCo's RK4 at h = 0.1 ms (fourth order) both converge to the
/// rigid-body dynamics, and they agree to 1e-8 in every coordinate of q and v. MuJoCo's trajectory
/// also conserves the angular momentum about the CoM as computed by the crate's own dynamics.
#[test]
fn flight_under_scripted_torques_agrees_to_1e_8() {
    let common = SimConfig { armature: ARMATURE, joint_limits: false, ..SimConfig::default() };
    let steps = 300;
    let (qb, vb) = fly(&mut builtin(SimConfig { substeps: 100, ..common.clone() }), steps);
    let (qb2, vb2) = fly(&mut builtin(SimConfig { substeps: 50, ..common.clone() }), steps);
    let rk4 = MujocoParams { integrator: Integrator::Rk4, ..MujocoParams::default() };
    let (qm, vm) = fly(&mut mujoco(SimConfig { substeps: 10, ..common.clone() }, rk4.clone()), steps);
    let (qm2, vm2) = fly(&mut mujoco(SimConfig { substeps: 5, ..common.clone() }, rk4), steps);
    // Error estimates from step halving: e(h) ≈ (x_2h − x_h)/(2^p − 1), p = 2 (midpoint), 4 (RK4).
    let builtin_err = max_diff(&qb, &qb2).max(max_diff(&vb, &vb2)) / 3.0;
    let mujoco_err = max_diff(&qm, &qm2).max(max_diff(&vm, &vm2)) / 15.0;
    let (dq, dv) = (max_diff(&qb, &qm), max_diff(&vb, &vm));
    println!(
        "flight 0.3 s: estimated error builtin (h = 10 µs) {builtin_err:.2e}, MuJoCo RK4 (h = 0.1 ms) {mujoco_err:.2e}; \
         builtin vs MuJoCo: max |Δq| {dq:.2e}, max |Δv| {dv:.2e}"
    );
    assert!(dq < 1e-8 && dv < 1e-8, "the simulators disagree: {dq:e} {dv:e}");
    assert!(builtin_err < 1e-8 && mujoco_err < 1e-9, "{builtin_err:e} {mujoco_err:e}");
    // Without the armature on one side they do disagree (the test can fail).
    let plain = SimConfig { armature: 0.0, substeps: 10, ..common };
    let rk4 = MujocoParams { integrator: Integrator::Rk4, ..MujocoParams::default() };
    let (qp, _) = fly(&mut mujoco(plain, rk4), steps);
    assert!(max_diff(&qp, &qm) > 1e-4);
    // Angular momentum about the CoM along MuJoCo's trajectory, by the crate's dynamics.
    let model = solo12();
    let mut data = Data::new(&model);
    let (q0, v0) = tumbling_start();
    let l0 = centroidal_momentum(&model, &mut data, &q0, &v0).unwrap().angular;
    let l1 = centroidal_momentum(&model, &mut data, &qm, &vm).unwrap().angular;
    let c0 = center_of_mass(&model, &mut data, &q0).unwrap();
    let c1 = center_of_mass(&model, &mut data, &qm).unwrap();
    let p0 = centroidal_momentum(&model, &mut data, &q0, &v0).unwrap().linear / model.total_mass();
    let t = 0.3;
    let c_exp = c0 + p0 * t - Vector3::new(0.0, 0.0, 0.5 * 9.81 * t * t);
    println!(
        "MuJoCo flight: |L_G(0.3) − L_G(0)| {:.2e} N·m·s, CoM error {:.2e} m",
        (l1 - l0).norm(),
        (c1 - c_exp).norm()
    );
    assert!((l1 - l0).norm() < 1e-9 && (c1 - c_exp).norm() < 1e-9);
}

/// Joint PD around the standing posture.
fn pd(sim: &dyn Simulator) -> [f64; 12] {
    let (q, v) = (sim.q(), sim.v());
    std::array::from_fn(|j| 6.0 * (Q0_JOINTS[j] - q[7 + j]) - 0.3 * v[6 + j])
}

struct Standing {
    normal: [f64; 4],
    drift: f64,
    gap: f64,
    slip: f64,
}

fn stand(sim: &mut dyn Simulator) -> Standing {
    sim.reset(&q0_standing(), &[0.0; 18]).unwrap();
    for _ in 0..1000 {
        let tau = pd(sim);
        sim.step(&tau).unwrap();
    }
    let p0 = Vector3::new(sim.q()[0], sim.q()[1], sim.q()[2]);
    let mut normal = [0.0; 4];
    let (mut drift, mut gap, mut slip): (f64, f64, f64) = (0.0, 0.0, 0.0);
    let n = 2000;
    for _ in 0..n {
        let tau = pd(sim);
        sim.step(&tau).unwrap();
        for (f, c) in normal.iter_mut().zip(sim.contacts()) {
            *f += c.force.z / n as f64;
            gap = gap.min(c.gap);
            slip = slip.max(c.contact_velocity.xy().norm());
        }
        drift = drift.max((Vector3::new(sim.q()[0], sim.q()[1], sim.q()[2]) - p0).norm());
    }
    Standing { normal, drift, gap, slip }
}

/// Standing 3 s under a joint PD: the per-foot normal forces agree within 2 % of the weight, both
/// sum to m·g, the base drifts < 0.1 mm over the last 2 s in both, and MuJoCo's soft contact sinks the
/// feet by less than 1 mm.
#[test]
fn standing_forces_and_drift_agree() {
    let b = stand(&mut builtin(SimConfig::default()));
    let (config, params) = mujoco_settings();
    let m = stand(&mut mujoco(config, params));
    let mg = solo12().total_mass() * 9.81;
    println!(
        "standing: builtin normal {:.4?} N, drift {:.2e} m, min gap {:.2e} m, slip {:.2e} m/s",
        b.normal, b.drift, b.gap, b.slip
    );
    println!(
        "standing: MuJoCo  normal {:.4?} N, drift {:.2e} m, min gap {:.2e} m, slip {:.2e} m/s",
        m.normal, m.drift, m.gap, m.slip
    );
    for k in 0..4 {
        assert!((b.normal[k] - m.normal[k]).abs() < 0.02 * mg, "foot {k}: {} vs {}", b.normal[k], m.normal[k]);
    }
    for s in [&b, &m] {
        assert!((s.normal.iter().sum::<f64>() - mg).abs() < 0.01 * mg);
        assert!(s.drift < 1e-4, "drift {}", s.drift);
    }
    assert!(m.gap > -1e-3 && m.gap < 0.0, "MuJoCo penetration {}", m.gap);
}

/// Standing under a lateral world push of 0.1 m·g on the base: once settled, the feet's friction
/// forces balance it in both simulators (the tangential forces come out of MuJoCo's contact frames
/// with the right sign, and the world-frame wrench reaches MuJoCo's free joint as given).
#[test]
fn friction_balances_a_lateral_push_in_both() {
    let mg = solo12().total_mass() * 9.81;
    let push = quadruped::sim::BaseWrench {
        force: Vector3::new(0.0, 0.1 * mg, 0.0),
        torque: Vector3::zeros(),
        frame: quadruped::sim::WrenchFrame::World,
        start: 0.5,
        duration: 2.0,
    };
    let (config, params) = mujoco_settings();
    let sims: [&mut dyn Simulator; 2] = [&mut builtin(SimConfig::default()), &mut mujoco(config, params)];
    for sim in sims {
        sim.reset(&q0_standing(), &[0.0; 18]).unwrap();
        sim.apply_base_wrench(push).unwrap();
        let mut f = Vector3::zeros();
        for k in 0..2000 {
            let tau = pd(sim);
            sim.step(&tau).unwrap();
            if k >= 1500 {
                f += sim.contacts().iter().map(|c| c.force).sum::<Vector3<f64>>() / 500.0;
            }
        }
        println!("lateral push {:.3} N: mean ground force {:.4?} N", push.force.y, f.as_slice());
        assert!((f.y + push.force.y).abs() < 0.02 * push.force.y, "friction {} against {}", f.y, push.force.y);
        assert!((f.z - mg).abs() < 0.01 * mg && f.x.abs() < 0.01 * mg);
    }
}

struct Drop {
    touchdown: f64,
    /// Rise of the base after its lowest point (the PD legs' rebound).
    bounce: f64,
    /// Highest foot-sphere gap after touchdown, for a foot that had touched (a contact bounce).
    foot_rebound: f64,
    /// Deepest penetration (m, negative gap).
    penetration: f64,
    /// Largest total normal force over one control period (N).
    peak_force: f64,
    settled: f64,
}

/// Dropped with the base at 0.4 m (feet 0.16 m above the floor) under the joint PD: the first time a
/// foot is pushed, and the largest rise of the base after its lowest point in the 0.3 s after impact.
fn drop(sim: &mut dyn Simulator) -> Drop {
    let mut q = q0_standing();
    q[2] = 0.4;
    sim.reset(&q, &[0.0; 18]).unwrap();
    let mut touchdown = f64::NAN;
    let (mut lowest, mut bounce, mut foot_rebound, mut penetration, mut peak_force) =
        (f64::INFINITY, 0.0f64, 0.0f64, 0.0f64, 0.0f64);
    let mut touched = [false; 4];
    for _ in 0..1000 {
        let tau = pd(sim);
        sim.step(&tau).unwrap();
        if touchdown.is_nan() && sim.contacts().iter().any(|c| c.active) {
            touchdown = sim.time();
        }
        for (k, c) in sim.contacts().iter().enumerate() {
            touched[k] |= c.active;
            if touched[k] {
                foot_rebound = foot_rebound.max(c.gap);
            }
            penetration = penetration.min(c.gap);
        }
        peak_force = peak_force.max(sim.contacts().iter().map(|c| c.force.z).sum::<f64>());
        if !touchdown.is_nan() && sim.time() < touchdown + 0.3 {
            let z = sim.q()[2];
            lowest = lowest.min(z);
            bounce = bounce.max(z - lowest);
        }
    }
    Drop { touchdown, bounce, foot_rebound, penetration, peak_force, settled: sim.q()[2] }
}

fn print_drop(name: &str, d: &Drop) {
    println!(
        "drop 0.4 m, {name}: touchdown {:.4} s, base rebound {:.2e} m, foot rebound {:.2e} m, deepest \
         penetration {:.2e} m, peak normal force {:.1} N, settled at {:.4} m",
        d.touchdown, d.bounce, d.foot_rebound, -d.penetration, d.peak_force, d.settled
    );
}

/// Both touch down within 2 ms of each other and of the free-fall time; the feet do not bounce off
/// the floor (< 1 mm: the built-in impact is inelastic, MuJoCo's contact critically damped); the base
/// rebounds on the PD-controlled legs by the same amount within 3 mm; both settle within 1 mm of the
/// same height; MuJoCo's impact penetrates < 3 mm.
#[test]
fn drop_from_0_4_m_agrees() {
    let b = drop(&mut builtin(SimConfig::default()));
    let (config, params) = mujoco_settings();
    let m = drop(&mut mujoco(config, params));
    let fall = 0.4 - q0_standing()[2];
    let t_free = (2.0 * fall / 9.81).sqrt();
    println!("drop 0.4 m: free fall to touchdown {t_free:.4} s");
    print_drop("builtin", &b);
    print_drop("MuJoCo", &m);
    assert!((b.touchdown - t_free).abs() < 2e-3 && (m.touchdown - t_free).abs() < 2e-3);
    assert!(b.foot_rebound < 1e-3 && m.foot_rebound < 1e-3, "{} {}", b.foot_rebound, m.foot_rebound);
    assert!((b.bounce - m.bounce).abs() < 3e-3, "{} {}", b.bounce, m.bounce);
    assert!((b.settled - m.settled).abs() < 1e-3);
    assert!(m.penetration > -3e-3);
}

fn trot(sim: &mut dyn Simulator) -> Vec<[f64; 3]> {
    let config = LoopConfig::trot(OcpKind::Footstep, 0.3, 2.0).unwrap();
    let mut base = Vec::new();
    let m = run_in(&mut SimRef(sim), &config, &mut |s| base.push([s.q[0], s.q[1], s.q[2]])).unwrap();
    assert!(!m.fell && m.failure.is_none());
    base
}

/// `run_in` takes a sized simulator; this forwards to a trait object.
struct SimRef<'a>(&'a mut dyn Simulator);

impl Simulator for SimRef<'_> {
    fn nq(&self) -> usize {
        self.0.nq()
    }
    fn nv(&self) -> usize {
        self.0.nv()
    }
    fn nu(&self) -> usize {
        self.0.nu()
    }
    fn control_period(&self) -> f64 {
        self.0.control_period()
    }
    fn reset(&mut self, q: &[f64], v: &[f64]) -> Result<(), quadruped::sim::SimError> {
        self.0.reset(q, v)
    }
    fn step(&mut self, tau: &[f64]) -> Result<(), quadruped::sim::SimError> {
        self.0.step(tau)
    }
    fn apply_base_wrench(&mut self, w: quadruped::sim::BaseWrench) -> Result<(), quadruped::sim::SimError> {
        self.0.apply_base_wrench(w)
    }
    fn clear_wrenches(&mut self) {
        self.0.clear_wrenches()
    }
    fn time(&self) -> f64 {
        self.0.time()
    }
    fn q(&self) -> &[f64] {
        self.0.q()
    }
    fn v(&self) -> &[f64] {
        self.0.v()
    }
    fn applied_torques(&self) -> &[f64] {
        self.0.applied_torques()
    }
    fn contacts(&self) -> &[quadruped::sim::ContactState] {
        self.0.contacts()
    }
    fn has_fallen(&self) -> bool {
        self.0.has_fallen()
    }
}

/// A 2 s closed-loop trot at 0.3 m/s (footstep OCP) in both: neither falls, and the base trajectories
/// stay within 1 cm horizontally and 2 mm vertically. The bound is loose on purpose: MuJoCo's soft
/// contact sinks the feet by a fraction of a millimetre and lets them touch down slightly earlier,
/// so the loops see different states from the first impact on; the MPC then steers both toward the
/// same reference, which keeps the difference bounded instead of growing.
#[test]
fn two_second_trot_stays_close() {
    let b = trot(&mut builtin(SimConfig::default()));
    let (config, params) = mujoco_settings();
    let m = trot(&mut mujoco(config, params));
    assert_eq!(b.len(), m.len());
    let (mut dxy, mut dz): (f64, f64) = (0.0, 0.0);
    for (p, r) in b.iter().zip(&m) {
        dxy = dxy.max(((p[0] - r[0]).powi(2) + (p[1] - r[1]).powi(2)).sqrt());
        dz = dz.max((p[2] - r[2]).abs());
    }
    let (pe, re) = (b[b.len() - 1], m[m.len() - 1]);
    println!(
        "trot 2 s: builtin ends at ({:.4}, {:.4}, {:.4}), MuJoCo at ({:.4}, {:.4}, {:.4}); max horizontal \
         difference {dxy:.2e} m, max vertical {dz:.2e} m",
        pe[0], pe[1], pe[2], re[0], re[1], re[2]
    );
    assert!(dxy < 0.01 && dz < 2e-3, "{dxy} {dz}");
}

/// Largest slip distance of a foot (the horizontal velocity of its contact point integrated over
/// time; rolling does not count) while a lateral world force of a tenth of the friction limit
/// (0.1 μ m g, which the PD-held legs resist without tipping) pushes the standing robot's base for
/// 1 s: zero for sticking contacts, the creep of a soft friction model otherwise.
fn slip_under_push(sim: &mut dyn Simulator) -> f64 {
    sim.reset(&q0_standing(), &[0.0; 18]).unwrap();
    for _ in 0..500 {
        let tau = pd(sim);
        sim.step(&tau).unwrap();
    }
    let mg = solo12().total_mass() * 9.81;
    sim.apply_base_wrench(quadruped::sim::BaseWrench {
        force: Vector3::new(0.0, 0.1 * mg, 0.0),
        torque: Vector3::zeros(),
        frame: quadruped::sim::WrenchFrame::World,
        start: sim.time(),
        duration: 1.0,
    })
    .unwrap();
    let mut slip = [0.0f64; 4];
    let dt = sim.control_period();
    for _ in 0..1000 {
        let tau = pd(sim);
        sim.step(&tau).unwrap();
        for (s, c) in slip.iter_mut().zip(sim.contacts()) {
            *s += c.contact_velocity.xy().norm() * dt;
        }
    }
    assert!(!sim.has_fallen());
    slip.iter().fold(0.0, |m, s| m.max(*s))
}

/// The table of docs/simulator.md: what each MuJoCo contact setting does to penetration, slip,
/// impact forces and the trot, beside the built-in simulator. Run with
/// `cargo test --release -p quadruped --features mujoco --test sim_cross_validation -- --ignored --nocapture`.
#[test]
#[ignore = "prints the settings table of docs/simulator.md"]
fn contact_settings_table() {
    let (ours, p) = mujoco_settings();
    let mujoco_defaults = MujocoParams {
        solref: [0.02, 1.0],
        solimp: [0.9, 0.95, 0.001, 0.5, 2.0],
        solref_limit: [0.02, 1.0],
        cone: quadruped::sim::Cone::Pyramidal,
        impratio: 1.0,
        noslip_iterations: 0,
        iterations: 100,
        tolerance: 1e-8,
        integrator: Integrator::Euler,
    };
    let rows: Vec<(&str, SimConfig, MujocoParams)> = vec![
        ("ours (0.5 ms, solref 0.004, impratio 10, noslip 5, elliptic)", ours.clone(), p.clone()),
        ("MuJoCo's defaults (at 1 ms)", SimConfig::default(), mujoco_defaults),
        ("ours, noslip 0", ours.clone(), MujocoParams { noslip_iterations: 0, ..p.clone() }),
        ("ours, impratio 1", ours.clone(), MujocoParams { impratio: 1.0, ..p.clone() }),
        (
            "ours, noslip 0 and impratio 1",
            ours.clone(),
            MujocoParams { impratio: 1.0, noslip_iterations: 0, ..p.clone() },
        ),
        ("ours, solref 0.02 (softer)", ours.clone(), MujocoParams { solref: [0.02, 1.0], ..p.clone() }),
        ("ours, pyramidal cone", ours.clone(), MujocoParams { cone: quadruped::sim::Cone::Pyramidal, ..p.clone() }),
        ("ours at 1 ms (one step per control period)", SimConfig::default(), p.clone()),
    ];
    let tb = trot(&mut builtin(SimConfig::default()));
    let report = |name: &str, sim: &mut dyn Simulator, trot_diff: f64| {
        let s = stand(sim);
        let d = drop(sim);
        let slip = slip_under_push(sim);
        println!(
            "| {name} | {:.3} | {:.1e} | {:.1e} | {:.2} | {:.0} | {:.2e} |",
            -s.gap * 1e3,
            s.drift,
            slip,
            -d.penetration * 1e3,
            d.peak_force,
            trot_diff
        );
    };
    println!("| simulator | standing penetration (mm) | standing drift (m) | foot slip under a 0.1 μmg push (m) | drop penetration (mm) | drop peak force (N) | 2 s trot vs builtin (m) |");
    println!("|---|---|---|---|---|---|---|");
    report("built-in", &mut builtin(SimConfig::default()), 0.0);
    for (name, config, params) in rows {
        let mut sim = mujoco(config, params);
        let tm = trot(&mut sim);
        let diff =
            tb.iter().zip(&tm).fold(0.0f64, |m, (a, b)| m.max(((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)).sqrt()));
        report(name, &mut sim, diff);
    }
}
