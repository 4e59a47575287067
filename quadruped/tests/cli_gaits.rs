//! The gaits no controller stabilises yet (pace, bound) are marked in `walk --help` and warned
//! about when chosen.

mod cli_support;
use cli_support::{fresh_dir, quadruped, text};

#[test]
fn pace_and_bound_are_marked_in_the_help_and_warned_about() {
    let help = text(&quadruped(&["walk", "--help"]).stdout);
    for gait in ["pace", "bound"] {
        let line = help.lines().find(|l| l.trim_start().starts_with(&format!("- {gait}:"))).unwrap_or("");
        assert!(line.contains("no controller stabilises it yet"), "walk --help on {gait}: {help}");
    }
    let trot = help.lines().find(|l| l.trim_start().starts_with("- trot:")).unwrap_or("");
    assert!(!trot.is_empty() && !trot.contains("no controller"), "{help}");
    let dir = fresh_dir("cli-gaits", "pace");
    let out = quadruped(&["walk", "--gait", "pace", "--duration", "0.2", "--out", dir.to_str().unwrap()]);
    let err = text(&out.stderr);
    assert!(err.contains("warning: no controller stabilises the pace gait yet"), "stderr: {err}");
    let _ = std::fs::remove_dir_all(&dir);
}
