//! Simulator interface behaviour: determinism, torque clipping, fall detection, typed errors, and no
//! heap allocation in `step` (counted by a global allocator wrapper).

#![allow(clippy::needless_range_loop)]

use nalgebra::Vector3;
use quadruped::robot::solo12::{q0_standing, Q0_JOINTS};
use quadruped::sim::{BaseWrench, BuiltinSimulator, SimConfig, SimError, Simulator, WrenchFrame};

#[global_allocator]
static GLOBAL: ocp_core::alloc_count::CountingAllocator = ocp_core::alloc_count::CountingAllocator;

fn pd(sim: &BuiltinSimulator, tau: &mut [f64; 12]) {
    for j in 0..12 {
        tau[j] = 6.0 * (Q0_JOINTS[j] - sim.q()[7 + j]) - 0.3 * sim.v()[6 + j];
    }
}

fn run(seconds: usize) -> Vec<f64> {
    let mut sim = BuiltinSimulator::solo12(SimConfig::default()).unwrap();
    let mut q = q0_standing();
    q[2] += 0.01;
    sim.reset(&q, &[0.0; 18]).unwrap();
    sim.apply_base_wrench(BaseWrench {
        force: Vector3::new(0.0, -20.0, 0.0),
        torque: Vector3::zeros(),
        frame: WrenchFrame::Base,
        start: 0.2,
        duration: 0.05,
    })
    .unwrap();
    let mut tau = [0.0; 12];
    for _ in 0..seconds * 1000 {
        pd(&sim, &mut tau);
        sim.step(&tau).unwrap();
    }
    sim.q().iter().chain(sim.v()).copied().collect()
}

#[test]
fn simulation_is_deterministic() {
    assert_eq!(run(1), run(1));
}

#[test]
fn step_does_not_allocate() {
    let mut sim = BuiltinSimulator::solo12(SimConfig::default()).unwrap();
    sim.reset(&q0_standing(), &[0.0; 18]).unwrap();
    sim.apply_base_wrench(BaseWrench {
        force: Vector3::new(5.0, 0.0, 0.0),
        torque: Vector3::new(0.0, 0.0, 0.1),
        frame: WrenchFrame::World,
        start: 0.0,
        duration: 0.1,
    })
    .unwrap();
    let mut tau = [0.0; 12];
    pd(&sim, &mut tau);
    sim.step(&tau).unwrap();
    let n = ocp_core::alloc_count::allocations_in(|| {
        for _ in 0..200 {
            pd(&sim, &mut tau);
            sim.step(&tau).unwrap();
        }
    });
    assert_eq!(n, 0, "step allocated");
}

#[test]
fn torques_are_clipped_and_limits_validated() {
    let mut sim = BuiltinSimulator::solo12(SimConfig::default()).unwrap();
    sim.reset(&q0_standing(), &[0.0; 18]).unwrap();
    let mut tau = [0.0; 12];
    tau[0] = 10.0;
    tau[1] = -3.0;
    tau[2] = 1.0;
    sim.step(&tau).unwrap();
    assert_eq!(&sim.applied_torques()[..3], &[2.5, -2.5, 1.0]);
    let cfg = SimConfig { torque_limit: 2.7, ..Default::default() };
    assert!(BuiltinSimulator::solo12(cfg).is_ok());
    let cfg = SimConfig { torque_limit: 2.8, ..Default::default() };
    assert!(matches!(BuiltinSimulator::solo12(cfg), Err(SimError::InvalidParameter(_))));
    let cfg = SimConfig { substeps: 0, ..Default::default() };
    assert!(BuiltinSimulator::solo12(cfg).is_err());
    let cfg = SimConfig { control_period: f64::NAN, ..Default::default() };
    assert!(BuiltinSimulator::solo12(cfg).is_err());
}

#[test]
fn bad_inputs_are_typed_errors() {
    let mut sim = BuiltinSimulator::solo12(SimConfig::default()).unwrap();
    assert!(matches!(sim.reset(&[0.0; 5], &[0.0; 18]), Err(SimError::WrongSize { .. })));
    let mut q = q0_standing();
    q[0] = f64::INFINITY;
    assert!(matches!(sim.reset(&q, &[0.0; 18]), Err(SimError::NonFinite { .. })));
    let mut q = q0_standing();
    q[6] = 0.0;
    assert!(matches!(sim.reset(&q, &[0.0; 18]), Err(SimError::Robot(_))));
    sim.reset(&q0_standing(), &[0.0; 18]).unwrap();
    assert!(matches!(sim.step(&[0.0; 11]), Err(SimError::WrongSize { .. })));
    let mut tau = [0.0; 12];
    tau[3] = f64::NAN;
    assert!(matches!(sim.step(&tau), Err(SimError::NonFinite { .. })));
    let w = BaseWrench {
        force: Vector3::zeros(),
        torque: Vector3::zeros(),
        frame: WrenchFrame::World,
        start: 0.0,
        duration: 0.0,
    };
    assert!(sim.apply_base_wrench(w).is_err());
    let w = BaseWrench { duration: 1.0, ..w };
    for _ in 0..8 {
        sim.apply_base_wrench(w).unwrap();
    }
    assert!(matches!(sim.apply_base_wrench(w), Err(SimError::TooManyWrenches(8))));
    sim.clear_wrenches();
    assert!(sim.apply_base_wrench(w).is_ok());
    assert!(quadruped::sim::BuiltinSimulator::new(quadruped::robot::solo12(), &["NOPE"], SimConfig::default()).is_err());
}

/// Without torques the legs fold and the base sinks: the fall flag is raised; standing under the PD it is not.
#[test]
fn fall_is_detected() {
    let mut sim = BuiltinSimulator::solo12(SimConfig::default()).unwrap();
    sim.reset(&q0_standing(), &[0.0; 18]).unwrap();
    for _ in 0..1500 {
        sim.step(&[0.0; 12]).unwrap();
    }
    assert!(sim.has_fallen(), "base z {}", sim.q()[2]);
    sim.reset(&q0_standing(), &[0.0; 18]).unwrap();
    assert!(!sim.has_fallen());
    let mut tau = [0.0; 12];
    for _ in 0..1500 {
        pd(&sim, &mut tau);
        sim.step(&tau).unwrap();
    }
    assert!(!sim.has_fallen());
    assert_eq!((sim.nq(), sim.nv(), sim.nu()), (19, 18, 12));
    assert!((sim.control_period() - 1e-3).abs() < 1e-15);
}
