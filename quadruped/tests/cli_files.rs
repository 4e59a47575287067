//! The files of `quadruped walk`: a target that cannot be written is named in the error, the run
//! is refused before it starts (no partial set of outputs) and no temporary file is left behind.

use std::path::{Path, PathBuf};
use std::process::Command;

fn fresh_dir(tag: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("ocp-cli-files-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn names_in(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> =
        std::fs::read_dir(dir).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
    names.sort();
    names
}

/// Runs `walk` into `dir`, where a directory named `blocker` stands in the way of one output.
fn walk_blocked_by(tag: &str, blocker: &str) {
    let dir = fresh_dir(tag);
    std::fs::create_dir(dir.join(blocker)).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_quadruped"))
        .args(["walk", "--duration", "0.3", "--out"])
        .arg(&dir)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success(), "walk succeeded with a directory named {blocker} in --out");
    let blocked = dir.join(blocker);
    assert!(err.contains(&blocked.display().to_string()), "the error does not name {}: {err}", blocked.display());
    let names = names_in(&dir);
    assert!(!names.iter().any(|n| n.contains(".tmp")), "temporary files left: {names:?}");
    // the run was refused before it started: nothing but the blocker is there
    assert_eq!(names, vec![blocker.to_string()], "a partial set of outputs was written");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_directory_in_place_of_the_log_is_named_and_leaves_nothing_behind() {
    walk_blocked_by("csv", "walk.csv");
}

#[test]
fn a_directory_in_place_of_a_plot_is_named_and_leaves_nothing_behind() {
    walk_blocked_by("png", "forces.png");
}

#[test]
fn an_error_after_the_first_file_removes_every_temporary_file() {
    use quadruped::cli::output::Outputs;
    let dir = fresh_dir("set");
    let mut out = Outputs::prepare(&dir, &["a.csv", "b.png", "c.json"]).unwrap();
    out.write("a.csv", b"1,2\n").unwrap();
    // a plot that fails half-way: its error names the final path
    let e = out
        .draw("b.png", |tmp| {
            std::fs::write(tmp, b"half a picture")?;
            Err("the backend gave up".into())
        })
        .unwrap_err();
    assert!(e.to_string().contains(&dir.join("b.png").display().to_string()), "{e}");
    assert!(!names_in(&dir).is_empty(), "the temporary files exist until the set is dropped");
    // committing with c.json never written is refused, and nothing is renamed into place
    let e = out.commit().unwrap_err();
    assert!(e.to_string().contains("c.json"), "{e}");
    assert!(names_in(&dir).is_empty(), "left behind: {:?}", names_in(&dir));
    let mut out = Outputs::prepare(&dir, &["a.csv"]).unwrap();
    out.write("a.csv", b"x").unwrap();
    drop(out);
    assert!(names_in(&dir).is_empty(), "left behind: {:?}", names_in(&dir));
    std::fs::remove_dir_all(&dir).unwrap();
}
