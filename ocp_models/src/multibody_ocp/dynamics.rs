//! What the multibody differential models share beyond their fields: the
//! [`DifferentialActionModel`] plumbing, the terminal evaluation, the residual check and the cost
//! report. Each model supplies its workspace and its evaluation of the dynamics.

use super::check::check_residual;
use super::costs::MultibodyCostsData;
use super::point::MultibodyPoint;
use super::shared::{poison, terminal_point, MultibodyBase};
use crate::integrator::{DifferentialActionModel, DifferentialData};
use ocp_core::{workspace, CheckOptions, CheckReport, ControlBounds, DVector, OcpError, Result, StateManifold};
use std::sync::Arc;

/// The parts of a model's workspace that the shared code reads.
pub(crate) struct Common {
    /// The shared point.
    pub point: MultibodyPoint,
    /// The costs' data.
    pub costs: MultibodyCostsData,
    /// `u = 0`, for the terminal evaluation.
    pub zero_u: DVector<f64>,
}

impl Common {
    pub fn new(base: &MultibodyBase, nc: usize) -> Self {
        Self {
            point: MultibodyPoint::new(&base.model, nc, base.nu),
            costs: base.costs.create_data(),
            zero_u: DVector::zeros(base.nu),
        }
    }
}

/// A differential model on a [`MultibodyBase`] (free or contact dynamics).
pub(crate) trait MultibodyDynamics: Send + Sync {
    /// The model's workspace (holds a [`Common`]).
    type Workspace: Send + Sync + 'static;
    /// The common fields.
    fn base(&self) -> &MultibodyBase;
    /// A new workspace.
    fn new_workspace(&self) -> Self::Workspace;
    /// The common part of a workspace.
    fn common(ws: &mut Self::Workspace) -> &mut Common;
    /// The common part of a workspace, to read.
    fn common_ref(ws: &Self::Workspace) -> &Common;
    /// The running evaluation at `(x, u)`: dynamics into `data.a` (and `data.ax`, `data.au` when
    /// `diff`), the point completed, the costs evaluated.
    fn eval_running(&self, data: &mut DifferentialData, x: &[f64], u: &[f64], diff: bool);
}

/// The terminal evaluation (Crocoddyl's `calc(x)`): kinematics and costs at `u = 0`, no dynamics.
fn eval_terminal<T: MultibodyDynamics>(m: &T, data: &mut DifferentialData, x: &[f64], diff: bool) {
    let b = m.base();
    let c = T::common(workspace::<T::Workspace>(&mut data.workspace));
    let (q, v) = x.split_at(b.model.nq);
    if !terminal_point(&b.model, &mut c.point, b.needs, (q, v), diff) {
        poison(data, diff);
    } else if diff {
        b.costs.calc_diff(&mut c.costs, &c.point, x, c.zero_u.as_slice(), 1.0, &mut data.l);
    } else {
        data.cost = b.costs.calc(&mut c.costs, &c.point, x, c.zero_u.as_slice());
    }
}

impl<T: MultibodyDynamics> DifferentialActionModel for T {
    fn nq(&self) -> usize {
        self.base().model.nq
    }
    fn nv(&self) -> usize {
        self.base().model.nv
    }
    fn nu(&self) -> usize {
        self.base().nu
    }
    fn name(&self) -> &str {
        &self.base().name
    }
    fn state(&self) -> Option<&Arc<dyn StateManifold>> {
        Some(&self.base().state)
    }
    fn control_bounds(&self) -> Option<&ControlBounds> {
        self.base().bounds.as_ref()
    }
    fn create_data(&self) -> DifferentialData {
        let b = self.base();
        DifferentialData::new(b.model.nv, b.nu).with_workspace(self.new_workspace())
    }
    fn calc(&self, data: &mut DifferentialData, x: &[f64], u: &[f64]) {
        self.eval_running(data, x, u, false);
    }
    fn calc_diff(&self, data: &mut DifferentialData, x: &[f64], u: &[f64]) {
        self.eval_running(data, x, u, true);
    }
    fn calc_terminal(&self, data: &mut DifferentialData, x: &[f64]) {
        eval_terminal(self, data, x, false);
    }
    fn calc_diff_terminal(&self, data: &mut DifferentialData, x: &[f64]) {
        eval_terminal(self, data, x, true);
    }
}

/// The models' `check_residual`: cost `name`'s residual through the model's running evaluation.
pub(crate) fn check_named_residual<T: MultibodyDynamics>(
    m: &T,
    name: &str,
    x: &[f64],
    u: &[f64],
    options: &CheckOptions,
) -> Result<CheckReport> {
    let residual = m
        .base()
        .costs
        .residual(name)
        .ok_or_else(|| OcpError::InvalidArgument(format!("the model has no cost named '{name}'")))?;
    let mut data = m.create_data();
    let mut point_at = |x: &[f64], u: &[f64], diff: bool, k: &mut dyn FnMut(&MultibodyPoint)| {
        m.eval_running(&mut data, x, u, false);
        if diff {
            m.eval_running(&mut data, x, u, true);
        }
        k(&T::common(workspace::<T::Workspace>(&mut data.workspace)).point);
    };
    check_residual(name, residual.as_ref(), x, u, options, &mut point_at)
}

/// The models' `cost_terms`: `(name, unweighted value)` of every item after the last `calc`.
pub(crate) fn cost_terms<'a, T: MultibodyDynamics>(
    m: &'a T,
    data: &'a DifferentialData,
) -> impl Iterator<Item = (&'a str, f64)> + 'a {
    let values: &'a [f64] = match data.workspace.as_ref().and_then(|w| w.downcast_ref::<T::Workspace>()) {
        Some(ws) => &T::common_ref(ws).costs.values,
        None => &[],
    };
    m.base().costs.items().zip(values).map(|((name, _, _), &v)| (name, v))
}
