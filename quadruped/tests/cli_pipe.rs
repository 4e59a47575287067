//! A reader that closes the pipe early (`quadruped bench --json | head -1`) ends nothing in error:
//! the command finishes and exits with success, without a panic message.

use std::process::{Command, Stdio};

#[test]
fn a_closed_stdout_is_not_an_error() {
    let mut child = Command::new(env!("CARGO_BIN_EXE_quadruped"))
        .args(["bench", "--ocp", "linear", "--trials", "2000", "--json"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // close the read end before the first row (which takes the MPC set-up and 2000 iterations)
    drop(child.stdout.take());
    let out = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "exit {:?}: {err}", out.status);
    assert!(!err.contains("panicked"), "{err}");
}
