//! The `quadruped` command line: one file per subcommand.

pub mod bench;
pub mod walk;
