//! Options outside what the robot (or the command) can do are refused before anything runs, with
//! the range in the message and in `--help`; counts read naturally.

use std::process::{Command, Output};

fn quadruped(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_quadruped")).args(args).output().unwrap()
}

/// `args` is refused (usage error, nothing run) with a message containing `expected`.
fn refused(args: &[&str], expected: &str) {
    let out = quadruped(args);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{args:?} was not refused as a usage error: {err}");
    assert!(err.contains(expected), "{args:?}: expected {expected:?} in {err:?}");
    assert!(out.stdout.is_empty(), "{args:?} printed results: {}", String::from_utf8_lossy(&out.stdout));
}

fn help(cmd: &str) -> String {
    let out = quadruped(&[cmd, "--help"]);
    assert!(out.status.success());
    String::from_utf8_lossy(&out.stdout).into_owned()
}

#[test]
fn walk_commands_outside_the_robots_range_are_refused() {
    let out = "/nonexistent-ocp-range-test";
    refused(&["walk", "--vx", "1e9", "--out", out], "--vx must be within [-1.5, 1.5] m/s, got 1e9");
    refused(&["walk", "--vy", "-2", "--out", out], "--vy must be within [-1.5, 1.5] m/s, got -2");
    refused(&["walk", "--wz", "4.5", "--out", out], "--wz must be within [-4, 4] rad/s, got 4.5");
    refused(&["walk", "--duration", "1e9", "--out", out], "--duration must be positive and at most 600 s, got 1e9");
    refused(&["walk", "--duration", "0", "--out", out], "--duration must be positive and at most 600 s, got 0");
    refused(&["walk", "--vx", "nan", "--out", out], "--vx must be a finite number within [-1.5, 1.5] m/s, got nan");
    refused(&["walk", "--duration", "inf", "--out", out], "--duration must be a finite number");
    refused(&["walk", "--vx", "fast", "--out", out], "--vx must be a number, got 'fast'");
    assert!(!std::path::Path::new(out).exists());
}

#[test]
fn the_ranges_are_in_the_help() {
    let walk = help("walk");
    for range in ["[-1.5, 1.5] m/s", "[-4, 4] rad/s", "(0, 600] s"] {
        assert!(walk.contains(range), "walk --help lacks {range}: {walk}");
    }
    let perturb = help("perturb");
    for range in ["[-1000, 1000] N", "(0, 1] s"] {
        assert!(perturb.contains(range), "perturb --help lacks {range}: {perturb}");
    }
    assert!(help("qp-compare").contains("[-1.5, 1.5] m/s"));
    assert!(help("bench").contains("[1, 1000000]"));
    assert!(help("region").contains("[2, 201]"));
}

#[test]
fn counts_and_pushes_are_refused_in_plain_words() {
    refused(&["bench", "--trials", "0"], "--trials must be at least 1, got 0");
    refused(&["bench", "--trials", "-3"], "--trials must be a whole number within [1, 1000000], got '-3'");
    refused(&["bench", "--trials", "2000000"], "--trials must be at most 1000000, got 2000000");
    refused(&["qp-compare", "--vx", "inf"], "--vx must be a finite number within [-1.5, 1.5] m/s, got inf");
    let out = "/nonexistent-ocp-range-test";
    refused(
        &["perturb", "--force", "nan", "--out", out],
        "--force must be a finite number within [-1000, 1000] N, got nan",
    );
    refused(&["perturb", "--duration", "3", "--out", out], "--duration must be positive and at most 1 s, got 3");
    let e = quadruped(&["perturb", "--force", "nan", "--out", out]);
    assert!(!String::from_utf8_lossy(&e.stderr).contains("start"), "perturb names an option that does not exist");
}
