//! `quadruped perturb`: the push experiment of Figs. 5–6 for the chosen controllers (in parallel),
//! with the plots `perturb_angles.png`, `perturb_velocity.png` and `perturb_stance.png`.

use super::study_plots::perturb_plots;
use crate::mpc::OcpKind;
use crate::study::{perturb, PerturbRun, PerturbSettings};
use rayon::prelude::*;
use std::path::Path;

/// Runs the experiment for each OCP of `ocps` and writes the plots into `out`.
pub fn perturb_all(
    ocps: &[OcpKind],
    settings: &PerturbSettings,
    out: &Path,
) -> Result<Vec<PerturbRun>, Box<dyn std::error::Error>> {
    settings.validate()?;
    if ocps.is_empty() {
        return Err("perturb: no OCP given".into());
    }
    std::fs::create_dir_all(out).map_err(|e| format!("cannot create {}: {e}", out.display()))?;
    let runs: Result<Vec<PerturbRun>, _> = ocps.par_iter().map(|&o| perturb(o, settings)).collect();
    let runs = runs?;
    perturb_plots(out, &runs, settings)?;
    Ok(runs)
}
