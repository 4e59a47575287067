//! The finite-difference derivative checker (public API).
//!
//! Run it on your own models in your own test suite:
//!
//! ```
//! use ocp_core::{check_action_model, CheckOptions, ActionModel};
//! # use ocp_core::doc_support::ExampleModel as MyModel;
//! let model = MyModel::default();
//! let x = [0.3, -0.2];
//! let u = [0.5];
//! let report = check_action_model(&model, &x, &u, &CheckOptions::default()).unwrap();
//! report.assert_passed(); // panics with a readable table when a block is wrong
//! ```
//!
//! Derivatives are compared against **central** differences on the manifold with step `h`
//! (default `ε^{1/3} ≈ 6.1e-6`, the step that balances truncation and round-off for central
//! differences). The error of a central difference is bounded by `h²/6·M₃ + ε·M₀/h`, where `M₀`
//! is the magnitude of the differenced function and `M₃` of its third derivative. The checker uses
//! `tol = safety·(h²/6·(1 + |block|∞) + ε/h·(1 + |f|∞))` per block, with `|block|∞` standing for
//! `M₃` and `|f|∞` the magnitude of what was differenced; `safety` (default 1e4) covers third
//! derivatives up to that many times the block's scale. Both the step and the tolerance therefore
//! follow from `h`; set [`CheckOptions::step`] and the tolerance moves with it.

mod action;
mod report;
mod state;

pub use action::{check_action_model, check_terminal_model};
pub use report::{BlockReport, CheckReport};
pub use state::check_state;

/// Options of the derivative checker.
#[derive(Debug, Clone, PartialEq)]
pub struct CheckOptions {
    /// Base finite-difference step `h` (scaled by `max(1, |x|∞)` for states and
    /// `max(1, |u|∞)` for controls).
    pub step: f64,
    /// Safety factor of the tolerance formula (see the module docs).
    pub safety: f64,
    /// Also check the cost Hessians `Lxx, Lxu, Luu` against differences of the analytic
    /// gradients. Turn off for models with Gauss–Newton Hessians.
    pub check_hessians: bool,
}

impl Default for CheckOptions {
    fn default() -> Self {
        Self { step: f64::EPSILON.cbrt(), safety: 1e4, check_hessians: true }
    }
}

impl CheckOptions {
    /// Tolerance for a block of magnitude `block_scale` obtained by differencing a function of
    /// magnitude `f_scale` with step `h`.
    pub fn tolerance(&self, h: f64, block_scale: f64, f_scale: f64) -> f64 {
        self.safety * (h * h / 6.0 * (1.0 + block_scale) + f64::EPSILON / h * (1.0 + f_scale))
    }
}
