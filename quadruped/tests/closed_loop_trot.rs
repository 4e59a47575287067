//! Smoke tests of the full loop (gait → footsteps → MPC → WBC → simulator): each of the four OCPs
//! trots from standing up to 0.3 m/s forward or sideways and 1 rad/s of yaw (the original's ramp)
//! without falling, stands still, and recovers from the paper's push. The full 10 s acceptance runs
//! (velocity error < 0.05 m/s) are the `walk` command's.

use quadruped::closed_loop::{run, LoopConfig};
use quadruped::mpc::OcpKind;

#[test]
fn every_ocp_trots_at_0_3_m_s_without_falling() {
    for ocp in OcpKind::ALL {
        let m = run(&LoopConfig::trot(ocp, 0.3, 6.0).unwrap()).unwrap();
        println!("{ocp:?}: {m:?}");
        assert!(!m.fell, "{ocp:?} fell at t = {} s", m.time);
        assert!((m.vx_mean - 0.3).abs() < 0.1, "{ocp:?}: mean forward velocity {} m/s", m.vx_mean);
    }
}

#[test]
fn every_ocp_follows_lateral_and_yaw_commands() {
    use quadruped::planning::{BaseVelocity, Gait};
    for ocp in OcpKind::ALL {
        for (cmd, what) in [(BaseVelocity::new(0.0, 0.3, 0.0), "vy 0.3"), (BaseVelocity::new(0.0, 0.0, 1.0), "wz 1")] {
            let m = run(&LoopConfig::new(ocp, Gait::trot(0.32, 0.02).unwrap(), cmd, 6.0)).unwrap();
            println!("{ocp:?} {what}: {m:?}");
            assert!(!m.fell, "{ocp:?} {what}: fell at t = {} s", m.time);
            assert!(m.steady_time > 1.0, "{ocp:?} {what}: window {} s", m.steady_time);
            assert!((m.vy_mean - cmd.vy).abs() < 0.06, "{ocp:?} {what}: mean vy {}", m.vy_mean);
            assert!((m.wz_mean - cmd.wz).abs() < 0.15, "{ocp:?} {what}: mean wz {}", m.wz_mean);
        }
    }
}

#[test]
fn the_first_steps_of_a_trot_land_under_the_shoulders_without_twisting_the_base() {
    // The feet that the gait has in swing at t = 0 lift off from standing: each first landing is
    // within 2 cm of where it lifted off (the command is still 0 at 0.3 s of the ramp) and the
    // heading stays within 0.03 rad. (Once, these swings started from an unset state and landed
    // 10 cm out, and the footstep OCP's landing points followed the feet in the air: 0.2 rad of
    // yaw in the first step.)
    use quadruped::closed_loop::run_observed;
    for ocp in OcpKind::ALL {
        let cfg = LoopConfig::trot(ocp, 0.3, 0.6).unwrap();
        let (mut start, mut landed, mut prev) = (None::<[[f64; 3]; 4]>, [None::<[f64; 3]>; 4], [true; 4]);
        let mut max_yaw = 0.0f64;
        run_observed(&cfg, &mut |s| {
            let p = s.foot_positions.map(|p| [p[0], p[1], p[2]]);
            start.get_or_insert(p);
            for i in 0..4 {
                if s.contacts[i] && !prev[i] && landed[i].is_none() {
                    landed[i] = Some(p[i]);
                }
            }
            prev = s.contacts;
            let (qz, qw) = (s.q[5], s.q[6]);
            max_yaw = max_yaw.max((2.0 * qz.atan2(qw)).abs());
        })
        .unwrap();
        let start = start.unwrap();
        println!("{ocp:?}: first landings {landed:?}, from {start:?}, max |yaw| {max_yaw:.4} rad");
        assert!(max_yaw < 0.03, "{ocp:?}: the base twisted by {max_yaw} rad");
        let mut count = 0;
        for i in 0..4 {
            if let Some(l) = landed[i] {
                let d = ((l[0] - start[i][0]).powi(2) + (l[1] - start[i][1]).powi(2)).sqrt();
                assert!(d < 0.02, "{ocp:?} foot {i}: first landing {d} m from its lift-off point");
                count += 1;
            }
        }
        assert!(count >= 2, "{ocp:?}: only {count} feet landed in 0.6 s");
    }
}

#[test]
fn standing_in_the_closed_loop_drifts_less_than_a_centimetre_in_10_s() {
    for ocp in [OcpKind::Linear, OcpKind::Footstep] {
        let mut cfg = LoopConfig::trot(ocp, 0.0, 10.0).unwrap();
        cfg.gait = quadruped::planning::Gait::static_stand(0.32, 0.02).unwrap();
        let m = run(&cfg).unwrap();
        println!("{ocp:?} standing: {m:?}");
        assert!(!m.fell && m.base_drift < 0.01, "{ocp:?}: drift {} m", m.base_drift);
    }
}

#[test]
fn every_ocp_recovers_from_the_papers_lateral_push_while_trotting_in_place() {
    // −165 N for 11 ms on the base (Δv ≈ 0.73 m/s), Figs. 5–6 of the paper, at t = 2 s
    use nalgebra::Vector3;
    use quadruped::sim::{BaseWrench, WrenchFrame};
    for ocp in OcpKind::ALL {
        let mut cfg = LoopConfig::trot(ocp, 0.0, 5.0).unwrap();
        cfg.push = Some(BaseWrench {
            force: Vector3::new(0.0, -165.0, 0.0),
            torque: Vector3::zeros(),
            frame: WrenchFrame::Base,
            start: 2.0,
            duration: 0.011,
        });
        let m = run(&cfg).unwrap();
        println!("{ocp:?} pushed: {m:?}");
        assert!(!m.fell, "{ocp:?} fell at t = {} s after the push", m.time);
    }
}

#[test]
fn a_timing_gain_outside_0_1_is_refused() {
    for gain in [0.0, -0.5, 1.5, f64::NAN] {
        let mut cfg = LoopConfig::trot(OcpKind::DtOptim, 0.3, 0.1).unwrap();
        cfg.timing_gain = gain;
        let e = run(&cfg).unwrap_err();
        assert!(e.to_string().contains("timing gain must be in (0, 1]"), "{e}");
    }
}

#[test]
fn swing_feet_stay_off_the_ground_and_land_on_time_without_an_impact() {
    // the sole follows the swing bump: no ground contact during the swing (after its first 20 ms),
    // contact within 6 ms of the planned touchdown and no large impact (with the original's joint
    // PD on the measured state the feet hit the ground 33 ms early, bounced, and landed 11 ms
    // late at 175 N; now ≈ 45 N for one tick)
    use quadruped::closed_loop::run_observed;
    let cfg = LoopConfig::trot(OcpKind::Linear, 0.3, 3.0).unwrap();
    let mut prev = [true; 4];
    // ticks since the last switch of each foot's stance flag; whether it has pushed on the ground
    // since its touchdown
    let mut ticks = [0usize; 4];
    let mut touched = [false; 4];
    let (mut in_swing, mut peak, mut late, mut landings) = (0.0f64, 0.0f64, 0, 0);
    let m = run_observed(&cfg, &mut |s| {
        for i in 0..4 {
            let fz = s.contact_forces[i].z;
            ticks[i] = if prev[i] != s.contacts[i] { 1 } else { ticks[i] + 1 };
            if s.contacts[i] && ticks[i] == 1 {
                touched[i] = false;
            }
            touched[i] |= s.contacts[i] && fz > 1.0;
            if s.time > 1.0 {
                if !s.contacts[i] && ticks[i] > 20 {
                    in_swing = in_swing.max(fz);
                }
                if s.contacts[i] && ticks[i] <= 30 {
                    peak = peak.max(fz);
                }
                if s.contacts[i] && ticks[i] == 6 {
                    landings += 1;
                    if !touched[i] {
                        late += 1;
                    }
                }
            }
        }
        prev = s.contacts;
    })
    .unwrap();
    println!("{m:?}\nforce during swings {in_swing} N, touchdown peak {peak} N, {late} of {landings} landings late");
    assert!(!m.fell);
    assert!(landings >= 20, "{landings} landings");
    assert!(in_swing < 1.0, "a swing foot pushed on the ground with {in_swing} N");
    assert_eq!(late, 0, "{late} of {landings} landings more than 6 ms after the planned touchdown");
    assert!(peak < 80.0, "touchdown peak {peak} N");
}
