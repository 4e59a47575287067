//! What a multibody action model has computed at `(x, u)`, shared by its residuals.

use crate::multibody::{Data, Model};
use nalgebra::{DMatrix, DVector, Vector3};

/// What the residuals of a [`super::MultibodyCosts`] need the model to compute beyond the
/// placements of bodies and frames (always there): the union over the residuals decides.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Requirements {
    /// Body twists (`data.v`) in `calc`, and the frame-velocity derivatives of
    /// [`crate::multibody::kinematics_derivatives`] in `calc_diff`.
    pub velocities: bool,
    /// The centre of mass and its Jacobian ([`MultibodyPoint::com`], [`MultibodyPoint::com_jacobian`]).
    pub com: bool,
}

impl Requirements {
    /// Either's requirements.
    pub fn union(self, other: Self) -> Self {
        Self { velocities: self.velocities || other.velocities, com: self.com || other.com }
    }
}

/// The model's evaluation at `(x, u)` that residuals read (Crocoddyl's data collector): after
/// `calc`, the rigid-body data holds the placements of every body and frame at `q` (and the body
/// twists at `(q, v)` when [`Requirements::velocities`]); after `calc_diff`, also the frame
/// derivative quantities at `(q, v, v̇)`. Contact and impulse models fill the stacked contact
/// forces `λ` (or impulses) in their contact set's order and, in `calc_diff`, `∂λ/∂x`, `∂λ/∂u`.
#[derive(Clone, Debug)]
pub struct MultibodyPoint {
    /// Rigid-body workspace and results.
    pub data: Data,
    /// Centre of mass (world), when required.
    pub com: Vector3<f64>,
    /// CoM Jacobian (3 × nv, world axes), when required.
    pub com_jacobian: DMatrix<f64>,
    /// Acceleration `v̇` (post-impact velocity `v⁺` in an impulse model), size `nv`.
    pub acceleration: DVector<f64>,
    /// Stacked contact forces (impulses), size `nc` (0 without contacts).
    pub force: DVector<f64>,
    /// `∂λ/∂x` along the tangent `(δq, δv)`, `nc × 2nv`.
    pub force_dx: DMatrix<f64>,
    /// `∂λ/∂u`, `nc × nu`.
    pub force_du: DMatrix<f64>,
}

impl MultibodyPoint {
    /// Buffers for `model` with `nc` contact rows and `nu` controls.
    pub fn new(model: &Model, nc: usize, nu: usize) -> Self {
        let nv = model.nv;
        Self {
            data: Data::new(model),
            com: Vector3::zeros(),
            com_jacobian: DMatrix::zeros(3, nv),
            acceleration: DVector::zeros(nv),
            force: DVector::zeros(nc),
            force_dx: DMatrix::zeros(nc, 2 * nv),
            force_du: DMatrix::zeros(nc, nu),
        }
    }

    /// After the dynamics wrote the placements: the twists and the CoM as `needs` asks.
    pub(crate) fn complete_calc(&mut self, model: &Model, needs: Requirements, v: &[f64]) {
        if needs.velocities {
            crate::multibody::motion_pass(model, &mut self.data, v, None, crate::multibody::Motion::zero());
        }
        if needs.com {
            crate::multibody::subtree_coms(model, &mut self.data);
            self.com = self.data.com;
        }
    }

    /// After the derivatives of the dynamics: the CoM Jacobian as `needs` asks.
    pub(crate) fn complete_calc_diff(&mut self, model: &Model, needs: Requirements) {
        if needs.com {
            crate::multibody::subtree_coms(model, &mut self.data);
            self.com = self.data.com;
            crate::multibody::com_jacobian_at_placements(model, &self.data, &mut self.com_jacobian);
        }
    }
}
