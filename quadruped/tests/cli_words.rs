//! What the commands say: the walk summary and the files `region` wrote.

mod cli_support;
use cli_support::{fresh_dir, quadruped, text};

#[test]
fn the_walk_summary_says_did_not_fall() {
    let dir = fresh_dir("cli-words", "summary");
    let out = quadruped(&["walk", "--duration", "1", "--out", dir.to_str().unwrap()]);
    let stdout = text(&out.stdout);
    assert!(out.status.success(), "{}", text(&out.stderr));
    assert!(stdout.contains("did not fall in 1.00 s"), "{stdout}");
    assert!(!stdout.contains("standing"), "{stdout}");
    // no terminal: no progress bar, and no warning for the trot
    assert!(out.stderr.is_empty(), "stderr: {}", text(&out.stderr));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn region_names_the_files_it_wrote() {
    let dir = fresh_dir("cli-words", "region");
    let d = dir.to_str().unwrap();
    let out = quadruped(&["region", "--plane", "vx-vy", "--ocp", "linear", "--grid", "2", "--out", d]);
    let stdout = text(&out.stdout);
    assert!(out.status.success(), "{}", text(&out.stderr));
    for f in ["region_vx-vy.csv", "region_vx-vy.png"] {
        let p = dir.join(f);
        assert!(p.is_file(), "{} missing", p.display());
        assert!(stdout.contains(&p.display().to_string()), "{} not printed: {stdout}", p.display());
    }
    assert!(!stdout.contains("<plane>"), "{stdout}");
    std::fs::remove_dir_all(&dir).unwrap();
}
