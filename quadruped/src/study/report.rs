//! `report.md` of `quadruped study`: our measurements next to the paper's (Table I, §IX-A,
//! Figs. 3–6) and the original code's result files (viable-region counts).

use super::criteria::{Ramp, Success};
use super::perturb::{PerturbRun, PerturbSettings};
use super::region::{axis_extents, Plane, RegionCell, RegionCount, RegionSettings};
use super::table_one::BenchRow;
use crate::baseline::QpComparison;
use crate::mpc::OcpKind;
use crate::sim::SimKind;
use std::fmt::Write as _;

/// Everything the study measured.
#[derive(Debug, Clone)]
pub struct StudyResults {
    /// Whether this is the `--quick` smoke version (coarse grid, few trials).
    pub quick: bool,
    /// Table I rows.
    pub bench: Vec<BenchRow>,
    /// The QP comparison.
    pub qp: QpComparison,
    /// Region settings.
    pub region: RegionSettings,
    /// Every region cell of both planes.
    pub cells: Vec<RegionCell>,
    /// Viable counts per OCP and plane (under the sweep's success test, `region.success`).
    pub counts: Vec<RegionCount>,
    /// The OCPs swept.
    pub ocps: Vec<OcpKind>,
    /// Region wall time (s) per OCP (both planes), in the order of `ocps`.
    pub region_wall_s: Vec<f64>,
    /// Perturbation settings.
    pub perturb: PerturbSettings,
    /// Perturbation results.
    pub perturb_runs: Vec<PerturbRun>,
    /// Threads used by the sweeps.
    pub threads: usize,
}

/// Paper, Table I (ms per DDP iteration, 5000 trials).
fn paper_table_one(ocp: &str) -> Option<f64> {
    match ocp {
        "linear" => Some(0.327),
        "nonlinear" => Some(0.351),
        "footstep" => Some(0.676),
        "dt-optim" => Some(0.769),
        _ => None,
    }
}

/// Crocoddyl 3.2.1 on the same models, measured on this machine class (issue #4).
fn crocoddyl_table_one(ocp: &str) -> Option<&'static str> {
    match ocp {
        "linear" => Some("0.067"),
        "nonlinear" => Some("0.068"),
        "footstep" => Some("0.112"),
        "dt-optim" => Some("0.13–0.23"),
        _ => None,
    }
}

/// The original code's successes out of 841 (facts §7) for the variant closest to ours:
/// (name of the result file, vx-vy, vx-wz). Its test was [`Success::Original`] under
/// [`Ramp::Original`].
fn original_counts(ocp: &str) -> Option<(&'static str, usize, usize)> {
    match ocp {
        // our linear OCP has no shoulder penalty
        "linear" => Some(("LinearModel3 (no shoulder)", 125, 195)),
        "nonlinear" => Some(("nl_sh_0225_2 (shoulder)", 263, 361)),
        "footstep" => Some(("fstep_sh_0225_2 (shoulder)", 458, 382)),
        _ => None,
    }
}

fn fmt_extent(e: Option<[(f64, f64); 2]>, k: usize) -> String {
    match e {
        Some(e) => format!("[{:.2}, {:.2}]", e[k].0, e[k].1),
        None => "—".into(),
    }
}

/// Renders the report (Markdown; images referenced relative to the report's folder).
pub fn render_report(r: &StudyResults) -> String {
    let mut s = String::new();
    let sim = r.region.simulator;
    let (where_, features) = match sim {
        SimKind::Builtin => ("the built-in simulator", ""),
        SimKind::Mujoco => ("MuJoCo 3.17.0", " --features mujoco"),
    };
    let _ = writeln!(s, "# Results: the paper's study reproduced in {where_}\n");
    if r.quick {
        let _ = writeln!(
            s,
            "> **Quick smoke version** (`--quick`: {}×{} grid, few trials): the numbers below only show that the \
             pipeline runs; see `docs/results/report.md` for the full study.\n",
            r.region.grid, r.region.grid
        );
    }
    let _ = writeln!(
        s,
        "Produced by `cargo run --release -p quadruped{features} -- study{}{}{} --out <DIR>` ({} threads). Every \
         number below is measured by that command; the paper's and the original code's numbers are quoted for \
         comparison (Corbères et al., ICRA 2021, and the result files of the original code).\n",
        if sim == SimKind::Builtin { "" } else { " --sim mujoco" },
        if r.quick { " --quick" } else { "" },
        region_flags(&r.region),
        r.threads
    );

    table_one(&mut s, r);
    qp_comparison(&mut s, r);
    regions(&mut s, &r.region, &r.ocps, &r.cells, &r.region_wall_s);
    pushes(&mut s, r);
    s
}

/// The `study` options that chose the sweep's ramp and success test, when not the defaults.
fn region_flags(r: &RegionSettings) -> String {
    let mut flags = String::new();
    if r.ramp != Ramp::Default {
        flags += &format!(" --ramp {}", r.ramp.label());
    }
    if r.success != Success::Strict {
        flags += &format!(" --success {}", r.success.name());
    }
    flags
}

/// Table I: one DDP iteration of each OCP, beside the paper's and Crocoddyl's.
fn table_one(s: &mut String, r: &StudyResults) {
    let _ = writeln!(s, "## Table I: one DDP iteration\n");
    let _ =
        writeln!(s, "16 force nodes of 0.02 s, trot, vx* = 0.3 m/s, warm-started as in an MPC cycle, one thread.\n");
    let _ = writeln!(
        s,
        "| OCP | nodes | nx | solver | trials | mean (ms) | min (ms) | max (ms) | paper (ms) | Crocoddyl 3.2.1 (ms)¹ |"
    );
    let _ = writeln!(s, "|---|---|---|---|---|---|---|---|---|---|");
    for b in &r.bench {
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} | {:.4} | {:.4} | {:.4} | {} | {} |",
            b.ocp,
            b.nodes,
            b.nx,
            b.solver,
            b.trials,
            b.mean_ms,
            b.min_ms,
            b.max_ms,
            paper_table_one(b.ocp).map(|v| format!("{v:.3}")).unwrap_or_default(),
            crocoddyl_table_one(b.ocp).unwrap_or_default()
        );
    }
    let _ = writeln!(
        s,
        "\nThe paper's timings were taken on its authors' machine (and include Python bindings); the \
         project's targets were 3× faster than Crocoddyl (0.022 / 0.023 / 0.037 / 0.045 ms). ¹ The same \
         models in Crocoddyl, measured once on the project's first machine (AMD EPYC Zen 1, 2 vCPUs), \
         not by this command: compare across machines with care.\n"
    );
}

/// §IX-A: the force RMSE of the linear DDP OCP against the convex-MPC QP.
fn qp_comparison(s: &mut String, r: &StudyResults) {
    let _ = writeln!(s, "## §IX-A: DDP (cone penalty) vs the convex-MPC QP (hard cone)\n");
    let _ = writeln!(
        s,
        "vx* = {:.2} m/s, {} nodes: force RMSE **{:.3e} N** (largest difference {:.3e} N), {} DDP iterations. \
         Paper: 0.3 N (with OSQP; here clarabel, solved to its default tolerances).\n",
        r.qp.vx, r.qp.nodes, r.qp.rmse_n, r.qp.max_abs_n, r.qp.ddp_iters
    );
}

/// Figs. 3–4: the viable regions of every OCP under both success tests, beside the original's
/// counts.
fn regions(s: &mut String, region: &RegionSettings, ocps: &[OcpKind], cells: &[RegionCell], wall_s: &[f64]) {
    let _ = writeln!(s, "## Figs. 3–4: viable operating regions\n");
    let g = region.grid;
    let ramp = region.ramp;
    let p = ramp.params();
    let (a, w) = ramp.accelerations();
    let ramp_note = match ramp {
        Ramp::Original => "10 s to reach |vx| = 1 m/s".to_string(),
        _ => format!(
            "{:.0}× the original's 0.1 m/s², which needs 10 s to reach |vx| = 1; `study --ramp original` runs the \
             original's",
            a / 0.1
        ),
    };
    let _ = writeln!(
        s,
        "Trot (period 0.32 s), {g}×{g} commands per plane: vx, vy ∈ [−1, 1] m/s, ωz ∈ [−2.7, 2.7] rad/s. The \
         command follows {}: from {:.2} s at {:.2} m/s² and {:.2} rad/s² ({ramp_note}). After its ramp each run \
         goes on for {:.1} s of settling and a steady window of {:.2} s, then ends. Two success tests judge the \
         same runs:\n",
        ramp.describe(),
        p.start_time,
        a,
        w,
        crate::closed_loop::SETTLING_TIME,
        region.steady,
    );
    let _ = writeln!(
        s,
        "- **strict** (this project's): the robot does not fall, and its mean velocity over the steady window is \
         within {:.2} m/s (horizontal) and {:.2} rad/s of the command;\n\
         - **original** (the original code's): the run reaches its last tick, i.e. the robot does not fall and the \
         controller does not fail; the velocity is not checked.\n",
        region.velocity_tolerance, region.yaw_rate_tolerance
    );
    let _ = writeln!(
        s,
        "The figures, the axis extents and the CSVs' `viable` column follow the **{}** test (`--success {}`); \
         the original test is `fell = 0` in the CSVs.\n",
        region.success.name(),
        region.success.name()
    );
    let _ = writeln!(
        s,
        "| OCP | vx-vy strict | vx-wz strict | vx-vy original test | vx-wz original test | vx axis | vy axis | ωz axis | original file | original vx-vy | original vx-wz | wall (s) |"
    );
    let _ = writeln!(s, "|---|---|---|---|---|---|---|---|---|---|---|---|");
    for (k, ocp) in ocps.iter().enumerate() {
        let n = |t: Success, p: Plane| t.count(cells, *ocp, p, region);
        let e1 = axis_extents(cells, *ocp, Plane::VxVy, region);
        let e2 = axis_extents(cells, *ocp, Plane::VxWz, region);
        let orig = original_counts(ocp.name());
        let _ = writeln!(
            s,
            "| {} | {} / {} | {} / {} | {} / {} | {} / {} | {} | {} | {} | {} | {} | {} | {:.0} |",
            ocp.name(),
            n(Success::Strict, Plane::VxVy),
            g * g,
            n(Success::Strict, Plane::VxWz),
            g * g,
            n(Success::Original, Plane::VxVy),
            g * g,
            n(Success::Original, Plane::VxWz),
            g * g,
            fmt_extent(e1, 0),
            fmt_extent(e1, 1),
            fmt_extent(e2, 1),
            orig.map(|o| o.0).unwrap_or("not in the result files"),
            orig.map(|o| format!("{} / 841", o.1)).unwrap_or("—".into()),
            orig.map(|o| format!("{} / 841", o.2)).unwrap_or("—".into()),
            wall_s.get(k).copied().unwrap_or(f64::NAN)
        );
    }
    let ours = match region.simulator {
        SimKind::Builtin => "the built-in simulator",
        SimKind::Mujoco => "MuJoCo 3.17.0",
    };
    let like = match ramp {
        Ramp::Original => "the same test and the same ramp, so the \"original test\" columns compare like with like \
                           (but for the simulators, and the original's loop did not stop at a fall: \
                           docs/results.md)"
            .to_string(),
        _ => format!(
            "the original test under the original's ramp: compare them with the \"original test\" columns of \
             `study --ramp original` (these used {})",
            ramp.describe()
        ),
    };
    let _ = writeln!(
        s,
        "\nThe paper's ordering claims: non-linear ≥ linear, footstep best. The original counts come from PyBullet \
         with {like}; ours from {ours}.\n"
    );
    let _ = writeln!(s, "![vx-vy plane](region_vx-vy.png)\n\n![vx-wz plane](region_vx-wz.png)\n");
    let _ = writeln!(s, "Per-cell results: `region_vx-vy.csv`, `region_vx-wz.csv`.\n");
}

/// Figs. 5–6: the lateral push and the largest push survived.
fn pushes(s: &mut String, r: &StudyResults) {
    let p = &r.perturb;
    let _ = writeln!(s, "## Figs. 5–6: lateral push while trotting in place\n");
    let _ = writeln!(
        s,
        "Push {:.0} N for {:.0} ms on the base (base frame, Δv = {:.2} m/s) at t = {:.2} s; the MPC runs at \
         50 Hz (the original's perturbation runs used 100 Hz). Largest push: bisection on the force magnitude \
         ({} steps in [0, {:.0}] N) for the same duration.\n",
        p.force,
        p.duration * 1e3,
        p.force.abs() * p.duration / crate::centroidal::CentroidalParams::default().mass,
        p.start,
        p.bisection_steps,
        p.max_force
    );
    let _ = writeln!(
        s,
        "| OCP | fell | peak lateral velocity (m/s) | longest stance in the 1 s after the push (s) | nominal stance (s) | largest push survived (N) | its Δv (m/s) |"
    );
    let _ = writeln!(s, "|---|---|---|---|---|---|---|");
    for run in &r.perturb_runs {
        let _ = writeln!(
            s,
            "| {} | {} | {:.3} | {:.3} | {:.3} | {:.0} ± {:.0} | {:.2} |",
            run.ocp,
            if run.fell { "yes" } else { "no" },
            run.peak_lateral_velocity,
            run.longest_stance_after_push,
            run.nominal_stance,
            run.max_survived,
            run.resolution,
            run.max_survived_dv
        );
    }
    let _ = writeln!(
        s,
        "\nPaper: both controllers recover from the 0.7 m/s push, the Δt controller by lengthening the stance \
         phase (Fig. 5); \"all controllers resist up to ΔV = 1 m/s\".\n"
    );
    let _ = writeln!(
        s,
        "![base angles](perturb_angles.png)\n\n![base velocity](perturb_velocity.png)\n\n![stance](perturb_stance.png)\n"
    );
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cell(ocp: OcpKind, plane: Plane, i: usize, j: usize, fell: bool, off: bool) -> RegionCell {
        RegionCell {
            ocp: ocp.name(),
            plane: plane.name(),
            i,
            j,
            command: [0.5, 0.0, 0.0],
            fell,
            failure: None,
            time: 3.0,
            mean: [if off { 0.2 } else { 0.5 }, 0.0, 0.0],
            viable: false,
        }
    }

    /// A 3×3 sweep of one OCP: in each plane one cell fell and two stood off the command.
    fn sweep(region: &RegionSettings) -> String {
        let mut cells = Vec::new();
        for plane in Plane::ALL {
            for k in 0..9 {
                let mut c = cell(OcpKind::Footstep, plane, k / 3, k % 3, k == 0, k == 1 || k == 2);
                c.viable = region.success.judge(&c, region);
                cells.push(c);
            }
        }
        let mut s = String::new();
        regions(&mut s, region, &[OcpKind::Footstep], &cells, &[12.0]);
        s
    }

    #[test]
    fn the_regions_table_counts_both_tests_and_says_which_ramp_and_test_it_used() {
        let strict = RegionSettings { grid: 3, ..RegionSettings::default() };
        let s = sweep(&strict);
        assert!(s.contains("| footstep | 6 / 9 | 6 / 9 | 8 / 9 | 8 / 9 |"), "{s}");
        assert!(s.contains("this project's default ramp: from 0.50 s at 0.50 m/s² and 1.35 rad/s² (5× the original's"));
        assert!(s.contains("follow the **strict** test"), "{s}");
        assert!(s.contains("`study --ramp original`"), "{s}");
        assert!(s.contains("| fstep_sh_0225_2 (shoulder) | 458 / 841 | 382 / 841 | 12 |"), "{s}");
        // the original's ramp and test: the same counts of the same cells, the like-for-like wording
        let original = RegionSettings { success: Success::Original, ..strict }.with_ramp(Ramp::Original);
        let s = sweep(&original);
        assert!(s.contains("| footstep | 6 / 9 | 6 / 9 | 8 / 9 | 8 / 9 |"), "{s}");
        assert!(
            s.contains("the original's ramp: from 0.96 s at 0.10 m/s² and 0.40 rad/s² (10 s to reach |vx| = 1 m/s)"),
            "{s}"
        );
        assert!(s.contains("a steady window of 1.54 s, then ends"), "{s}");
        assert!(s.contains("follow the **original** test"), "{s}");
        assert!(s.contains("compare like with like"), "{s}");
        assert_eq!(region_flags(&original), " --ramp original --success original");
        assert_eq!(region_flags(&strict), "");
    }
}
