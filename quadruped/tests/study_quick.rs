//! Smoke test of the study commands: `quadruped study --quick` writes its report, CSVs and
//! figures; bad options give clear errors and write nothing.

use std::process::Command;

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_quadruped"))
}

#[test]
fn study_quick_writes_the_report_tables_and_figures() {
    let dir = std::env::temp_dir().join(format!("ocp-rs-study-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let out = bin().args(["study", "--quick", "--out"]).arg(&dir).output().unwrap();
    assert!(out.status.success(), "study failed: {}", String::from_utf8_lossy(&out.stderr));
    let report = std::fs::read_to_string(dir.join("report.md")).unwrap();
    for heading in ["## Table I", "## §IX-A", "## Figs. 3–4", "## Figs. 5–6"] {
        assert!(report.contains(heading), "report lacks {heading}");
    }
    // the region table counts both success tests on the same runs
    assert!(report.contains("| OCP | vx-vy strict | vx-wz strict | vx-vy original test | vx-wz original test |"));
    // every OCP has a Table I row and a region row
    for ocp in ["linear", "nonlinear", "footstep", "dt-optim"] {
        assert!(report.matches(&format!("| {ocp} |")).count() >= 2, "report lacks rows for {ocp}");
    }
    for plane in ["vx-vy", "vx-wz"] {
        let csv = std::fs::read_to_string(dir.join(format!("region_{plane}.csv"))).unwrap();
        assert_eq!(csv.lines().count(), 1 + 4 * 9, "{plane}: header + 4 OCPs × 3×3 cells");
        // standing still (the centre cell) is viable for every OCP
        let centre: Vec<&str> =
            csv.lines().filter(|l| l.split(',').nth(2) == Some("1") && l.split(',').nth(3) == Some("1")).collect();
        assert_eq!(centre.len(), 4);
        assert!(centre.iter().all(|l| l.split(',').nth(12) == Some("1")), "{plane}: centre not viable: {centre:?}");
    }
    for png in
        ["region_vx-vy.png", "region_vx-wz.png", "perturb_angles.png", "perturb_velocity.png", "perturb_stance.png"]
    {
        let bytes = std::fs::read(dir.join(png)).unwrap();
        assert!(bytes.len() > 1000 && bytes.starts_with(b"\x89PNG"), "{png} is not a PNG");
    }
    assert!(!dir.join("report.tmp").exists());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bad_study_options_give_clear_errors() {
    let dir = std::env::temp_dir().join(format!("ocp-rs-bad-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let cases: [(&[&str], &str); 3] = [
        (&["region", "--grid", "1"], "--grid must be within [2, 201], got 1"),
        (&["perturb", "--duration", "-1"], "duration must be positive"),
        (&["region", "--plane", "vy-wz"], "invalid value 'vy-wz'"),
    ];
    for (args, msg) in cases {
        let out = bin().args(args).arg("--out").arg(&dir).output().unwrap();
        assert!(!out.status.success(), "{args:?} succeeded");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(msg), "{args:?}: {err}");
    }
    assert!(!dir.exists(), "a failed command wrote {}", dir.display());
}

#[test]
fn region_results_do_not_depend_on_the_thread_count() {
    use quadruped::mpc::OcpKind;
    use quadruped::study::{run_region, to_csv, Plane, RegionSettings};
    let s = RegionSettings { grid: 2, steady: 0.5, ..RegionSettings::default() };
    let on = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        pool.install(|| run_region(&[OcpKind::Linear], Plane::VxWz, &s, &|| {})).unwrap()
    };
    let (one, two) = (on(1), on(2));
    assert_eq!(one.len(), 4);
    // compared as CSV text: every field printed, and NaN means (runs that fell) compare equal
    assert_eq!(to_csv(&one), to_csv(&two), "the sweep differs between 1 and 2 threads");
}
