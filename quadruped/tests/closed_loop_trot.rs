//! Smoke test of the full loop (gait → footsteps → MPC → WBC → simulator): each of the four OCPs
//! trots from standing up to 0.3 m/s (the original's ramp from 0.96 s at 0.1 m/s²) and keeps
//! going without falling. The full acceptance runs (10 s, velocity error < 0.05 m/s) belong to the
//! `walk` command.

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
fn footstep_and_dt_ocps_recover_from_the_papers_lateral_push_while_trotting_in_place() {
    // −165 N for 11 ms on the base (Δv ≈ 0.73 m/s), Figs. 5–6 of the paper, at t = 2 s
    use nalgebra::Vector3;
    use quadruped::sim::{BaseWrench, WrenchFrame};
    for ocp in [OcpKind::Footstep, OcpKind::DtOptim] {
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
