//! The three layers in one loop, standing: the linear MPC (50 Hz) plans the contact forces from
//! the simulator's state, the whole-body controller (1 kHz) turns them into torques, the built-in
//! simulator integrates. Solo-12 must stay up and level for 2 s, with the planned forces carrying
//! its weight, also when started with a push (base velocity) that the MPC must reject. (Trotting
//! closed loops are the next step of the closed-loop issue.)

use nalgebra::{UnitQuaternion, Vector3};
use quadruped::mpc::{Mpc, MpcInput, MpcSettings, OcpKind};
use quadruped::planning::{BaseVelocity, Gait, ReferenceParams, ReferenceTrajectory};
use quadruped::robot::solo12::q0_standing;
use quadruped::robot::{center_of_mass, Data};
use quadruped::sim::{BuiltinSimulator, SimConfig, Simulator};
use quadruped::wbc::{BaseReference, SwingSample, WbcInput, WbcSettings, WholeBodyController};

#[test]
fn mpc_wbc_and_simulator_keep_solo12_standing() {
    let (dz, tilt, v_end) = stand([0.0; 18]);
    assert!(dz < 0.01 && tilt < 0.05 && v_end < 1e-3, "max |Δz| {dz}, max tilt {tilt}, final speed {v_end}");
}

#[test]
fn the_loop_rejects_a_push_while_standing() {
    // base velocity 0.15 m/s sideways and 0.5 rad/s in roll at t = 0
    let mut v0 = [0.0; 18];
    v0[1] = 0.15;
    v0[3] = 0.5;
    let (dz, tilt, v_end) = stand(v0);
    assert!(dz < 0.02 && tilt < 0.1 && v_end < 0.02, "max |Δz| {dz}, max tilt {tilt}, final speed {v_end}");
}

/// Runs 2 s; returns the largest base-height change, the largest roll/pitch, the final base speed.
fn stand(v0: [f64; 18]) -> (f64, f64, f64) {
    let mut sim = BuiltinSimulator::solo12(SimConfig::default()).unwrap();
    sim.reset(&q0_standing(), &v0).unwrap();
    let mut wbc = WholeBodyController::solo12(WbcSettings::default()).unwrap();
    let mut data = Data::new(wbc.model());
    let gait = Gait::static_stand(0.32, 0.02).unwrap();
    let n = 16;
    let mut mpc = Mpc::new(MpcSettings::new(OcpKind::Linear)).unwrap();
    let z0 = sim.q()[2];
    let com0 = center_of_mass(wbc.model(), &mut data, sim.q()).unwrap();
    let mut refs =
        ReferenceTrajectory::new(n, ReferenceParams { height: com0[2], ..ReferenceParams::default() }).unwrap();
    let idle = SwingSample { position: Vector3::zeros(), velocity: Vector3::zeros(), acceleration: Vector3::zeros() };
    let mut forces = [Vector3::zeros(); 4];
    let mg = wbc.model().total_mass() * 9.81;
    let (mut max_dz, mut max_tilt) = (0.0f64, 0.0f64);
    for tick in 0..2000 {
        let (q, v) = (sim.q().to_vec(), sim.v().to_vec());
        if tick % 20 == 0 {
            // centroidal state in the local frame L (yaw-only, origin at the base xy)
            let rot = UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(q[6], q[3], q[4], q[5]));
            let (roll, pitch, yaw) = rot.euler_angles();
            let com = center_of_mass(wbc.model(), &mut data, &q).unwrap();
            let lin = rot * Vector3::new(v[0], v[1], v[2]);
            let ang = rot * Vector3::new(v[3], v[4], v[5]);
            let state = [
                com[0] - q[0],
                com[1] - q[1],
                com[2],
                roll,
                pitch,
                yaw,
                lin[0],
                lin[1],
                lin[2],
                ang[0],
                ang[1],
                ang[2],
            ];
            let feet: [[f64; 2]; 4] = std::array::from_fn(|i| {
                let p = sim.contacts()[i].position;
                [p[0] - q[0], p[1] - q[1]]
            });
            refs.update(&state, BaseVelocity::new(0.0, 0.0, 0.0)).unwrap();
            let footholds = vec![feet; n + 1];
            let input = MpcInput {
                state,
                feet,
                foot_velocity: [[0.0; 2]; 4],
                foot_acceleration: [[0.0; 2]; 4],
                gait: &gait,
                references: refs.states(),
                footholds: &footholds,
            };
            let out = mpc.solve(&input).unwrap();
            forces =
                std::array::from_fn(|i| Vector3::new(out.forces[3 * i], out.forces[3 * i + 1], out.forces[3 * i + 2]));
            let total: f64 = forces.iter().map(|f| f[2]).sum();
            assert!((total - mg).abs() < 0.05 * mg, "tick {tick}: planned Σf_z = {total}, m g = {mg}");
        }
        let input =
            WbcInput { q: &q, v: &v, contacts: [true; 4], forces, swing: [idle; 4], base: BaseReference::default() };
        let tau = wbc.step(&input).unwrap().tau;
        sim.step(&tau).unwrap();
        let q = sim.q();
        let rot = UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(q[6], q[3], q[4], q[5]));
        let (r, p, _) = rot.euler_angles();
        max_dz = max_dz.max((q[2] - z0).abs());
        max_tilt = max_tilt.max(r.abs().max(p.abs()));
        assert!(!sim.has_fallen(), "fell at tick {tick}");
    }
    let v = sim.v();
    let v_end = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    println!("closed-loop standing from v0 = {:?}: max |Δz| {max_dz:.2e} m, max tilt {max_tilt:.2e} rad, final speed {v_end:.2e} m/s", &v0[..6]);
    (max_dz, max_tilt, v_end)
}
