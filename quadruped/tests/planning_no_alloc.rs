//! `Gait::roll`, the gait queries, the footstep planner and the reference update allocate nothing,
//! counted by a thread-local counting allocator.

use nalgebra::Vector3;
use quadruped::planning::{
    BaseVelocity, Foot, FootholdPlan, FootstepInput, FootstepParams, FootstepPlanner, Gait, ReferenceParams,
    ReferenceTrajectory, VelocityCommand,
};
use std::hint::black_box;

use ocp_core::alloc_count::allocations_in as allocations;

#[global_allocator]
static GLOBAL: ocp_core::alloc_count::CountingAllocator = ocp_core::alloc_count::CountingAllocator;

#[test]
fn planning_hot_paths_do_not_allocate() {
    let mut gait = Gait::walking_trot(0.32, 0.02).unwrap();
    let planner = FootstepPlanner::new(FootstepParams::default()).unwrap();
    let mut plan = FootholdPlan::new();
    let mut reference = ReferenceTrajectory::new(16, ReferenceParams::default()).unwrap();
    let command = VelocityCommand::with_default_ramp(BaseVelocity::new(0.3, 0.1, 0.5)).unwrap();
    let input = FootstepInput {
        feet: [Vector3::new(0.19, 0.15, 0.0); 4],
        velocity: Vector3::new(0.25, 0.05, 0.0),
        velocity_ref: Vector3::new(0.3, 0.1, 0.0),
        angular_velocity_ref: Vector3::new(0.0, 0.0, 0.5),
        com_height: 0.2,
    };
    let x0 = [0.0; 12];
    let n = allocations(|| {
        for step in 0..64 {
            gait.roll();
            for k in 0..20 {
                black_box(gait.contacts(k));
                black_box(gait.touchdown_nodes(k));
                black_box(gait.liftoff_nodes(k));
                black_box(gait.phase_at(k));
            }
            for foot in Foot::ALL {
                black_box(gait.time_to_touchdown(foot));
                black_box(gait.time_to_liftoff(foot));
                black_box(gait.swing_duration(foot));
                black_box(gait.stance_duration(foot));
            }
            black_box(gait.phases(24).map(|p| p.nodes).sum::<usize>());
            planner.plan_into(&gait, 16, &input, &mut plan).unwrap();
            black_box(planner.plan(&gait, &input).unwrap());
            let v = command.value_at(step as f64 * 0.02);
            reference.update(&x0, v).unwrap();
        }
    });
    assert_eq!(n, 0, "planning allocated {n} times");
}
