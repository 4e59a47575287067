//! Long runs show progress on a terminal, and only there: pipes and tests see no progress bar.

mod cli_support;
use cli_support::{fresh_dir, quadruped, text};
use std::process::{Command, Stdio};

#[test]
fn progress_shows_on_a_terminal_only() {
    let dir = fresh_dir("cli-progress", "progress");
    let d = dir.to_str().unwrap();
    let bin = env!("CARGO_BIN_EXE_quadruped");
    // `script` runs the walk on a pseudo-terminal; with --json the summary goes to stdout and the
    // progress to the terminal all the same
    let cmd = format!("{bin} walk --json --duration 5 --out {d}");
    let Ok(tty) = Command::new("script").args(["-qec", &cmd, "/dev/null"]).stdin(Stdio::null()).output() else {
        eprintln!("no `script` (util-linux) on this machine: the terminal half is not checked");
        return;
    };
    let shown = text(&tty.stdout);
    assert!(tty.status.success(), "{shown}");
    assert!(shown.contains("s simulated"), "no progress on a terminal: {shown:?}");
    let piped = quadruped(&["walk", "--json", "--duration", "5", "--out", d]);
    assert!(piped.status.success());
    assert!(piped.stderr.is_empty(), "progress on a pipe: {}", text(&piped.stderr));
    std::fs::remove_dir_all(&dir).unwrap();
}
