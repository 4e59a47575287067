//! One node's linear-quadratic model as the Riccati step reads it.

use ocp_core::ActionData;

/// The derivative blocks of one node, column-major slices: `Fx` (`ndx × ndx`), `Fu` (`ndx × nu`),
/// `Lx`, `Lu`, `Lxx`, `Lxu` (`ndx × nu`), `Luu`. A knot is either a node's own data
/// ([`LqKnot::of`]) or its coupled controls only (gathered by the step, see `coupled.rs`).
#[derive(Clone, Copy)]
pub struct LqKnot<'a> {
    /// `∂f/∂x`.
    pub fx: &'a [f64],
    /// `∂f/∂u`.
    pub fu: &'a [f64],
    /// `∂ℓ/∂x`.
    pub lx: &'a [f64],
    /// `∂ℓ/∂u`.
    pub lu: &'a [f64],
    /// `∂²ℓ/∂x²`.
    pub lxx: &'a [f64],
    /// `∂²ℓ/∂x∂u`.
    pub lxu: &'a [f64],
    /// `∂²ℓ/∂u²`.
    pub luu: &'a [f64],
}

impl<'a> LqKnot<'a> {
    /// The blocks of a node's data.
    pub fn of(d: &'a ActionData) -> Self {
        Self {
            fx: d.fx.as_slice(),
            fu: d.fu.as_slice(),
            lx: d.l.lx.as_slice(),
            lu: d.l.lu.as_slice(),
            lxx: d.l.lxx.as_slice(),
            lxu: d.l.lxu.as_slice(),
            luu: d.l.luu.as_slice(),
        }
    }

    /// State directions `ndx`.
    pub fn ndx(&self) -> usize {
        self.lx.len()
    }

    /// Controls `nu`.
    pub fn nu(&self) -> usize {
        self.lu.len()
    }
}
