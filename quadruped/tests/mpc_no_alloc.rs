//! After warm-up (two gait periods, so every node shape has been seen), an MPC cycle — shifting
//! the persistent horizon, updating every node, and solving — allocates nothing.

use ocp_core::alloc_count::allocations_in;
use ocp_solvers::{SolveArgs, Solver};
use quadruped::mpc::{Mpc, MpcSettings, OcpKind, Scenario};
use quadruped::planning::{BaseVelocity, Gait};

#[global_allocator]
static GLOBAL: ocp_core::alloc_count::CountingAllocator = ocp_core::alloc_count::CountingAllocator;

/// Allocations of one MPC cycle (prepare and solve) at 0.3 m/s; the input is built outside the
/// measurement (the caller's planning).
fn cycle_allocations(mpc: &mut Mpc, gait: &Gait, iterations: usize) -> usize {
    let sc = Scenario::new(gait.clone(), 16, 0.02, [0.3, 0.0], BaseVelocity::new(0.3, 0.0, 0.0)).unwrap();
    let input = sc.input();
    allocations_in(|| {
        mpc.prepare(&input).unwrap();
        let (solver, xs, us) = mpc.prepared().unwrap();
        solver.solve(SolveArgs::from_guess(xs, us).max_iter(iterations)).unwrap();
    })
}

#[test]
fn an_mpc_cycle_allocates_nothing_after_warm_up() {
    for kind in OcpKind::ALL {
        let mut mpc = Mpc::new(MpcSettings::new(kind)).unwrap();
        let mut gait = if kind == OcpKind::DtOptim {
            Gait::walking_trot(0.32, 0.02).unwrap()
        } else {
            Gait::trot(0.32, 0.02).unwrap()
        };
        let iterations = mpc.settings().iterations;
        for cycle in 0..48 {
            let n = cycle_allocations(&mut mpc, &gait, iterations);
            if cycle == 0 {
                assert!(n > 0, "the first cycle builds the problem: the counter must see it");
            }
            if cycle >= 32 {
                assert_eq!(n, 0, "{kind:?} cycle {cycle}: {n} allocations");
            }
            gait.roll();
        }
    }
}

#[test]
fn an_mpc_cycle_of_the_pace_and_the_bound_allocates_nothing_after_warm_up() {
    use quadruped::closed_loop::GaitPreset;
    for preset in [GaitPreset::Pace, GaitPreset::Bound] {
        for kind in OcpKind::ALL {
            let mut mpc = Mpc::new(MpcSettings::new(kind)).unwrap();
            let mut gait = preset.gait().unwrap();
            let iterations = mpc.settings().iterations;
            for cycle in 0..36 {
                let n = cycle_allocations(&mut mpc, &gait, iterations);
                if cycle >= 24 {
                    assert_eq!(n, 0, "{preset:?} {kind:?} cycle {cycle}: {n} allocations");
                }
                gait.roll();
            }
        }
    }
}
