//! `--sim`: without the `mujoco` feature, asking for MuJoCo is an error that gives the set-up
//! command and writes nothing; with it, `walk --sim mujoco --json` walks and names its simulator.

mod cli_support;
use cli_support::{fresh_dir, quadruped, text};

#[cfg(not(feature = "mujoco"))]
#[test]
fn mujoco_without_the_feature_says_how_to_enable_it() {
    for args in [
        vec!["walk", "--sim", "mujoco", "--duration", "1"],
        vec!["region", "--sim", "mujoco", "--grid", "2", "--ocp", "linear", "--plane", "vx-vy"],
        vec!["perturb", "--sim", "mujoco", "--ocp", "footstep"],
        vec!["study", "--sim", "mujoco", "--quick"],
    ] {
        let dir = fresh_dir("cli-sim", args[0]);
        let mut a = args.clone();
        a.extend(["--out", dir.to_str().unwrap()]);
        let out = quadruped(&a);
        let stderr = text(&out.stderr);
        assert!(!out.status.success(), "{args:?} succeeded");
        assert!(stderr.contains("scripts/mujoco_setup.sh") && stderr.contains("--features mujoco"), "{stderr}");
        assert!(!dir.exists() || std::fs::read_dir(&dir).unwrap().next().is_none(), "{args:?} wrote files");
    }
}

#[cfg(feature = "mujoco")]
#[test]
fn walk_in_mujoco_names_its_simulator() {
    let dir = fresh_dir("cli-sim", "walk");
    let out = quadruped(&["walk", "--sim", "mujoco", "--duration", "1.5", "--json", "--out", dir.to_str().unwrap()]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let summary: serde_json::Value = serde_json::from_str(text(&out.stdout).trim()).unwrap();
    assert_eq!(summary["sim"], "mujoco");
    assert_eq!(summary["fell"], false);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn an_unknown_simulator_is_rejected() {
    let out = quadruped(&["walk", "--sim", "pybullet"]);
    assert!(!out.status.success());
    assert!(text(&out.stderr).contains("builtin"), "{}", text(&out.stderr));
}
