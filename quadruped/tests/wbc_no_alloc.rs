//! A WBC tick (kinematics, QP build and solve, PD) allocates nothing after construction, counted by
//! the shared counting allocator; swing re-planning and sampling do not allocate either.

use nalgebra::Vector3;
use ocp_core::alloc_count::allocations_in;
use quadruped::robot::solo12::q0_standing;
use quadruped::wbc::{
    BaseReference, SwingParams, SwingSample, SwingTrajectory, WbcInput, WbcSettings, WholeBodyController,
};
use std::hint::black_box;

#[global_allocator]
static GLOBAL: ocp_core::alloc_count::CountingAllocator = ocp_core::alloc_count::CountingAllocator;

#[test]
fn wbc_tick_does_not_allocate() {
    let mut wbc = WholeBodyController::solo12(WbcSettings::default()).unwrap();
    let mut swing = SwingTrajectory::new(SwingParams::default(), 0.3).unwrap();
    let mut q = q0_standing();
    q[7] += 0.1;
    q[11] -= 0.2;
    let mut v = [0.0; 18];
    v[6] = 0.5;
    v[1] = 0.1;
    let forces = [Vector3::new(0.5, 0.0, 8.0); 4];
    let idle = SwingSample {
        position: Vector3::new(0.2, 0.15, 0.02),
        velocity: Vector3::zeros(),
        acceleration: Vector3::zeros(),
    };
    // warm up once (first-touch paths), then count
    let base = BaseReference { roll: 0.0, pitch: 0.0, height: Some(0.24) };
    let input = WbcInput { q: &q, v: &v, contacts: [true, false, false, true], forces, swing: [idle; 4], base };
    wbc.step(&input).unwrap();
    let n = allocations_in(|| {
        for k in 0..50 {
            let t = k as f64 * 0.001;
            swing.replan(t, [0.1, 0.1], [0.0; 2], [0.0; 2], [0.2, 0.1]).unwrap();
            let s = swing.sample(t + 0.001);
            let contacts = if k % 2 == 0 { [true, false, false, true] } else { [true; 4] };
            let input = WbcInput { q: &q, v: &v, contacts, forces, swing: [s; 4], base };
            black_box(wbc.step(&input).unwrap());
        }
    });
    assert_eq!(n, 0, "{n} allocations in 50 WBC ticks");
}
