//! The Solo-12 robot: its description and the analytic inverse kinematics of its legs. The
//! rigid-body algorithms it runs on are the framework's ([`ocp_models::multibody`], re-exported here
//! so that `quadruped::robot::*` names everything a Solo-12 user needs).

pub use ocp_models::multibody::*;

mod leg_ik;
pub mod solo12;

pub use leg_ik::{KneeBend, LegGeometry};
pub use solo12::solo12;
