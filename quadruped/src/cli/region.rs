//! `quadruped region`: the viable-region sweeps of Figs. 3–4, OCP by OCP (both planes of one OCP
//! timed together), with a progress bar; writes `region_<plane>.csv` and `region_<plane>.png`.

use super::output::Outputs;
use super::study_plots::region_plot;
use crate::mpc::OcpKind;
use crate::study::{
    count, merge_parts, part_text, run_region, run_shard, to_csv, Plane, RegionCell, RegionCount, RegionSettings,
    Shard, Success, SweepSpec,
};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// What `region` sweeps.
#[derive(Debug, Clone)]
pub struct RegionOptions {
    /// The planes.
    pub planes: Vec<Plane>,
    /// The OCPs.
    pub ocps: Vec<OcpKind>,
    /// Grid, ramp, success test, tolerances and simulator.
    pub settings: RegionSettings,
    /// Output folder (created if missing).
    pub out: PathBuf,
}

/// The files `region` writes for `planes`: `region_<plane>.csv` and `region_<plane>.png` each.
pub fn region_files(planes: &[Plane]) -> Vec<String> {
    planes.iter().flat_map(|p| ["csv", "png"].map(|ext| format!("region_{}.{ext}", p.name()))).collect()
}

/// What `region` measured.
#[derive(Debug, Clone)]
pub struct RegionOutcome {
    /// Every cell, by plane, OCP, `i`, `j`.
    pub cells: Vec<RegionCell>,
    /// Viable counts per plane and OCP, under the success test `success`.
    pub counts: Vec<RegionCount>,
    /// The sweep's success test.
    pub success: Success,
    /// Wall time (s) of each OCP's sweep (all its planes), in the order of the options.
    pub wall_s: Vec<f64>,
    /// The files written, per plane its CSV then its PNG.
    pub files: Vec<PathBuf>,
}

/// Runs the sweeps and writes the CSV and PNG of each plane into `opts.out` (all or none: the
/// targets are checked before the sweeps).
pub fn region(opts: &RegionOptions, progress: bool) -> Result<RegionOutcome, Box<dyn std::error::Error>> {
    opts.settings.validate()?;
    if opts.planes.is_empty() || opts.ocps.is_empty() {
        return Err("region: nothing to sweep (no plane or no OCP)".into());
    }
    let names = region_files(&opts.planes);
    let mut out = Outputs::prepare(&opts.out, &names.iter().map(String::as_str).collect::<Vec<_>>())?;
    let g = opts.settings.grid;
    let total = (g * g * opts.planes.len() * opts.ocps.len()) as u64;
    let bar = if progress { indicatif::ProgressBar::new(total) } else { indicatif::ProgressBar::hidden() };
    let mut cells = Vec::new();
    let mut wall_s = Vec::new();
    for &ocp in &opts.ocps {
        let t0 = Instant::now();
        for &plane in &opts.planes {
            bar.set_message(format!("{} {}", ocp.name(), plane.name()));
            cells.extend(run_region(&[ocp], plane, &opts.settings, &|| bar.inc(1))?);
        }
        wall_s.push(t0.elapsed().as_secs_f64());
        if progress {
            let line = format!("region: {} done in {:.0} s", ocp.name(), t0.elapsed().as_secs_f64());
            bar.suspend(|| eprintln!("{line}"));
        }
    }
    bar.finish_and_clear();
    let spec = SweepSpec { ocps: opts.ocps.clone(), planes: opts.planes.clone(), settings: opts.settings.clone() };
    let counts = write_planes(&mut out, &spec, &cells)?;
    let files = out.commit()?;
    Ok(RegionOutcome { cells, counts, success: opts.settings.success, wall_s, files })
}

/// Writes `region_<plane>.csv` and `.png` of every plane of `spec` from `cells` (in the sweep's
/// order) and returns the counts.
fn write_planes(
    out: &mut Outputs,
    spec: &SweepSpec,
    cells: &[RegionCell],
) -> Result<Vec<RegionCount>, Box<dyn std::error::Error>> {
    let mut counts = Vec::new();
    for &plane in &spec.planes {
        let mine: Vec<RegionCell> = cells.iter().filter(|c| c.plane == plane.name()).cloned().collect();
        counts.extend(count(&mine, &spec.ocps, plane, spec.settings.grid));
        out.write(&format!("region_{}.csv", plane.name()), to_csv(&mine).as_bytes())?;
        region_plot(out, &format!("region_{}.png", plane.name()), plane, &spec.settings, &mine, &spec.ocps)?;
    }
    Ok(counts)
}

/// Runs part `shard` of the sweep of `opts` and writes it to `opts.out` as
/// [`Shard::file_name`]; returns the file.
pub fn region_shard(opts: &RegionOptions, shard: Shard, progress: bool) -> Result<PathBuf, Box<dyn std::error::Error>> {
    opts.settings.validate()?;
    if opts.planes.is_empty() || opts.ocps.is_empty() {
        return Err("region: nothing to sweep (no plane or no OCP)".into());
    }
    let name = shard.file_name();
    let mut out = Outputs::prepare(&opts.out, &[name.as_str()])?;
    let spec = SweepSpec { ocps: opts.ocps.clone(), planes: opts.planes.clone(), settings: opts.settings.clone() };
    let g = opts.settings.grid;
    let total = (g * g * opts.planes.len() * opts.ocps.len()).div_ceil(shard.n) as u64;
    let bar = if progress { indicatif::ProgressBar::new(total) } else { indicatif::ProgressBar::hidden() };
    let cells = run_shard(&spec, shard, &|| bar.inc(1))?;
    bar.finish_and_clear();
    out.write(&name, part_text(&spec, shard, &cells)?.as_bytes())?;
    Ok(out.commit()?.remove(0))
}

/// Joins the part files `parts` of one sweep and writes its CSVs and PNGs into `dir`, as the
/// unsharded run does.
pub fn region_merge(parts: &[PathBuf], dir: &Path) -> Result<RegionOutcome, Box<dyn std::error::Error>> {
    let mut texts = Vec::with_capacity(parts.len());
    for p in parts {
        let text = std::fs::read_to_string(p).map_err(|e| format!("region merge: cannot read {}: {e}", p.display()))?;
        texts.push((p.display().to_string(), text));
    }
    let (spec, cells) = merge_parts(&texts)?;
    let names = region_files(&spec.planes);
    let mut out = Outputs::prepare(dir, &names.iter().map(String::as_str).collect::<Vec<_>>())?;
    let counts = write_planes(&mut out, &spec, &cells)?;
    let files = out.commit()?;
    Ok(RegionOutcome { cells, counts, success: spec.settings.success, wall_s: Vec::new(), files })
}
