//! `quadruped perturb`: the push experiment of Figs. 5–6 for the chosen controllers (in parallel),
//! with the plots `perturb_angles.png`, `perturb_velocity.png` and `perturb_stance.png`.

use super::args::{PUSH_DURATION, PUSH_FORCE};
use super::output::Outputs;
use super::study_plots::perturb_plots;
use crate::mpc::OcpKind;
use crate::study::{perturb, PerturbRun, PerturbSettings};
use rayon::prelude::*;
use std::path::Path;

/// The plots `perturb` writes.
pub const PERTURB_FILES: [&str; 3] = ["perturb_angles.png", "perturb_velocity.png", "perturb_stance.png"];

/// Runs the experiment for each OCP of `ocps` and writes the plots into `out` (all or none: the
/// targets are checked before the runs).
pub fn perturb_all(
    ocps: &[OcpKind],
    settings: &PerturbSettings,
    out: &Path,
) -> Result<Vec<PerturbRun>, Box<dyn std::error::Error>> {
    PUSH_FORCE.check("--force", settings.force, &settings.force.to_string())?;
    PUSH_DURATION.check("--duration", settings.duration, &settings.duration.to_string())?;
    settings.validate()?;
    if ocps.is_empty() {
        return Err("perturb: no OCP given".into());
    }
    let mut files = Outputs::prepare(out, &PERTURB_FILES)?;
    let runs: Result<Vec<PerturbRun>, _> = ocps.par_iter().map(|&o| perturb(o, settings)).collect();
    let runs = runs?;
    perturb_plots(&mut files, &runs, settings)?;
    files.commit()?;
    Ok(runs)
}
