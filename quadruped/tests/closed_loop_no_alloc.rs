//! After warm-up (two gait periods), the closed-loop controller's ticks — MPC cycles (gait,
//! footholds, reference, solve, swings) and whole-body ticks — allocate nothing.

use ocp_core::alloc_count::allocations_in;
use quadruped::closed_loop::{GaitPreset, LocomotionController, Measurement};
use quadruped::mpc::OcpKind;
use quadruped::planning::BaseVelocity;
use quadruped::robot::solo12::q0_standing;
use quadruped::sim::{BuiltinSimulator, SimConfig, Simulator};

#[global_allocator]
static GLOBAL: ocp_core::alloc_count::CountingAllocator = ocp_core::alloc_count::CountingAllocator;

#[test]
fn the_controllers_ticks_allocate_nothing_after_warm_up() {
    for ocp in OcpKind::ALL {
        let config = GaitPreset::Trot.config(ocp, BaseVelocity::new(0.3, 0.0, 0.0), 2.0).unwrap();
        let mut sim = BuiltinSimulator::solo12(SimConfig::default()).unwrap();
        sim.reset(&q0_standing(), &[0.0; 18]).unwrap();
        let mut controller = LocomotionController::new(&config, sim.control_period()).unwrap();
        let mut tau = [0.0; 12];
        let mut tick = |sim: &mut BuiltinSimulator, tau: &mut [f64; 12]| {
            let feet = std::array::from_fn(|i| sim.contacts()[i].position);
            let n = allocations_in(|| {
                *tau = controller.tick(&Measurement { q: sim.q(), v: sim.v(), feet }).unwrap().tau;
            });
            sim.step(tau).unwrap();
            n
        };
        // two periods of 0.32 s at 1 kHz, then one more period counted (16 MPC cycles)
        for _ in 0..640 {
            tick(&mut sim, &mut tau);
        }
        let n: usize = (0..320).map(|_| tick(&mut sim, &mut tau)).sum();
        assert_eq!(n, 0, "{ocp:?}: {n} allocations in 320 ticks after warm-up");
    }
}
