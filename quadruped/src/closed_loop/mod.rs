//! The closed loop of the paper's Fig. 2: gait scheduler → footstep heuristic → MPC (50 Hz) →
//! whole-body controller (1 kHz) → simulator, with the state fed back from the simulator
//! (perfect estimation; [`centroidal_state`] is the seam for an estimator).
//!
//! | piece | file |
//! |---|---|
//! | a run's settings ([`LoopConfig`]) | `config.rs` |
//! | the gaits and the settings each walks with ([`GaitPreset`]) | `gaits.rs` |
//! | the controller, one [`LocomotionController::tick`] per control period | `controller.rs` |
//! | the executed gait timing ([`GaitClock`]) | `gait_clock.rs` |
//! | the centroidal state and base motion of a measurement | `state.rs` |
//! | a run in any [`crate::sim::Simulator`] ([`run_in`]) | `run.rs` |
//! | integral action on the velocity command ([`VelocityIntegral`]) | `velocity_integral.rs` |
//! | the run's metrics ([`MetricsAccumulator`], [`LoopMetrics`]) | `metrics.rs` |
//! | errors ([`LoopError`], [`ControlError`]) | `error.rs` |
//!
//! The swing feet ([`crate::wbc::SwingFeet`]) live beside the swing trajectories in `wbc/`.

mod config;
mod controller;
mod error;
mod gait_clock;
mod gaits;
mod metrics;
mod run;
mod state;
mod velocity_integral;

pub use config::{LoopConfig, SETTLING_TIME, TIMING_GAIN};
pub use controller::{LocomotionController, Measurement, TickOutput};
pub use error::{ControlError, LoopError};
pub use gait_clock::GaitClock;
pub use gaits::{
    GaitPreset, BOUND_FOOT_X, BOUND_POSTURE_WEIGHT, BOUND_SWING_APEX, PACE_FOOT_Y, TWO_BEAT_HEIGHT_WEIGHT,
    TWO_BEAT_PERIOD,
};
pub use metrics::{LoopMetrics, MetricsAccumulator, Timings};
pub use run::{run, run_in, run_observed, LoopSample};
pub use state::{base_motion, centroidal_state};
pub use velocity_integral::{IntegralGains, VelocityIntegral};
