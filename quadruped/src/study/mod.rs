//! The paper's results section as experiments (§IX, Figs. 3–6, Table I): each returns plain data;
//! the `quadruped` subcommands (`cli`, feature `cli`) run them, draw the figures and write the report.
//!
//! - [`region`]: viable operating regions over a grid of velocity commands (Figs. 3–4).
//! - [`criteria`]: the ramp of a cell's command and its success test, ours and the original's.
//! - [`region_shard`]: a region sweep in deterministic parts run apart and merged back exactly.
//! - [`mod@perturb`]: the lateral push while trotting in place and the largest survivable push (Figs. 5–6).
//! - [`table_one`]: one DDP iteration of each OCP on the paper's setup (Table I).
//! - [`report`]: `report.md`, the tables side by side with the paper's and the original code's numbers.

pub mod criteria;
pub mod perturb;
pub mod region;
pub mod region_shard;
pub mod report;
pub mod table_one;

pub use criteria::{Ramp, Success};
pub use perturb::{longest_stance, perturb, pushed_run, survives, PerturbRun, PerturbSettings, PerturbTrace};
pub use region::{axis_extents, count, run_cell, run_region, to_csv, Plane, RegionCell, RegionCount, RegionSettings};
pub use region_shard::{merge_parts, part_text, run_shard, Shard, ShardError, SweepSpec};
pub use report::{render_report, StudyResults};
pub use table_one::{bench_ocp, BenchRow};
