//! The WBC in the loop with the built-in simulator: fed constant MPC-like standing forces m·g/4 it
//! keeps Solo-12 standing for 2 s (base height change < 1 cm, level base), also from a perturbed start.

use nalgebra::Vector3;
use quadruped::robot::solo12::q0_standing;
use quadruped::sim::{BuiltinSimulator, SimConfig, Simulator};
use quadruped::wbc::{BaseReference, SwingSample, WbcInput, WbcSettings, WholeBodyController};

struct Run {
    max_dz: f64,
    max_tilt: f64,
    max_xy: f64,
    max_tau: f64,
    qp_iterations: usize,
    final_dz: f64,
    final_tilt: f64,
}

fn stand(q0: [f64; 19], v0: [f64; 18], seconds: f64, settings: WbcSettings, height: Option<f64>) -> Run {
    let mut sim = BuiltinSimulator::solo12(SimConfig::default()).unwrap();
    sim.reset(&q0, &v0).unwrap();
    let mut wbc = WholeBodyController::solo12(settings).unwrap();
    let mg = wbc.model().total_mass() * 9.81;
    let z0 = q0_standing()[2];
    let idle = SwingSample { position: Vector3::zeros(), velocity: Vector3::zeros(), acceleration: Vector3::zeros() };
    let mut run =
        Run { max_dz: 0.0, max_tilt: 0.0, max_xy: 0.0, max_tau: 0.0, qp_iterations: 0, final_dz: 0.0, final_tilt: 0.0 };
    let steps = (seconds / sim.control_period()).round() as usize;
    for _ in 0..steps {
        let (q, v) = (sim.q().to_vec(), sim.v().to_vec());
        let input = WbcInput {
            q: &q,
            v: &v,
            contacts: [true; 4],
            forces: [Vector3::new(0.0, 0.0, mg / 4.0); 4],
            swing: [idle; 4],
            base: BaseReference { height, ..BaseReference::default() },
        };
        let out = wbc.step(&input).expect("WBC tick");
        run.max_tau = out.tau.iter().fold(run.max_tau, |m, t| m.max(t.abs()));
        run.qp_iterations = run.qp_iterations.max(out.report.iterations);
        let tau = out.tau;
        sim.step(&tau).unwrap();
        let q = sim.q();
        run.max_dz = run.max_dz.max((q[2] - z0).abs());
        run.max_xy = run.max_xy.max(q[0].hypot(q[1]));
        // tilt of the base z axis: 2·asin(√(qx² + qy²)) (exact also for tiny tilts)
        run.final_tilt = 2.0 * q[3].hypot(q[4]).min(1.0).asin();
        run.final_dz = q[2] - z0;
        run.max_tilt = run.max_tilt.max(run.final_tilt);
        assert!(!sim.has_fallen());
    }
    run
}

#[test]
fn wbc_keeps_solo12_standing_for_two_seconds() {
    let run = stand(q0_standing(), [0.0; 18], 2.0, WbcSettings::default(), None);
    println!(
        "standing 2 s: max |Δz| {:.2e} m, max xy drift {:.2e} m, max tilt {:.2e} rad, max |τ| {:.3} N·m, max QP iterations {}",
        run.max_dz, run.max_xy, run.max_tilt, run.max_tau, run.qp_iterations
    );
    assert!(run.max_dz < 0.01, "height change {}", run.max_dz);
    assert!(run.max_xy < 0.01, "drift {}", run.max_xy);
    assert!(run.max_tilt < 0.02, "tilt {}", run.max_tilt);
    assert!(run.max_tau <= 2.5);
}

/// From a perturbed start (dropped 3 mm, lateral and roll/pitch velocity) constant forces alone cannot
/// stabilise the base: with the force-tracking weight 1000 the net wrench is pinned to the MPC's, so the
/// base runs open loop until the MPC replans (the closed loop's job). With the force weight lowered to 1
/// the WBC's own tasks (base height and roll/pitch, posture) bring the robot back level to the
/// reference height: this checks the signs and gains of those tasks in the loop.
#[test]
fn wbc_tasks_recover_level_standing_from_a_perturbed_start() {
    let mut q0 = q0_standing();
    q0[2] += 0.003;
    let mut v0 = [0.0; 18];
    v0[1] = 0.05;
    v0[3] = 0.3;
    v0[4] = -0.2;
    let settings = WbcSettings { force_weight: 1.0, ..WbcSettings::default() };
    let run = stand(q0, v0, 2.0, settings, Some(q0_standing()[2]));
    println!(
        "perturbed start: max |Δz| {:.2e} m, final Δz {:.2e} m, max tilt {:.2e} rad, final tilt {:.2e} rad, max |τ| {:.3} N·m",
        run.max_dz, run.final_dz, run.max_tilt, run.final_tilt, run.max_tau
    );
    assert!(run.max_dz < 0.01, "height change {}", run.max_dz);
    assert!(run.final_dz.abs() < 1e-3, "final height error {}", run.final_dz);
    assert!(run.final_tilt < 1e-3, "final tilt {}", run.final_tilt);
}
