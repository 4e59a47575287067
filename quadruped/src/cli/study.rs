//! `quadruped study`: Table I, the QP comparison, both viable-region planes for the four OCPs and
//! the push experiment, written to `DIR/report.md` with the figures beside it. `--quick` runs a
//! coarse version (the test suite's smoke test).

use super::bench::bench_ocp;
use super::perturb::perturb_all;
use super::region::{region, RegionOptions};
use super::walk::{create_out_dir, write_atomic};
use crate::mpc::OcpKind;
use crate::study::{render_report, PerturbSettings, Plane, RegionSettings, StudyResults};
use std::path::PathBuf;

/// What `study` runs.
#[derive(Debug, Clone)]
pub struct StudyOptions {
    /// Output folder of the report and figures.
    pub out: PathBuf,
    /// The coarse version: 3×3 grids, 1 s steady windows, 200 bench trials, 2 bisection steps.
    pub quick: bool,
}

/// Runs everything and writes `report.md` (atomically, last, so an interrupted study leaves the
/// previous report intact).
pub fn study(opts: &StudyOptions, progress: bool) -> Result<StudyResults, Box<dyn std::error::Error>> {
    create_out_dir(&opts.out)?;
    let ocps = OcpKind::ALL.to_vec();
    let trials = if opts.quick { 200 } else { 5000 };
    let say = |m: &str| {
        if progress {
            eprintln!("study: {m}");
        }
    };
    say("Table I");
    let bench = ocps.iter().map(|&k| bench_ocp(k, trials)).collect::<Result<Vec<_>, _>>()?;
    say("QP comparison");
    let qp = crate::baseline::compare_with_ddp(0.3)?;
    let mut settings = RegionSettings::default();
    let mut perturb = PerturbSettings::default();
    if opts.quick {
        settings.grid = 3;
        settings.steady = 1.0;
        perturb.bisection_steps = 2;
        perturb.run_time = 3.5;
    }
    say("viable regions");
    let reg = region(
        &RegionOptions {
            planes: Plane::ALL.to_vec(),
            ocps: ocps.clone(),
            settings: settings.clone(),
            out: opts.out.clone(),
        },
        progress,
    )?;
    say("perturbation");
    let perturb_runs = perturb_all(&[OcpKind::Footstep, OcpKind::DtOptim], &perturb, &opts.out)?;
    let results = StudyResults {
        quick: opts.quick,
        bench,
        qp,
        region: settings,
        cells: reg.cells,
        counts: reg.counts,
        ocps,
        region_wall_s: reg.wall_s,
        perturb,
        perturb_runs,
        threads: rayon::current_num_threads(),
    };
    write_atomic(&opts.out.join("report.md"), render_report(&results).as_bytes())?;
    Ok(results)
}
