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
