//! Open-loop checks of the four OCPs through the MPC: standing forces, trot forces inside the
//! cone, footsteps moving toward the heuristic, and the Δt OCP lengthening the stance under a
//! lateral perturbation while holding its bounds.

use nalgebra::Vector3;
use ocp_solvers::Solver;
use quadruped::centroidal::FrictionCone;
use quadruped::mpc::*;
use quadruped::planning::*;

struct Scenario {
    gait: Gait,
    refs: Vec<[f64; 12]>,
    footholds: Vec<[[f64; 2]; 4]>,
    state: [f64; 12],
    feet: [[f64; 2]; 4],
}

fn scenario(gait: Gait, state: [f64; 12], command: BaseVelocity, n: usize) -> Scenario {
    let feet = [[0.1946, 0.15005], [0.1946, -0.15005], [-0.1946, 0.15005], [-0.1946, -0.15005]];
    let mut refs = ReferenceTrajectory::new(n, ReferenceParams::default()).unwrap();
    refs.update(&state, command).unwrap();
    let planner = FootstepPlanner::new(FootstepParams::default()).unwrap();
    let input = FootstepInput {
        feet: feet.map(|f| Vector3::new(f[0], f[1], 0.0)),
        velocity: Vector3::new(state[6], state[7], state[8]),
        velocity_ref: Vector3::new(command.vx, command.vy, 0.0),
        angular_velocity_ref: Vector3::new(0.0, 0.0, command.wz),
        com_height: state[2],
    };
    let plan = planner.plan(&gait, &input).unwrap();
    let footholds = footholds_from_plan(&plan, n, &feet);
    Scenario { gait, refs: refs.states().to_vec(), footholds, state, feet }
}

fn standing_state(vx: f64, vy: f64) -> [f64; 12] {
    let mut x = [0.0; 12];
    x[2] = 0.2027682;
    x[6] = vx;
    x[7] = vy;
    x
}

fn run(kind: OcpKind, sc: &Scenario) -> (Mpc, MpcOutput) {
    let mut mpc = Mpc::new(MpcSettings::new(kind)).unwrap();
    let input = MpcInput {
        state: sc.state,
        feet: sc.feet,
        foot_velocity: [[0.0; 2]; 4],
        foot_acceleration: [[0.0; 2]; 4],
        gait: &sc.gait,
        references: &sc.refs,
        footholds: &sc.footholds,
    };
    let out = mpc.solve(&input).unwrap();
    (mpc, out)
}

#[test]
fn standing_forces_carry_the_weight_evenly() {
    for kind in OcpKind::ALL {
        let sc = scenario(
            Gait::static_stand(0.32, 0.02).unwrap(),
            standing_state(0.0, 0.0),
            BaseVelocity::new(0.0, 0.0, 0.0),
            16,
        );
        let (mpc, out) = run(kind, &sc);
        let mg = mpc.settings().params.mass * mpc.settings().params.gravity;
        let fz: Vec<f64> = (0..4).map(|i| out.forces[3 * i + 2]).collect();
        let total: f64 = fz.iter().sum();
        assert!((total - mg).abs() < 0.01 * mg, "{kind:?}: Σfz = {total}, mg = {mg}");
        for f in &fz {
            assert!((f - mg / 4.0).abs() < 0.01 * mg / 4.0 + 0.05, "{kind:?}: uneven split {fz:?}");
        }
    }
}

#[test]
fn trotting_forces_stay_inside_the_cone() {
    for kind in OcpKind::ALL {
        let sc =
            scenario(Gait::trot(0.32, 0.02).unwrap(), standing_state(0.3, 0.0), BaseVelocity::new(0.3, 0.0, 0.0), 16);
        let (mpc, out) = run(kind, &sc);
        let p = &mpc.settings().params;
        let cone = FrictionCone { mu: p.mu, min_fz: p.min_fz, max_fz: p.max_fz, weight: 1.0 };
        let c0 = sc.gait.contacts(0);
        let mut worst = f64::MIN;
        for i in 0..4 {
            if c0[i] {
                worst = worst.max(cone.violation(&Vector3::new(
                    out.forces[3 * i],
                    out.forces[3 * i + 1],
                    out.forces[3 * i + 2],
                )));
            }
        }
        println!("{kind:?}: status {:?}, worst cone violation {worst:.4} N, forces {:?}", out.status, out.forces);
        assert!(worst < 0.5, "{kind:?}: cone violated by {worst} N");
    }
}

#[test]
fn footstep_ocp_moves_footholds_toward_the_heuristic() {
    for kind in [OcpKind::Footstep, OcpKind::DtOptim] {
        let sc =
            scenario(Gait::trot(0.32, 0.02).unwrap(), standing_state(0.3, 0.0), BaseVelocity::new(0.3, 0.0, 0.0), 16);
        let (_, out) = run(kind, &sc);
        let swing: Vec<usize> = (0..4).filter(|&i| !sc.gait.contacts(0)[i]).collect();
        assert!(!swing.is_empty());
        for i in swing {
            let target = sc.footholds[0][i];
            let d0 = ((sc.feet[i][0] - target[0]).powi(2) + (sc.feet[i][1] - target[1]).powi(2)).sqrt();
            let d1 = ((out.footholds[i][0] - target[0]).powi(2) + (out.footholds[i][1] - target[1]).powi(2)).sqrt();
            println!("{kind:?} foot {i}: initial distance {d0:.4} m → optimised {d1:.4} m");
            assert!(d1 < 0.5 * d0, "{kind:?} foot {i}: {d0} → {d1}");
        }
    }
}

#[test]
fn dt_ocp_lengthens_the_four_contact_phase_under_a_lateral_push_and_holds_its_bounds() {
    // walking trot: [1 all, 7 FL+HR, 1 all, 7 FR+HL]; node 8 starts a 4-contact phase
    let nominal = 0.02;
    let four_contact_dt = |vy: f64| {
        let sc = scenario(
            Gait::walking_trot(0.32, nominal).unwrap(),
            standing_state(0.0, vy),
            BaseVelocity::new(0.0, 0.0, 0.0),
            16,
        );
        assert_eq!(sc.gait.contacts(8), [true; 4]);
        let (mpc, out) = run(OcpKind::DtOptim, &sc);
        let (lo, hi) = mpc.settings().dt_bounds;
        for &(k, dt) in &out.phase_dts {
            assert!(dt >= lo * nominal && dt <= hi * nominal, "phase at node {k}: dt {dt} outside the bounds");
        }
        out.phase_dts.iter().find(|(k, _)| *k == 8).map(|(_, dt)| *dt).unwrap()
    };
    let calm = four_contact_dt(0.0);
    let pushed = four_contact_dt(0.7);
    println!("4-contact phase Δt: {calm:.4} s at rest, {pushed:.4} s after a 0.7 m/s lateral push");
    assert!((calm - nominal).abs() < 1e-6);
    assert!(pushed > 1.2 * nominal, "the stance phase must lengthen: {pushed}");
}

/// Cycles the MPC along its own prediction for two gait periods: from the second cycle on the
/// horizon is shifted in place, and every cycle's problem is the one a freshly built MPC makes
/// from the same input (the fresh solution has the same cost in both problems). For the convex or
/// nearly convex OCPs both also converge to the same forces; the Δt OCP is non-convex (its
/// solutions depend on the warm start), so only the problems are compared there.
#[test]
fn shifting_in_place_matches_a_fresh_build_every_cycle() {
    for kind in OcpKind::ALL {
        let mut settings = MpcSettings::new(kind);
        settings.iterations = 100;
        let mut persistent = Mpc::new(settings.clone()).unwrap();
        let mut gait = if kind == OcpKind::DtOptim {
            Gait::walking_trot(0.32, 0.02).unwrap()
        } else {
            Gait::trot(0.32, 0.02).unwrap()
        };
        let mut state = standing_state(0.3, 0.0);
        for cycle in 0..32 {
            let mut sc = scenario(gait.clone(), state, BaseVelocity::new(0.3, 0.0, 0.0), 16);
            sc.state = state;
            let input = MpcInput {
                state: sc.state,
                feet: sc.feet,
                foot_velocity: [[0.0; 2]; 4],
                foot_acceleration: [[0.0; 2]; 4],
                gait: &sc.gait,
                references: &sc.refs,
                footholds: &sc.footholds,
            };
            let a = persistent.solve(&input).unwrap();
            assert_eq!(a.shifted, cycle > 0, "{kind:?} cycle {cycle}");
            let mut fresh = Mpc::new(settings.clone()).unwrap();
            let b = fresh.solve(&input).unwrap();
            // same problem: the fresh solution costs the same in both
            let (sb, _, _) = fresh.prepared().unwrap();
            let (xb, ub) = (sb.xs().to_vec(), sb.us().to_vec());
            let cost_fresh = sb.problem_mut().calc(&xb, &ub).unwrap();
            let (sa, _, _) = persistent.prepared().unwrap();
            let cost_persistent = sa.problem_mut().calc(&xb, &ub).unwrap();
            assert!(
                (cost_fresh - cost_persistent).abs() <= 1e-12 * cost_fresh.abs().max(1.0),
                "{kind:?} cycle {cycle}: {cost_fresh} vs {cost_persistent}"
            );
            if kind != OcpKind::DtOptim {
                assert!(
                    a.status.converged() && b.status.converged(),
                    "{kind:?} cycle {cycle}: {:?} {:?}",
                    a.status,
                    b.status
                );
                // both stop at |d1 + ½d2| < 1e-9: with the force weight w_f² = 1e-4 the converged forces
                // are determined to √(2·1e-9 / 1e-4) ≈ 4.5e-3 N; a stale reference would differ by ≫ 0.1 N
                let diff = a.forces.iter().zip(&b.forces).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max);
                assert!(diff < 5e-3, "{kind:?} cycle {cycle}: forces differ by {diff}");
            }
            state = a.predicted[1];
            state[0] = 0.0; // the local frame follows the base
            state[1] = 0.0;
            gait.roll();
        }
    }
}
