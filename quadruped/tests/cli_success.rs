//! `quadruped region --success strict|original --ramp default|original|A`: the original test
//! counts every cell that reached its last tick, on the same runs as the strict one; under the
//! original's ramp a run ends when the original's did; bad values name the flag and the value;
//! `region merge` refuses parts of different success tests.

mod cli_support;
use cli_support::{fresh_dir, quadruped, text};

const SWEEP: [&str; 7] = ["region", "--plane", "vx-vy", "--ocp", "linear", "--grid", "3"];

fn run(args: &[&str]) -> String {
    let o = quadruped(args);
    assert!(o.status.success(), "{args:?}: {}", text(&o.stderr));
    text(&o.stdout)
}

/// The CSV's rows as fields, without the header.
fn rows(csv: &str) -> Vec<Vec<String>> {
    csv.lines().skip(1).map(|l| l.split(',').map(str::to_string).collect()).collect()
}

#[test]
fn the_original_test_counts_every_run_that_reached_its_last_tick() {
    let dir = fresh_dir("cli-success", "tests");
    let (strict, original) = (dir.join("strict"), dir.join("original"));
    let counts = |s: &str| -> usize {
        let v: serde_json::Value = serde_json::from_str(s.trim()).unwrap();
        v[0]["viable"].as_u64().unwrap() as usize
    };
    let n_strict = counts(&run(&[&SWEEP[..], &["--json", "--out", strict.to_str().unwrap()]].concat()));
    let said = run(&[&SWEEP[..], &["--success", "original", "--out", original.to_str().unwrap()]].concat());
    assert!(said.contains("/ 9 viable (original test: reached the last tick)"), "{said}");
    let n_original: usize = said.split(':').nth(1).unwrap().trim().split(' ').next().unwrap().parse().unwrap();
    let read = |d: &std::path::Path| std::fs::read_to_string(d.join("region_vx-vy.csv")).unwrap();
    let (s, o) = (rows(&read(&strict)), rows(&read(&original)));
    assert_eq!(s.len(), 9);
    // the same runs: every column but `viable` (12) is the same
    let without_viable = |r: &Vec<String>| [&r[..12], &r[13..]].concat();
    assert_eq!(s.iter().map(without_viable).collect::<Vec<_>>(), o.iter().map(without_viable).collect::<Vec<_>>());
    for (s, o) in s.iter().zip(&o) {
        assert_eq!(o[12] == "1", s[7] == "0", "original test = not fallen: {o:?}");
        assert!(s[12] == "0" || o[12] == "1", "a strict success is an original one: {s:?}");
    }
    assert_eq!(n_original, o.iter().filter(|r| r[12] == "1").count());
    assert!(n_original >= n_strict, "{n_original} < {n_strict}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn under_the_original_ramp_a_run_ends_when_the_originals_did() {
    let dir = fresh_dir("cli-success", "ramp");
    let args = ["region", "--plane", "vx-vy", "--ocp", "linear", "--grid", "2", "--ramp", "original"];
    run(&[&args[..], &["--success", "original", "--out", dir.to_str().unwrap()]].concat());
    let csv = std::fs::read_to_string(dir.join("region_vx-vy.csv")).unwrap();
    // |vx| = |vy| = 1 m/s: 10 s of ramp from 0.96 s, then 2.04 s at the command (the original's
    // 10000 + 3000 ticks of 1 ms), unless the robot fell
    for r in rows(&csv) {
        assert!(r[8] == "13.000" || r[7] == "1", "{r:?}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bad_success_tests_and_ramps_are_refused_by_name() {
    let dir = fresh_dir("cli-success", "refused");
    let out = dir.to_str().unwrap();
    let cases: [(&[&str], &str); 6] = [
        (&["region", "--success", "lenient"], "invalid value 'lenient' for '--success"),
        (
            &["region", "--ramp", "fast"],
            "--ramp must be default, original or an acceleration within [0.05, 10] m/s², got 'fast'",
        ),
        (&["region", "--ramp", "0"], "--ramp must be within [0.05, 10] m/s², got 0"),
        (&["region", "--ramp", "nan"], "--ramp must be a finite number within [0.05, 10] m/s², got nan"),
        (
            &["study", "--ramp", "slow"],
            "--ramp must be default, original or an acceleration within [0.05, 10] m/s², got 'slow'",
        ),
        (&["study", "--success", "loose"], "invalid value 'loose' for '--success"),
    ];
    for (args, msg) in cases {
        let o = quadruped(&[args, &["--out", out]].concat());
        let err = text(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?} was not refused as a usage error: {err}");
        assert!(err.contains(msg), "{args:?}: expected {msg:?} in {err:?}");
    }
    assert!(!dir.exists(), "a refused command wrote {out}");
}

#[test]
fn parts_of_different_success_tests_are_not_merged() {
    let dir = fresh_dir("cli-success", "merge");
    let parts = dir.join("parts");
    let p = parts.to_str().unwrap();
    let grid2 = ["region", "--plane", "vx-vy", "--ocp", "linear", "--grid", "2", "--out", p];
    run(&[&grid2[..], &["--shard", "1/2"]].concat());
    run(&[&grid2[..], &["--shard", "2/2", "--success", "original"]].concat());
    let part = |k: usize| parts.join(format!("region.part-{k}-of-2.jsonl")).to_str().unwrap().to_string();
    let merged = dir.join("merged");
    let o = quadruped(&["region", "merge", &part(1), &part(2), "--out", merged.to_str().unwrap()]);
    assert!(!o.status.success());
    let err = text(&o.stderr);
    assert!(
        err.contains("a part of another sweep: its success test is original") && err.contains("is strict"),
        "{err}"
    );
    assert!(!merged.exists(), "nothing is written on an error");
    let _ = std::fs::remove_dir_all(&dir);
}
