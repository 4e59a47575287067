//! `walk` writes its log and summary atomically and reports the fields the README promises.

use quadruped::cli::output::write_atomic;
use quadruped::cli::walk::{walk, WalkOptions};
use quadruped::closed_loop::GaitPreset;
use quadruped::mpc::OcpKind;
use quadruped::sim::SimKind;

#[test]
fn walk_writes_a_csv_log_and_a_summary() {
    let out = std::env::temp_dir().join(format!("ocp-walk-test-{}", std::process::id()));
    let opts = WalkOptions {
        ocp: OcpKind::Footstep,
        gait: GaitPreset::Trot,
        command: [0.3, 0.0, 0.0],
        duration: 1.5,
        out: out.clone(),
        sim: SimKind::Builtin,
    };
    let s = walk(&opts, false).unwrap();
    assert!(!s.fell);
    let csv = std::fs::read_to_string(out.join("walk.csv")).unwrap();
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines.len(), 151, "a row every 10 ticks plus the header");
    let width = lines[0].split(',').count();
    assert!(lines.iter().all(|l| l.split(',').count() == width));
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    for key in [
        "ocp",
        "sim",
        "gait",
        "command",
        "duration_s",
        "fell",
        "vel_err_mean",
        "mpc_ms_mean",
        "mpc_ms_max",
        "wbc_ms_mean",
        "wall_s",
    ] {
        assert!(json.get(key).is_some(), "summary.json lacks {key}");
    }
    assert!(!out.join("walk.tmp").exists());
    for png in ["velocity.png", "orientation.png", "feet.png", "forces.png"] {
        let bytes = std::fs::read(out.join(png)).unwrap();
        assert!(bytes.len() > 10_000 && bytes.starts_with(b"\x89PNG"), "{png}");
    }
    std::fs::remove_dir_all(&out).unwrap();
}

#[test]
fn walk_rejects_bad_options_before_writing_anything() {
    let out = std::env::temp_dir().join(format!("ocp-walk-bad-{}", std::process::id()));
    let mut opts = WalkOptions {
        ocp: OcpKind::Linear,
        gait: GaitPreset::Trot,
        command: [0.3, 0.0, 0.0],
        duration: -1.0,
        out: out.clone(),
        sim: SimKind::Builtin,
    };
    assert!(walk(&opts, false).unwrap_err().to_string().contains("--duration must be positive"));
    opts.duration = 1.0;
    opts.command[0] = f64::NAN;
    assert!(walk(&opts, false).unwrap_err().to_string().contains("finite"));
    assert!(!out.exists());
    // an unwritable target leaves no partial file
    let e = write_atomic(std::path::Path::new("/proc/definitely/not/here.csv"), b"x");
    assert!(e.is_err());
}
