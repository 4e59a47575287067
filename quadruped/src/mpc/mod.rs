//! The MPC of the four OCPs (book: `docs/mpc.md`).
//!
//! | piece | file |
//! |---|---|
//! | OCP kinds and settings | `settings.rs` |
//! | node sequence of a horizon (force, step and time nodes) | `layout.rs` |
//! | the controller (build, warm start, solve, outputs) | `controller.rs` |
//! | per-node footholds from the footstep plan | `footholds.rs` |
//! | open-loop benchmark scenarios | `scenario.rs` |
//! | the force nodes' shapes, registered with the solver | `solver_shapes.rs` |

mod controller;
mod footholds;
mod layout;
mod scenario;
mod settings;
mod solver_shapes;

pub use controller::{Mpc, MpcInput, MpcOutput, PreparedCycle};
pub use footholds::{footholds_from_plan, footholds_from_plan_into};
pub use layout::{horizon_layout, horizon_layout_into, NodeKind};
pub use scenario::{Scenario, ScenarioError, NOMINAL_FEET};
pub use settings::{MpcSettings, OcpKind};
pub use solver_shapes::register_force_node_shapes;
