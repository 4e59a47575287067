//! `quadruped study`: Table I, the QP comparison, both viable-region planes for the four OCPs and
//! the push experiment, written to `DIR/report.md` with the figures beside it. `--quick` runs a
//! coarse version (the test suite's smoke test).

use super::output::{check, Outputs};
use super::perturb::{perturb_all, PERTURB_FILES};
use super::region::{region, region_files, RegionOptions};
use crate::mpc::OcpKind;
use crate::sim::{SimKind, MUJOCO_MISSING};
use crate::study::bench_ocp;
use crate::study::{render_report, PerturbSettings, Plane, Ramp, RegionSettings, StudyResults, Success};
use std::path::PathBuf;

/// What `study` runs.
#[derive(Debug, Clone)]
pub struct StudyOptions {
    /// Output folder of the report and figures.
    pub out: PathBuf,
    /// The coarse version: 3×3 grids, 1 s steady windows, 200 bench trials, 2 bisection steps.
    pub quick: bool,
    /// The simulator of the closed-loop runs (regions and pushes).
    pub sim: SimKind,
    /// The success test of the region figures and the CSVs' `viable` column (the report counts
    /// both tests on the same runs).
    pub success: Success,
    /// The ramp of the region sweeps' commands.
    pub ramp: Ramp,
}

/// Runs everything and writes `report.md` (atomically, last, so an interrupted study leaves the
/// previous report intact). Every file of the study is checked before the first run.
pub fn study(opts: &StudyOptions, progress: bool) -> Result<StudyResults, Box<dyn std::error::Error>> {
    let regions = region_files(&Plane::ALL);
    let mut names = vec!["report.md"];
    names.extend(regions.iter().map(String::as_str));
    names.extend(PERTURB_FILES);
    if !opts.sim.available() {
        return Err(MUJOCO_MISSING.into());
    }
    check(&opts.out, &names)?;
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
    let mut settings = RegionSettings { success: opts.success, ..RegionSettings::default() }.with_ramp(opts.ramp);
    let mut perturb = PerturbSettings::default();
    (settings.simulator, perturb.simulator) = (opts.sim, opts.sim);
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
    let mut report = Outputs::prepare(&opts.out, &["report.md"])?;
    report.write("report.md", render_report(&results).as_bytes())?;
    report.commit()?;
    Ok(results)
}
