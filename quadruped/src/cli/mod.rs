//! The `quadruped` command line: one file per subcommand.

pub mod bench;
pub mod plots;
pub mod walk;
