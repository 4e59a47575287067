//! Running the `quadruped` binary from the CLI tests.
#![allow(dead_code)]

use std::path::PathBuf;
use std::process::{Command, Output};

/// Runs the binary with `args` and waits for it.
pub fn quadruped(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_quadruped")).args(args).output().unwrap()
}

/// An empty temporary folder path named after the test file's `suite` and the case's `tag`.
pub fn fresh_dir(suite: &str, tag: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("ocp-{suite}-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

/// Output bytes as text.
pub fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}
