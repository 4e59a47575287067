//! Actuation models: the generalised force `τ(u)` of a control `u`.

use crate::multibody::Model;

/// How the controls drive the generalised coordinates: `τ = S·u` with a constant selection `S`.
///
/// | actuation | `nu` | `τ` |
/// |---|---|---|
/// | [`Actuation::Full`] | `nv` | `u` |
/// | [`Actuation::FloatingBase`] | `nv − 6` | `(0₆, u)`: the root's six coordinates are unactuated |
///
/// A fixed-base model under `FloatingBase` is fully actuated (its root has no coordinates).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Actuation {
    /// Every coordinate is actuated.
    Full,
    /// Every coordinate but the free-flyer root's (Crocoddyl's `ActuationModelFloatingBase`).
    FloatingBase,
}

impl Actuation {
    /// The first actuated coordinate of `model` (`τ[offset..offset + nu] = u`).
    pub fn offset(&self, model: &Model) -> usize {
        match self {
            Actuation::Full => 0,
            Actuation::FloatingBase => model.root_nv(),
        }
    }
    /// Number of controls for `model`.
    pub fn nu(&self, model: &Model) -> usize {
        model.nv - self.offset(model)
    }
    /// `τ = S·u` into `tau` (size `nv`).
    pub fn apply(&self, model: &Model, u: &[f64], tau: &mut [f64]) {
        let o = self.offset(model);
        tau[..o].fill(0.0);
        tau[o..].copy_from_slice(u);
    }
}
