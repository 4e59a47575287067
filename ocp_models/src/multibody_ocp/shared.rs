//! What the multibody action models share: model, state, actuation, costs, bounds.

use super::actuation::Actuation;
use super::costs::MultibodyCosts;
use super::point::{MultibodyPoint, Requirements};
use crate::integrator::DifferentialData;
use crate::multibody::{forward_kinematics, kinematics_derivatives, Model, MultibodyState};
use ocp_core::{ControlBounds, Location, OcpError, Result, StateManifold};
use std::sync::Arc;

/// The common fields, validated once.
pub(crate) struct MultibodyBase {
    pub model: Arc<Model>,
    pub state: Arc<dyn StateManifold>,
    pub actuation: Actuation,
    pub nu: usize,
    pub costs: MultibodyCosts,
    pub needs: Requirements,
    pub bounds: Option<ControlBounds>,
    pub name: String,
}

impl MultibodyBase {
    /// Checks that `costs` live on `state` with the actuation's `nu`.
    pub fn new(state: Arc<MultibodyState>, actuation: Actuation, costs: MultibodyCosts, name: &str) -> Result<Self> {
        let model = state.model().clone();
        let nu = actuation.nu(&model);
        let location = Location::Item("the multibody action model");
        for (what, expected, found) in [
            ("cost nu (the actuation's)", nu, costs.nu()),
            ("cost state nx", state.nx(), costs.state().nx()),
            ("cost state ndx", state.ndx(), costs.state().ndx()),
        ] {
            if expected != found {
                return Err(OcpError::Dimension { what, location, expected, found });
            }
        }
        let needs = costs.requirements();
        let state: Arc<dyn StateManifold> = state;
        Ok(Self { model, state, actuation, nu, costs, needs, bounds: None, name: name.to_string() })
    }

    /// Sets control bounds of the actuation's size.
    pub fn set_bounds(&mut self, bounds: ControlBounds) -> Result<()> {
        if bounds.len() != self.nu {
            return Err(OcpError::Dimension {
                what: "control bounds",
                location: Location::Item("the multibody action model"),
                expected: self.nu,
                found: bounds.len(),
            });
        }
        self.bounds = Some(bounds);
        Ok(())
    }
}

/// Marks a failed evaluation (singular contact constraints, a non-unit quaternion): NaN in the
/// acceleration and cost, or in the derivatives, so that the solvers report a non-finite status.
pub(crate) fn poison(data: &mut DifferentialData, diff: bool) {
    if diff {
        data.ax.fill(f64::NAN);
        data.au.fill(f64::NAN);
        data.l.lx.fill(f64::NAN);
    } else {
        data.a.fill(f64::NAN);
        data.cost = f64::NAN;
    }
}

/// The terminal evaluation's point (Crocoddyl's `calc(x)` of a differential model): kinematics
/// at `x` only, no dynamics, so the acceleration and the contact forces (and their derivatives)
/// are zero and the force residuals read zeros. Returns false when the kinematics fail.
pub(crate) fn terminal_point(
    model: &Model,
    p: &mut MultibodyPoint,
    needs: Requirements,
    (q, v): (&[f64], &[f64]),
    diff: bool,
) -> bool {
    for m in [&mut p.force_dx, &mut p.force_du] {
        m.fill(0.0);
    }
    p.force.fill(0.0);
    p.acceleration.fill(0.0);
    let ok = if diff && needs.velocities {
        kinematics_derivatives(model, &mut p.data, q, v, p.acceleration.as_slice()).is_ok()
    } else {
        forward_kinematics(model, &mut p.data, q).is_ok()
    };
    if ok {
        if diff {
            p.complete_calc_diff(model, needs);
        } else {
            p.complete_calc(model, needs, v);
        }
    }
    ok
}

/// Quasi-static controls (Crocoddyl's `quasiStatic`): with `g = RNEA(q, 0, 0)` and
/// `B = [S, J_cᵀ]`, `(u, λ) = B⁺ g`, the minimum-norm pair of controls and contact forces that
/// holds the robot still at `q` (`u = g_actuated` without contacts). Allocates (set-up only).
pub(crate) fn quasi_static(
    model: &Model,
    actuation: super::actuation::Actuation,
    contact_jacobian: &nalgebra::DMatrix<f64>,
    q: &[f64],
) -> Result<nalgebra::DVector<f64>> {
    let to_ocp = |e: crate::multibody::MultibodyError| OcpError::InvalidArgument(format!("quasi-static controls: {e}"));
    let mut data = crate::multibody::Data::new(model);
    let zero = vec![0.0; model.nv];
    let g = crate::multibody::rnea(model, &mut data, q, &zero, &zero).map_err(to_ocp)?.clone();
    let (nv, nu, nc) = (model.nv, actuation.nu(model), contact_jacobian.nrows());
    let o = actuation.offset(model);
    let mut b = nalgebra::DMatrix::zeros(nv, nu + nc);
    for i in 0..nu {
        b[(o + i, i)] = 1.0;
    }
    b.view_mut((0, nu), (nv, nc)).copy_from(&contact_jacobian.transpose());
    let svd = b.svd(true, true);
    let eps = 1e-12 * (nv.max(nu + nc) as f64) * svd.singular_values.max();
    let pinv = svd.pseudo_inverse(eps).map_err(|e| OcpError::InvalidArgument(format!("quasi-static controls: {e}")))?;
    Ok((pinv * g).rows(0, nu).into_owned())
}
