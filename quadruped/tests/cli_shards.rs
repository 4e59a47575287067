//! `quadruped region --shard K/N` and `region merge`: three parts run as separate processes and
//! merged give the CSV, PNG and counts of the unsharded run byte for byte; a missing part is refused
//! and nothing is written.

mod cli_support;
use cli_support::{fresh_dir, quadruped, text};

const SWEEP: [&str; 7] = ["region", "--plane", "vx-vy", "--ocp", "linear", "--grid", "3"];

fn run(args: &[&str]) -> String {
    let o = quadruped(args);
    assert!(o.status.success(), "{args:?}: {}", text(&o.stderr));
    text(&o.stdout)
}

#[test]
fn three_shards_merge_into_the_unsharded_files() {
    let dir = fresh_dir("cli-shards", "merge");
    let (full, parts, merged) = (dir.join("full"), dir.join("parts"), dir.join("merged"));
    let counts = run(&[&SWEEP[..], &["--out", full.to_str().unwrap(), "--json"]].concat());
    for k in ["2/3", "3/3", "1/3"] {
        run(&[&SWEEP[..], &["--out", parts.to_str().unwrap(), "--shard", k]].concat());
    }
    let part = |k: usize| parts.join(format!("region.part-{k}-of-3.jsonl")).to_str().unwrap().to_string();
    let (p1, p2, p3) = (part(1), part(2), part(3));
    let out = merged.to_str().unwrap();
    assert_eq!(run(&["region", "merge", &p3, &p1, &p2, "--out", out, "--json"]), counts);
    for f in ["region_vx-vy.csv", "region_vx-vy.png"] {
        assert_eq!(std::fs::read(full.join(f)).unwrap(), std::fs::read(merged.join(f)).unwrap(), "{f} differs");
    }

    let refused = dir.join("refused");
    let o = quadruped(&["region", "merge", &p1, &p3, "--out", refused.to_str().unwrap()]);
    assert!(!o.status.success());
    assert!(text(&o.stderr).contains("part 2/3 is missing"), "{}", text(&o.stderr));
    assert!(!refused.join("region_vx-vy.csv").exists(), "nothing is written on an error");
    let o = quadruped(&[&SWEEP[..], &["--out", refused.to_str().unwrap(), "--shard", "4/3"]].concat());
    assert!(text(&o.stderr).contains("--shard must be K/N with 1 ≤ K ≤ N"), "{}", text(&o.stderr));
    let _ = std::fs::remove_dir_all(&dir);
}
