//! Residuals on one contact's force: tracking (Crocoddyl's `ResidualModelContactForce`) and the
//! linearised friction cone (`ResidualModelContactFrictionCone` with `FrictionCone`).

use super::point::MultibodyPoint;
use super::residual::MultibodyResidual;
use crate::multibody::{ContactKind, ContactSet, MultibodyState};
use crate::residual::ResidualData;
use nalgebra::{DMatrix, DVector, Matrix3, Vector3};
use ocp_core::{OcpError, Result, StateManifold};
use std::sync::Arc;

/// The rows of contact `name` in `contacts`: `(offset, rows)`.
fn contact_rows(contacts: &ContactSet, name: &str) -> Result<(usize, usize)> {
    let k = contacts.contacts().iter().position(|c| c.name == name).ok_or_else(|| {
        let names: Vec<&str> = contacts.contacts().iter().map(|c| c.name.as_str()).collect();
        OcpError::InvalidArgument(format!("no contact named '{name}' in the contact set (it has {names:?})"))
    })?;
    Ok((contacts.offset(k), contacts.contacts()[k].kind.rows()))
}

/// `r = λ_c − λ_ref` (3 or 6 rows: the force of contact `c`, in its contact axes), with
/// `Rx = ∂λ_c/∂x`, `Ru = ∂λ_c/∂u` from the contact model's derivatives.
#[derive(Clone, Debug)]
pub struct ContactForceResidual {
    state: Arc<dyn StateManifold>,
    offset: usize,
    reference: DVector<f64>,
    nu: usize,
}

impl ContactForceResidual {
    /// Tracks `reference` (its size the contact's rows) with contact `name` of `contacts`, the
    /// contact set of the model this residual's costs belong to.
    pub fn new(
        state: &Arc<MultibodyState>,
        contacts: &ContactSet,
        name: &str,
        reference: DVector<f64>,
        nu: usize,
    ) -> Result<Self> {
        let (offset, rows) = contact_rows(contacts, name)?;
        if reference.len() != rows {
            return Err(OcpError::InvalidArgument(format!(
                "the reference force of contact '{name}' has {} entries, the contact has {rows} rows",
                reference.len()
            )));
        }
        let state: Arc<dyn StateManifold> = state.clone();
        Ok(Self { state, offset, reference, nu })
    }
}

impl MultibodyResidual for ContactForceResidual {
    fn state(&self) -> &Arc<dyn StateManifold> {
        &self.state
    }
    fn nr(&self) -> usize {
        self.reference.len()
    }
    fn nu(&self) -> usize {
        self.nu
    }
    fn calc(&self, data: &mut ResidualData, point: &MultibodyPoint, _x: &[f64], _u: &[f64]) {
        for i in 0..self.reference.len() {
            data.r[i] = point.force[self.offset + i] - self.reference[i];
        }
    }
    fn calc_diff(&self, data: &mut ResidualData, point: &MultibodyPoint, _x: &[f64], _u: &[f64]) {
        let n = self.reference.len();
        data.rx.copy_from(&point.force_dx.rows(self.offset, n));
        data.ru.copy_from(&point.force_du.rows(self.offset, n));
    }
}

/// A linearised friction cone on a 3D force `f` (Crocoddyl's `FrictionCone`): `nf` facets
/// (`nf` even, ≥ 2) and the unilateral row, `lb ≤ A f ≤ ub` with, for `i < nf/2`,
/// `θᵢ = 2πi/nf`, `tᵢ = (cos θᵢ, sin θᵢ, 0)`, `A_{2i} = (tᵢ − μ' e_z)ᵀRᵀ`,
/// `A_{2i+1} = (−tᵢ − μ' e_z)ᵀRᵀ` (bounds `(−∞, 0]`), and `A_{nf} = (R e_z)ᵀ` (bounds
/// `[f_min, f_max]`); `μ' = μ cos(π/nf)` for the inner approximation, else `μ`. `R` turns the
/// surface axes (normal `e_z`) into the force's axes.
#[derive(Clone, Debug, PartialEq)]
pub struct FrictionCone {
    /// `A`, `(nf + 1) × 3`.
    pub matrix: DMatrix<f64>,
    /// Lower bounds, size `nf + 1`.
    pub lb: DVector<f64>,
    /// Upper bounds, size `nf + 1`.
    pub ub: DVector<f64>,
}

impl FrictionCone {
    /// The cone of friction coefficient `mu > 0` about the normal `rotation·e_z`, with `nf` facets
    /// and normal-force bounds `[min_force, max_force]`.
    pub fn new(
        rotation: Matrix3<f64>,
        mu: f64,
        nf: usize,
        inner_approximation: bool,
        min_force: f64,
        max_force: f64,
    ) -> Result<Self> {
        if !(mu.is_finite() && mu > 0.0) {
            return Err(OcpError::InvalidArgument(format!("friction coefficient must be finite and > 0, got {mu}")));
        }
        if nf < 2 || !nf.is_multiple_of(2) {
            return Err(OcpError::InvalidArgument(format!("the number of cone facets must be even and ≥ 2, got {nf}")));
        }
        if min_force.is_nan() || max_force.is_nan() || min_force > max_force || min_force < 0.0 {
            return Err(OcpError::InvalidArgument(format!(
                "normal-force bounds must satisfy 0 ≤ min ≤ max, got [{min_force}, {max_force}]"
            )));
        }
        let mu = if inner_approximation { mu * (std::f64::consts::PI / nf as f64).cos() } else { mu };
        let mut matrix = DMatrix::zeros(nf + 1, 3);
        let (mut lb, mut ub) = (DVector::from_element(nf + 1, f64::NEG_INFINITY), DVector::zeros(nf + 1));
        for i in 0..nf / 2 {
            let th = 2.0 * std::f64::consts::PI * i as f64 / nf as f64;
            let t = Vector3::new(th.cos(), th.sin(), 0.0);
            let n = Vector3::new(0.0, 0.0, -mu);
            let a = (rotation * (n + t)).transpose();
            let b = (rotation * (n - t)).transpose();
            matrix.row_mut(2 * i).copy_from(&a);
            matrix.row_mut(2 * i + 1).copy_from(&b);
        }
        matrix.row_mut(nf).copy_from(&(rotation * Vector3::z()).transpose());
        lb[nf] = min_force;
        ub[nf] = max_force;
        Ok(Self { matrix, lb, ub })
    }
}

/// `r = A·f_c` (`nf + 1` rows) for the 3D force `f_c` of point contact `c` and a
/// [`FrictionCone`] `A` (use with a [`crate::QuadraticBarrierActivation`] on the cone's bounds),
/// with `Rx = A ∂f_c/∂x`, `Ru = A ∂f_c/∂u`.
#[derive(Clone, Debug)]
pub struct FrictionConeResidual {
    state: Arc<dyn StateManifold>,
    offset: usize,
    cone: FrictionCone,
    nu: usize,
}

impl FrictionConeResidual {
    /// The cone `cone` on point contact `name` of `contacts`.
    pub fn new(
        state: &Arc<MultibodyState>,
        contacts: &ContactSet,
        name: &str,
        cone: FrictionCone,
        nu: usize,
    ) -> Result<Self> {
        let (offset, _) = contact_rows(contacts, name)?;
        let k = contacts.contacts().iter().position(|c| c.name == name).unwrap_or(0);
        if contacts.contacts()[k].kind != ContactKind::Point {
            return Err(OcpError::InvalidArgument(format!(
                "the friction cone of contact '{name}' needs a point contact (3 force rows)"
            )));
        }
        let state: Arc<dyn StateManifold> = state.clone();
        Ok(Self { state, offset, cone, nu })
    }
    /// The cone.
    pub fn cone(&self) -> &FrictionCone {
        &self.cone
    }
}

impl MultibodyResidual for FrictionConeResidual {
    fn state(&self) -> &Arc<dyn StateManifold> {
        &self.state
    }
    fn nr(&self) -> usize {
        self.cone.matrix.nrows()
    }
    fn nu(&self) -> usize {
        self.nu
    }
    fn calc(&self, data: &mut ResidualData, point: &MultibodyPoint, _x: &[f64], _u: &[f64]) {
        let f = point.force.rows(self.offset, 3);
        data.r.gemv(1.0, &self.cone.matrix, &f, 0.0);
    }
    fn calc_diff(&self, data: &mut ResidualData, point: &MultibodyPoint, _x: &[f64], _u: &[f64]) {
        data.rx.gemm(1.0, &self.cone.matrix, &point.force_dx.rows(self.offset, 3), 0.0);
        data.ru.gemm(1.0, &self.cone.matrix, &point.force_du.rows(self.offset, 3), 0.0);
    }
}
