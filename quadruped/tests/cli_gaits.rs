//! Every gait of `walk --gait` is offered without a warning, with its period in the help, and the
//! pace walks from the command line (the closed-loop tests of each gait are in
//! `closed_loop_gaits.rs`).

mod cli_support;
use cli_support::{fresh_dir, quadruped, text};

#[test]
fn every_gait_is_in_the_help_with_its_period_and_none_is_warned_about() {
    let help = text(&quadruped(&["walk", "--help"]).stdout);
    for (gait, period) in [("trot", "0.32 s"), ("walk", "0.64 s"), ("pace", "0.24 s"), ("bound", "0.24 s")] {
        let line = help.lines().find(|l| l.trim_start().starts_with(&format!("- {gait}:"))).unwrap_or("");
        assert!(line.contains(period), "walk --help on {gait}: {help}");
        assert!(!line.contains("no controller"), "walk --help on {gait}: {help}");
    }
    let dir = fresh_dir("cli-gaits", "pace");
    // the CLI's default OCP (footstep), joint limits on
    let out = quadruped(&["walk", "--gait", "pace", "--duration", "1", "--json", "--out", dir.to_str().unwrap()]);
    let (stdout, stderr) = (text(&out.stdout), text(&out.stderr));
    assert!(out.status.success(), "stderr: {stderr}");
    assert!(!stderr.contains("warning"), "stderr: {stderr}");
    let summary: serde_json::Value = serde_json::from_str(stdout.trim()).unwrap();
    assert_eq!(summary["gait"], "pace");
    assert_eq!(summary["fell"], false, "{stdout}");
    let _ = std::fs::remove_dir_all(&dir);
}
