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
//! follow from `h`; set [`CheckOptions::step`] and the tolerance moves with it. Options that
//! cannot check anything (a zero, negative or non-finite step, a non-finite safety) are an
//! error, and a NaN or infinity in an analytic or numeric entry fails its block, naming the entry.
//!
//! **Parametric nodes.** [`crate::HoldNode`]s and [`crate::ParameterUpdateNode`]s are checked like
//! any model, on the augmented state `y = (x, p)`; the report splits each block at the
//! parameters ([`crate::ActionModel::parameter_count`]) and names the parts `Fx`, `Fp`, `Lx`, `Lp`,
//! `Lxx`, `Lxp`, `Lpx`, `Lpp`, `Lxu`, `Lpu`:
//!
//! ```
//! use ocp_core::{check_action_model, CheckOptions, HoldNode};
//! # use ocp_core::doc_support::ExampleParametricModel as MyParametricModel;
//! use std::sync::Arc;
//! let node = HoldNode::new(Arc::new(MyParametricModel::default()));
//! // y = (x, p): two states, then the parameter
//! let report = check_action_model(&node, &[0.3, -0.2, 0.7], &[0.5], &CheckOptions::default()).unwrap();
//! report.assert_passed();
//! assert!(report.block("Fp").is_some() && report.block("Lpu").is_some());
//! ```

mod action;
mod report;
mod state;

pub use action::{check_action_model, check_terminal_model};
pub use report::{BlockReport, CheckReport, NonFiniteEntry};

use crate::error::{OcpError, Result};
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
    /// Checks that the options can check anything: `step` finite and in `(0, 0.1]`, `safety`
    /// finite and `> 0` (a zero step divides by zero, an infinite safety accepts any error).
    pub fn validate(&self) -> Result<()> {
        if !(self.step.is_finite() && self.step > 0.0 && self.step <= 0.1) {
            return Err(OcpError::InvalidArgument(format!(
                "CheckOptions::step must be finite and in (0, 0.1] (default ε^(1/3) ≈ 6.1e-6), got {}",
                self.step
            )));
        }
        if !(self.safety.is_finite() && self.safety > 0.0) {
            return Err(OcpError::InvalidArgument(format!(
                "CheckOptions::safety must be finite and > 0 (default 1e4), got {}",
                self.safety
            )));
        }
        Ok(())
    }
    /// Tolerance for a block of magnitude `block_scale` obtained by differencing a function of
    /// magnitude `f_scale` with step `h`.
    pub fn tolerance(&self, h: f64, block_scale: f64, f_scale: f64) -> f64 {
        self.safety * (h * h / 6.0 * (1.0 + block_scale) + f64::EPSILON / h * (1.0 + f_scale))
    }
}
