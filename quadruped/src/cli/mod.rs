//! The `quadruped` command line: one file per subcommand.

pub mod args;
pub mod output;
pub mod perturb;
pub mod plots;
pub mod region;
pub mod study;
pub mod study_plots;
pub mod walk;
pub mod walk_plots;
pub mod whole_body;
