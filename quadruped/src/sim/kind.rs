//! Which simulator a closed-loop run uses, and the settings each one runs the study with.

use super::config::SimConfig;
use super::mjcf::MujocoParams;

/// The simulators a closed-loop run can use.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum SimKind {
    /// [`super::BuiltinSimulator`] with [`SimConfig::default`].
    #[default]
    Builtin,
    /// `MujocoSimulator` (feature `mujoco`) with [`mujoco_settings`].
    Mujoco,
}

impl SimKind {
    /// Both, in the order of the reports.
    pub const ALL: [SimKind; 2] = [SimKind::Builtin, SimKind::Mujoco];

    /// `"builtin"` or `"mujoco"` (the CLI's `--sim` values).
    pub fn name(self) -> &'static str {
        match self {
            SimKind::Builtin => "builtin",
            SimKind::Mujoco => "mujoco",
        }
    }

    /// Whether this build can run it (MuJoCo needs the cargo feature `mujoco`).
    pub fn available(self) -> bool {
        match self {
            SimKind::Builtin => true,
            SimKind::Mujoco => cfg!(feature = "mujoco"),
        }
    }
}

/// What to do when MuJoCo is asked for in a build without it.
pub const MUJOCO_MISSING: &str = "this build has no MuJoCo simulator: run `eval \"$(scripts/mujoco_setup.sh)\"` \
     (downloads MuJoCo 3.17.0, prints MUJOCO_DYNAMIC_LINK_DIR and LD_LIBRARY_PATH), then build with \
     `--features mujoco`, e.g. `cargo run --release -p quadruped --features mujoco -- walk --sim mujoco`";

/// The settings of MuJoCo runs of the closed loop: the built-in simulator's control period, torque
/// limit, friction, foot radius and fall criteria, two 0.5 ms MuJoCo steps per 1 ms control period,
/// and [`MujocoParams::default`] (docs/simulator.md gives the reasons).
pub fn mujoco_settings() -> (SimConfig, MujocoParams) {
    (SimConfig { substeps: 2, ..SimConfig::default() }, MujocoParams::default())
}
