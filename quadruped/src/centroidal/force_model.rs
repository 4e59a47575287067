//! The force node shared by the four OCPs: centroidal dynamics and the stage cost, optionally with
//! the footholds and the integration time as static parameters.

use super::cone::FrictionCone;
use super::dynamics::{CentroidalDynamics, Integration, LeverArm, StepJacobians};
use super::params::CentroidalParams;
use super::shoulder::{ShoulderForm, ShoulderPenalty};
use super::state_layout::ParamLayout;
use super::tracking::state_tracking;
use nalgebra::Vector3;
use ocp_core::{ParametricActionModel, ParametricData, StateManifold, VectorState};
use serde::{Deserialize, Serialize};
use std::sync::Arc;

/// Weights of the force-node cost (the original code's convention: residual weights `w`, cost
/// `½‖w ⊙ r‖²`, i.e. quadratic coefficient `½w²`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct ForceWeights {
    /// State tracking `½‖w_s ⊙ (x − x*)‖²`.
    pub state: [f64; 12],
    /// Force regularisation `½‖w_f (u − u_ref)‖²`.
    pub force: f64,
    /// Friction-cone penalty weight `k`.
    pub friction: f64,
    /// Shoulder penalty weight (0 disables it).
    pub shoulder: f64,
    /// Shoulder distance limit `d_lim` (m).
    pub d_lim: f64,
    /// Paper (squared) or original-code (linear) hinge.
    pub shoulder_form: ShoulderForm,
    /// Heuristic foothold cost `½‖w_h ⊙ (c − c_heur)‖²` per stance foot (x, y), footstep OCPs.
    pub heuristic: [f64; 2],
    /// `u_ref,z = m·g/n_c` on stance feet (the paper's relative forces); otherwise `u_ref = 0`.
    pub relative_forces: bool,
}

impl Default for ForceWeights {
    /// The linear/non-linear OCP weights of the original wrapper (facts §1.1): `w_s = √P` of the
    /// OSQP MPC, `w_f = 0.01`, `k = 1`, shoulder `2` with `d_lim = 0.225`.
    fn default() -> Self {
        let s05 = 0.5f64.sqrt();
        Self {
            state: [
                s05,
                s05,
                2f64.sqrt(),
                0.11f64.sqrt(),
                0.11f64.sqrt(),
                0.11f64.sqrt(),
                (2.0 * s05).sqrt(),
                (2.0 * s05).sqrt(),
                (2.0 * 2f64.sqrt()).sqrt(),
                (0.05 * 0.11f64.sqrt()).sqrt(),
                (0.05 * 0.11f64.sqrt()).sqrt(),
                (0.05 * 0.11f64.sqrt()).sqrt(),
            ],
            force: 0.01,
            friction: 1.0,
            shoulder: 2.0,
            d_lim: 0.225,
            shoulder_form: ShoulderForm::Squared,
            heuristic: [0.3, 0.4],
            relative_forces: true,
        }
    }
}

/// What varies from node to node.
#[derive(Debug, Clone, PartialEq)]
pub struct ForceNodeSpec {
    /// Stance flags.
    pub contacts: [bool; 4],
    /// Reference state `x*`.
    pub x_ref: [f64; 12],
    /// Footholds (the contact points) when they are not parameters (and the starting guess
    /// otherwise).
    pub footholds: [[f64; 2]; 4],
    /// Heuristic footholds (footstep OCPs).
    pub heuristic_footholds: [[f64; 2]; 4],
    /// Integration time when it is not a parameter.
    pub dt: f64,
    /// Terminal node: no force regularisation and no cone penalty.
    pub terminal: bool,
}

/// Force node: [`CentroidalDynamics`] and the cost
///
/// `ℓ = s·½‖w_s(x − x*)‖² + s·½‖w_f(u − u_ref)‖² + Σ_stance cone(f_i) + Σ_stance shoulder_i(x, c_i)
///      + Σ_stance ½‖w_h(c_i − c_i,heur)‖²`
///
/// with `s = Δt` when Δt is a parameter (paper eq. 16) and `s = 1` otherwise. As a
/// [`ParametricActionModel`] it carries the parameters of its [`ParamLayout`]; wrap it in a
/// [`ocp_core::HoldNode`] to get an action model on `ℝ¹² × ℝ^np`.
pub struct ForceModel {
    state: Arc<dyn StateManifold>,
    params: CentroidalParams,
    weights: ForceWeights,
    layout: ParamLayout,
    lever: LeverArm,
    scheme: Integration,
    cone: FrictionCone,
    shoulder: ShoulderPenalty,
    shoulders: [[f64; 2]; 4],
    node: NodeState,
}

/// What changes from cycle to cycle: updated in place by [`ForceModel::update`] (an MPC shifts its
/// horizon without rebuilding models, through [`ocp_core::ShootingProblem::update_model`]).
struct NodeState {
    spec: ForceNodeSpec,
    dynamics: CentroidalDynamics,
    u_ref: [f64; 12],
}

impl NodeState {
    fn new(
        params: &CentroidalParams,
        weights: &ForceWeights,
        lever: LeverArm,
        scheme: Integration,
        spec: ForceNodeSpec,
    ) -> Self {
        let c_ref = Vector3::new(spec.x_ref[0], spec.x_ref[1], spec.x_ref[2]);
        let dynamics = CentroidalDynamics::new(params, spec.x_ref[5], spec.contacts, lever, c_ref, scheme);
        let nc = spec.contacts.iter().filter(|c| **c).count();
        let mut u_ref = [0.0; 12];
        if weights.relative_forces && nc > 0 {
            for i in 0..4 {
                if spec.contacts[i] {
                    u_ref[3 * i + 2] = params.mass * params.gravity / nc as f64;
                }
            }
        }
        Self { spec, dynamics, u_ref }
    }
}

impl ForceModel {
    /// A force node (parameters are validated by [`CentroidalParams::validate`]).
    pub fn new(
        params: &CentroidalParams,
        weights: &ForceWeights,
        layout: ParamLayout,
        lever: LeverArm,
        scheme: Integration,
        spec: ForceNodeSpec,
    ) -> Self {
        Self {
            state: Arc::new(VectorState::new(12)),
            node: NodeState::new(params, weights, lever, scheme, spec),
            cone: FrictionCone {
                mu: params.mu,
                min_fz: params.min_fz,
                max_fz: params.max_fz,
                weight: weights.friction,
            },
            shoulder: ShoulderPenalty { weight: weights.shoulder, d_lim: weights.d_lim, form: weights.shoulder_form },
            shoulders: params.shoulders,
            params: params.clone(),
            weights: weights.clone(),
            layout,
            lever,
            scheme,
        }
    }
    /// Replaces the node's description in place (contacts, reference, contact points,
    /// heuristic, Δt), no allocation; inside a problem, through
    /// [`ocp_core::ShootingProblem::update_model`].
    pub fn update(&mut self, spec: ForceNodeSpec) {
        self.node = NodeState::new(&self.params, &self.weights, self.lever, self.scheme, spec);
    }
    /// The node's description.
    pub fn spec(&self) -> ForceNodeSpec {
        self.node.spec.clone()
    }
    /// The reference forces `u_ref`.
    pub fn u_ref(&self) -> [f64; 12] {
        self.node.u_ref
    }
    /// The friction cone of this node.
    pub fn cone(&self) -> &FrictionCone {
        &self.cone
    }

    fn feet(&self, st: &NodeState, p: &[f64]) -> [[f64; 2]; 4] {
        if self.layout.feet {
            [[p[0], p[1]], [p[2], p[3]], [p[4], p[5]], [p[6], p[7]]]
        } else {
            st.spec.footholds
        }
    }
    fn dt(&self, st: &NodeState, p: &[f64]) -> f64 {
        self.layout.dt_index().map(|i| p[i]).unwrap_or(st.spec.dt)
    }

    /// Cost, and with `d` given, all cost derivatives (accumulated into zeroed blocks).
    fn cost(
        &self,
        st: &NodeState,
        feet: &[[f64; 2]; 4],
        dt: f64,
        x: &[f64],
        p: &[f64],
        u: &[f64],
        mut d: Option<&mut ParametricData>,
    ) -> f64 {
        let dti = self.layout.dt_index();
        let scale = if self.layout.dt { dt } else { 1.0 };
        let w = &self.weights;
        // state tracking (× Δt)
        let mut total = state_tracking(&w.state, &st.spec.x_ref, x, scale, dti, d.as_deref_mut());
        if !st.spec.terminal {
            total += self.force_costs(st, u, scale, dti, d.as_deref_mut());
        }
        // shoulder-to-contact penalty on stance feet
        if self.shoulder.weight > 0.0 {
            let pos = Vector3::new(x[0], x[1], x[2]);
            let rpy = Vector3::new(x[3], x[4], x[5]);
            for i in 0..4 {
                if !st.spec.contacts[i] {
                    continue;
                }
                let (v, g, h) = self.shoulder.eval(&pos, &rpy, self.shoulders[i], feet[i]);
                total += v;
                let Some(d) = d.as_deref_mut() else { continue };
                if v == 0.0 {
                    // inactive hinge: zero gradient and Hessian
                    continue;
                }
                let (lx, lxx) = (d.l.lx.as_mut_slice(), d.l.lxx.as_mut_slice());
                for a in 0..6 {
                    lx[a] += g[a];
                    for b in 0..6 {
                        lxx[12 * b + a] += h[(a, b)];
                    }
                }
                if self.layout.feet {
                    for a in 0..2 {
                        d.lp[2 * i + a] += g[6 + a];
                        for b in 0..2 {
                            d.lpp[(2 * i + a, 2 * i + b)] += h[(6 + a, 6 + b)];
                        }
                        for b in 0..6 {
                            d.lxp[(b, 2 * i + a)] += h[(b, 6 + a)];
                        }
                    }
                }
            }
        }
        // heuristic footholds on stance feet
        if self.layout.feet {
            for i in 0..4 {
                if !st.spec.contacts[i] {
                    continue;
                }
                for a in 0..2 {
                    let (w2, e) = (w.heuristic[a] * w.heuristic[a], p[2 * i + a] - st.spec.heuristic_footholds[i][a]);
                    total += 0.5 * w2 * e * e;
                    if let Some(d) = d.as_deref_mut() {
                        d.lp[2 * i + a] += w2 * e;
                        d.lpp[(2 * i + a, 2 * i + a)] += w2;
                    }
                }
            }
        }
        total
    }

    /// The Jacobians of the step at the footholds `feet` and phase duration `dt` (from
    /// [`Self::feet`], [`Self::dt`]) and the cost with all its derivatives (`d.cost` included).
    fn derivatives(
        &self,
        st: &NodeState,
        feet: &[[f64; 2]; 4],
        dt: f64,
        d: &mut ParametricData,
        x: &[f64],
        p: &[f64],
        u: &[f64],
    ) {
        let np = self.layout.np();
        let ParametricData { fx, fu, fp, .. } = d;
        st.dynamics.jacobians(
            x,
            feet,
            dt,
            u,
            StepJacobians {
                fx,
                fu,
                fp: (np > 0).then_some(fp),
                feet_col: self.layout.feet.then_some(0),
                dt_col: self.layout.dt_index(),
            },
        );
        d.clear_cost_derivatives();
        d.cost = self.cost(st, feet, dt, x, p, u, Some(d));
    }

    /// The force terms of [`Self::cost`]: `s·½‖w_f(u − u_ref)‖²` and the cone penalty of the
    /// stance feet (value only without `d`).
    fn force_costs(
        &self,
        st: &NodeState,
        u: &[f64],
        scale: f64,
        dti: Option<usize>,
        d: Option<&mut ParametricData>,
    ) -> f64 {
        let w2 = self.weights.force * self.weights.force;
        let u: &[f64; 12] = u.try_into().expect("a force node has 12 controls");
        let mut lf = 0.0;
        for j in 0..12 {
            let e = u[j] - st.u_ref[j];
            lf += 0.5 * w2 * e * e;
        }
        let mut total = scale * lf;
        let cone = self.cone.weight > 0.0;
        let Some(d) = d else {
            if cone {
                for i in (0..4).filter(|&i| st.spec.contacts[i]) {
                    total += self.cone.value(&Vector3::new(u[3 * i], u[3 * i + 1], u[3 * i + 2]));
                }
            }
            return total;
        };
        {
            let lu: &mut [f64; 12] = d.l.lu.as_mut_slice().try_into().expect("a force node has 12 controls");
            let luu: &mut [f64; 144] = d.l.luu.as_mut_slice().try_into().expect("a force node has 12 controls");
            for j in 0..12 {
                lu[j] += scale * w2 * (u[j] - st.u_ref[j]);
                luu[13 * j] += scale * w2;
            }
            if cone {
                for i in (0..4).filter(|&i| st.spec.contacts[i]) {
                    let (v, g, h) = self.cone.eval(&Vector3::new(u[3 * i], u[3 * i + 1], u[3 * i + 2]));
                    total += v;
                    for a in 0..3 {
                        lu[3 * i + a] += g[a];
                        for b in 0..3 {
                            luu[12 * (3 * i + b) + 3 * i + a] += h[(a, b)];
                        }
                    }
                }
            }
        }
        if let Some(i) = dti {
            for j in 0..12 {
                d.lpu[(i, j)] += w2 * (u[j] - st.u_ref[j]);
            }
            d.lp[i] += lf;
        }
        total
    }
}

impl ParametricActionModel for ForceModel {
    fn state(&self) -> &Arc<dyn StateManifold> {
        &self.state
    }
    fn np(&self) -> usize {
        self.layout.np()
    }
    fn nu(&self) -> usize {
        12
    }
    fn name(&self) -> &str {
        "centroidal force node"
    }
    fn create_data(&self) -> ParametricData {
        ParametricData::for_model(self)
    }
    fn calc(&self, d: &mut ParametricData, x: &[f64], p: &[f64], u: &[f64]) {
        let st = &self.node;
        let (feet, dt) = (self.feet(st, p), self.dt(st, p));
        st.dynamics.step(x, &feet, dt, u, d.xnext.as_mut_slice());
        d.cost = self.cost(st, &feet, dt, x, p, u, None);
    }
    fn calc_diff(&self, d: &mut ParametricData, x: &[f64], p: &[f64], u: &[f64]) {
        let st = &self.node;
        let (feet, dt) = (self.feet(st, p), self.dt(st, p));
        self.derivatives(st, &feet, dt, d, x, p, u);
    }
    /// One evaluation of the costs (with their derivatives).
    fn calc_and_diff(&self, d: &mut ParametricData, x: &[f64], p: &[f64], u: &[f64]) {
        let st = &self.node;
        let (feet, dt) = (self.feet(st, p), self.dt(st, p));
        st.dynamics.step(x, &feet, dt, u, d.xnext.as_mut_slice());
        self.derivatives(st, &feet, dt, d, x, p, u);
    }
}
