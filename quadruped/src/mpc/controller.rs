//! The MPC: keeps one problem and one solver alive, shifts the horizon by one node per cycle with
//! recycled nodes, updates every node's references in place, warm-starts from the previous
//! solution shifted by one node, solves, and returns the forces to apply.

use super::layout::{horizon_layout_into, NodeKind};
use super::settings::{MpcSettings, OcpKind};
use crate::centroidal::{
    step_node, time_node, FootSpeedPenalty, ForceModel, ForceNodeSpec, Integration, LeverArm, ParamLayout, StateLayout,
    StepCost, TimeCost,
};
use crate::planning::Gait;
use ocp_core::{DVector, HoldNode, Location, Node, OcpError, ParameterUpdateNode, RecedingHorizon, ShootingProblem};
use ocp_solvers::{DdpSolver, SolveArgs, SolveStatus, Solver, SolverKind};
use std::sync::Arc;
use std::time::Instant;

/// What the MPC reads each cycle (local frame L).
#[derive(Debug, Clone, Copy)]
pub struct MpcInput<'a> {
    /// Current centroidal state `[p, rpy, v, ω]`.
    pub state: [f64; 12],
    /// Current foot positions (xy).
    pub feet: [[f64; 2]; 4],
    /// Current foot velocities (xy, real time) (Δt OCP speed penalty of a foot already flying).
    pub foot_velocity: [[f64; 2]; 4],
    /// Current foot accelerations (xy, real time) (Δt OCP speed penalty of a foot already flying).
    pub foot_acceleration: [[f64; 2]; 4],
    /// The contact timeline from node 0 (rolled by the caller by one node per cycle).
    pub gait: &'a Gait,
    /// Reference states `x*[0 ..= n]`.
    pub references: &'a [[f64; 12]],
    /// Foothold of every foot at every node `0 ..= n` (stance: where it stands; swing: where it
    /// will land), e.g. from the footstep heuristic.
    pub footholds: &'a [[[f64; 2]; 4]],
}

/// What the MPC returns.
#[derive(Debug, Clone)]
pub struct MpcOutput {
    /// Forces of the first force node (FL, FR, HL, HR × xyz).
    pub forces: [f64; 12],
    /// Solver status.
    pub status: SolveStatus,
    /// Iterations used.
    pub iterations: usize,
    /// Final cost.
    pub cost: f64,
    /// Forces of every force node `0 .. n` (the whole predicted force trajectory).
    pub force_plan: Vec<[f64; 12]>,
    /// Predicted centroidal states at the force nodes `0 ..= n`.
    pub predicted: Vec<[f64; 12]>,
    /// Footholds after the optimisation: the next landing position of each foot (footstep and
    /// Δt OCPs; the footholds otherwise).
    pub footholds: [[f64; 2]; 4],
    /// Optimised integration time of the current phase (Δt OCP).
    pub phase_dt: Option<f64>,
    /// Every time node of the horizon as `(first force node, optimised Δt)` (Δt OCP).
    pub phase_dts: Vec<(usize, f64)>,
    /// Wall time of the cycle (ms).
    pub solve_ms: f64,
    /// Whether the horizon was shifted in place (`false`: built anew, e.g. the first cycle).
    pub shifted: bool,
}

/// The prepared cycle: the solver and its warm start `(xs, us)`.
pub type PreparedCycle<'a> = (&'a mut DdpSolver, &'a [DVector<f64>], &'a [DVector<f64>]);

/// The persistent horizon: the solver (owning the problem), the node kinds, pool and warm start
/// of the receding horizon, and `x0`.
struct Horizon {
    solver: DdpSolver,
    nodes: RecedingHorizon<NodeKind>,
    x0: DVector<f64>,
}

/// Model predictive controller over one of the four OCPs.
///
/// The first cycle builds the problem and the solver. Every later cycle, with the gait rolled by
/// one node, drops the nodes that left the horizon (recycled into a pool), appends the new tail
/// nodes (from the pool when one of the same shape exists), updates every node's contacts,
/// references and footholds in place ([`ShootingProblem::update_model`]: no lock, no allocation), sets
/// `x0`, and warm-starts from the previous solution shifted by one node. If the new horizon is not
/// the previous one shifted by one node or unchanged (the caller skipped or reset), it is
/// rebuilt. Runs `settings.iterations` iterations of FDDP (box-FDDP for the Δt OCP).
pub struct Mpc {
    settings: MpcSettings,
    layout: Vec<NodeKind>,
    horizon: Option<Horizon>,
}

/// The augmented state of `kind`'s OCP.
fn state_layout(kind: OcpKind) -> StateLayout {
    StateLayout(layout_of(kind))
}

fn layout_of(kind: OcpKind) -> ParamLayout {
    match kind {
        OcpKind::Linear | OcpKind::NonLinear => ParamLayout::default(),
        OcpKind::Footstep => ParamLayout { feet: true, dt: false },
        OcpKind::DtOptim => ParamLayout { feet: true, dt: true },
    }
}

/// Number of nodes of the flying phase ending at force node `k` for `foot`.
fn swing_nodes(gait: &Gait, foot: usize, k: usize) -> usize {
    (0..k).rev().take_while(|&j| !gait.contacts(j)[foot]).count().max(1)
}

impl Mpc {
    /// An MPC with validated settings.
    pub fn new(settings: MpcSettings) -> Result<Self, OcpError> {
        settings.params.validate().map_err(|e| OcpError::InvalidArgument(e.to_string()))?;
        if settings.nodes == 0 || !(settings.dt > 0.0 && settings.dt.is_finite()) {
            return Err(OcpError::InvalidArgument("the MPC needs at least one node and a positive dt".into()));
        }
        Ok(Self { settings, layout: Vec::new(), horizon: None })
    }
    /// The settings.
    pub fn settings(&self) -> &MpcSettings {
        &self.settings
    }
    /// Forgets the horizon and the warm start (the next cycle rebuilds).
    pub fn reset(&mut self) {
        self.horizon = None;
    }

    fn force_spec(&self, input: &MpcInput, k: usize, terminal: bool) -> ForceNodeSpec {
        ForceNodeSpec {
            contacts: input.gait.contacts(k),
            x_ref: input.references[k],
            footholds: input.footholds[k],
            heuristic_footholds: input.footholds[k],
            dt: self.settings.dt,
            terminal,
        }
    }

    fn force_model(&self, input: &MpcInput, k: usize, terminal: bool) -> ForceModel {
        let s = &self.settings;
        let (lever, scheme) = match s.kind {
            OcpKind::Linear => (LeverArm::Reference, Integration::Implicit),
            _ => (LeverArm::State, Integration::Explicit),
        };
        ForceModel::new(&s.params, &s.weights, layout_of(s.kind), lever, scheme, self.force_spec(input, k, terminal))
    }

    fn speed_penalty(&self, input: &MpcInput, foot: usize, k: usize) -> FootSpeedPenalty {
        let s = &self.settings;
        let first = !input.gait.contacts(0)[foot] && (1..k).all(|j| !input.gait.contacts(j)[foot]);
        FootSpeedPenalty {
            weight: s.speed_weight,
            v_lim: s.speed_limit,
            nodes: swing_nodes(input.gait, foot, k) as f64,
            v0: if first { input.foot_velocity[foot] } else { [0.0; 2] },
            a0: if first { input.foot_acceleration[foot] } else { [0.0; 2] },
            origin: first.then_some(input.feet[foot]),
        }
    }

    /// A new node (allocates; only when the pool has none of this shape).
    fn new_node(&self, input: &MpcInput, kind: &NodeKind) -> Result<Node, OcpError> {
        let s = &self.settings;
        let pl = layout_of(s.kind);
        Ok(match kind {
            NodeKind::Force(k) => {
                let fm = Arc::new(self.force_model(input, *k, false));
                Node::new(Arc::new(HoldNode::new(fm)))
            }
            NodeKind::Step(k, mask) => {
                let landing: Vec<usize> = (0..4).filter(|&i| mask[i]).collect();
                let speed =
                    if pl.dt { landing.iter().map(|&i| self.speed_penalty(input, i, *k)).collect() } else { vec![] };
                let cost = StepCost {
                    state_weights: s.weights.state,
                    x_ref: input.references[*k],
                    heuristic_weights: s.step_heuristic_weights,
                    heuristic_footholds: input.footholds[*k],
                    step_weights: s.step_weights,
                    landing,
                    speed,
                    layout: pl,
                };
                Node::new(Arc::new(step_node(cost)?))
            }
            NodeKind::Time(k) => {
                let cost = TimeCost {
                    state_weights: s.weights.state,
                    x_ref: input.references[*k],
                    dt_weight: s.dt_weight,
                    dt_ref: s.dt,
                };
                Node::new(Arc::new(time_node(pl, cost, s.dt * s.dt_bounds.0, s.dt * s.dt_bounds.1)?))
            }
        })
    }

    /// Rewrites the description of running node `j` of `problem`, of kind `kind`, for this cycle
    /// (in place, no allocation).
    fn update_node(
        &self,
        problem: &mut ShootingProblem,
        j: usize,
        input: &MpcInput,
        kind: &NodeKind,
    ) -> Result<(), OcpError> {
        let at = Location::Node(j);
        match kind {
            NodeKind::Force(k) => {
                let spec = self.force_spec(input, *k, false);
                problem.update_model(j, |h: &mut HoldNode| h.update_model(at, |fm: &mut ForceModel| fm.update(spec)))?
            }
            NodeKind::Step(k, mask) => problem.update_model(j, |n: &mut ParameterUpdateNode| {
                n.update_cost(at, |c: &mut StepCost| {
                    c.x_ref = input.references[*k];
                    c.heuristic_footholds = input.footholds[*k];
                    let mut l = 0;
                    for i in 0..4 {
                        if mask[i] {
                            if let Some(p) = c.speed.get_mut(l) {
                                *p = self.speed_penalty(input, i, *k);
                            }
                            l += 1;
                        }
                    }
                })
            })?,
            NodeKind::Time(k) => problem.update_model(j, |n: &mut ParameterUpdateNode| {
                n.update_cost(at, |c: &mut TimeCost| c.x_ref = input.references[*k])
            })?,
        }
    }

    /// `x0 = [x, c, Δt]`: stance feet stand where they are; a swing foot's parameter starts
    /// under its shoulder (the original's `p0`) and its step node moves it to the landing point,
    /// so the step cost `½‖w_step·Δc‖²` measures the step from there and not from the foot's
    /// position in the air, which the previous cycle's landing point decided (a feedback loop;
    /// docs/closed-loop.md, "The start of a walk").
    fn write_x0(&self, input: &MpcInput, x0: &mut DVector<f64>) {
        let sl = state_layout(self.settings.kind);
        x0.as_mut_slice()[sl.base()].copy_from_slice(&input.state);
        let stance = input.gait.contacts(0);
        for i in 0..4 {
            if let Some(c) = sl.foothold(i) {
                let p = if stance[i] { input.feet[i] } else { self.settings.params.shoulders[i] };
                x0.as_mut_slice()[c].copy_from_slice(&p);
            }
        }
        if let Some(i) = sl.dt() {
            x0[i] = self.settings.dt;
        }
    }

    /// The default control of a node: the weight shared by the stance feet, zero steps, nominal Δt.
    fn default_control(&self, input: &MpcInput, kind: &NodeKind, u: &mut DVector<f64>) {
        let s = &self.settings;
        u.fill(0.0);
        match kind {
            NodeKind::Force(k) => {
                let c = input.gait.contacts(*k);
                let nc = c.iter().filter(|b| **b).count().max(1) as f64;
                for i in 0..4 {
                    if c[i] {
                        u[3 * i + 2] = s.params.mass * s.params.gravity / nc;
                    }
                }
            }
            NodeKind::Step(..) => {}
            NodeKind::Time(_) => u[0] = s.dt,
        }
    }

    fn build(&mut self, input: &MpcInput) -> Result<(), OcpError> {
        let s = &self.settings;
        let sl = state_layout(s.kind);
        let nx = sl.nx();
        let mut nodes = Vec::with_capacity(self.layout.len());
        for kind in &self.layout {
            nodes.push(self.new_node(input, kind)?.model().clone());
        }
        let terminal = Arc::new(self.force_model(input, s.nodes, true));
        // the problem is the only owner of every model (each is updated in place through it)
        let mut x0 = DVector::zeros(nx);
        self.write_x0(input, &mut x0);
        let pb = ShootingProblem::new(x0.clone(), nodes, Arc::new(HoldNode::new(terminal)))?;
        let kind = if s.kind == OcpKind::DtOptim { SolverKind::BoxFddp } else { SolverKind::Fddp };
        let (mut xs, mut us) = (Vec::new(), Vec::new());
        for kind in &self.layout {
            let mut x = x0.clone();
            x.as_mut_slice()[sl.base()].copy_from_slice(&input.references[kind.force_node()]);
            xs.push(x);
            let mut u = DVector::zeros(kind.nu());
            self.default_control(input, kind, &mut u);
            us.push(u);
        }
        let mut xt = x0.clone();
        xt.as_mut_slice()[sl.base()].copy_from_slice(&input.references[s.nodes]);
        xs.push(xt);
        xs[0].copy_from(&x0);
        let nodes = RecedingHorizon::new(self.layout.iter().cloned(), xs, us);
        let mut solver = DdpSolver::new(kind, pb);
        super::register_force_node_shapes(&mut solver);
        self.horizon = Some(Horizon { solver, nodes, x0 });
        Ok(())
    }

    /// Shifts the persistent horizon to `self.layout` in place ([`RecedingHorizon`]); false if
    /// it must be rebuilt.
    fn shift(&mut self, input: &MpcInput) -> Result<bool, OcpError> {
        let Some(mut h) = self.horizon.take() else { return Ok(false) };
        if !h.nodes.align(&self.layout) {
            return Ok(false);
        }
        // warm start from the previous solution, node by node (before the problem changes)
        let sl = state_layout(self.settings.kind);
        h.nodes.shift_warm_start(
            &self.layout,
            (h.solver.xs(), h.solver.us()),
            h.x0.len(),
            |kind, u| self.default_control(input, kind, u),
            |kind, x, last| {
                let k = kind.map(|l| l.force_node()).unwrap_or(self.settings.nodes);
                if let Some(last) = last {
                    x.as_mut_slice()[sl.params()].copy_from_slice(&last.as_slice()[sl.params()]);
                }
                x.as_mut_slice()[sl.base()].copy_from_slice(&input.references[k]);
            },
        );
        h.nodes.reshape(h.solver.problem_mut(), &self.layout, |kind| self.new_node(input, kind))?;
        // this cycle's references, contacts and footholds
        let problem = h.solver.problem_mut();
        for (j, kind) in h.nodes.kinds().iter().enumerate() {
            self.update_node(problem, j, input, kind)?;
        }
        let spec = self.force_spec(input, self.settings.nodes, true);
        problem.update_terminal(|t: &mut HoldNode| {
            t.update_model(Location::Terminal, |fm: &mut ForceModel| fm.update(spec))
        })??;
        let mut x0 = std::mem::replace(&mut h.x0, DVector::zeros(0));
        self.write_x0(input, &mut x0);
        h.solver.problem_mut().set_x0(x0.as_slice())?;
        h.nodes.set_first_state(&x0);
        h.x0 = x0;
        self.horizon = Some(h);
        Ok(true)
    }

    /// Brings the horizon to this cycle (shifting in place when possible) and prepares the warm
    /// start, without solving; returns whether it was shifted in place.
    pub fn prepare(&mut self, input: &MpcInput) -> Result<bool, OcpError> {
        let n = self.settings.nodes;
        if input.references.len() < n + 1 || input.footholds.len() < n + 1 {
            return Err(OcpError::InvalidArgument(format!(
                "the MPC needs {} references and footholds, got {} and {}",
                n + 1,
                input.references.len(),
                input.footholds.len()
            )));
        }
        let mut layout = std::mem::take(&mut self.layout);
        horizon_layout_into(self.settings.kind, input.gait, n, &mut layout);
        self.layout = layout;
        if self.shift(input)? {
            return Ok(true);
        }
        self.build(input)?;
        Ok(false)
    }

    /// The prepared solver and its warm start (after [`Self::prepare`]), for benchmarks.
    pub fn prepared(&mut self) -> Option<PreparedCycle<'_>> {
        let len = self.layout.len();
        self.horizon.as_mut().map(|h| {
            let (xs, us) = h.nodes.warm_start(len);
            (&mut h.solver, xs, us)
        })
    }

    /// One MPC cycle. Allocates its output; [`Self::solve_into`] reuses one.
    pub fn solve(&mut self, input: &MpcInput) -> Result<MpcOutput, OcpError> {
        let mut out = MpcOutput {
            forces: [0.0; 12],
            status: SolveStatus::MaxIterations,
            iterations: 0,
            cost: f64::NAN,
            force_plan: Vec::with_capacity(self.settings.nodes),
            predicted: Vec::with_capacity(self.settings.nodes + 1),
            footholds: [[0.0; 2]; 4],
            phase_dt: None,
            phase_dts: Vec::with_capacity(self.settings.nodes),
            solve_ms: 0.0,
            shifted: false,
        };
        self.solve_into(input, &mut out)?;
        Ok(out)
    }

    /// One MPC cycle, written into `out` (the output of an earlier cycle): no allocation once the
    /// horizon's node shapes have been seen and `out`'s lists have held a horizon's worth.
    pub fn solve_into(&mut self, input: &MpcInput, out: &mut MpcOutput) -> Result<(), OcpError> {
        let t0 = Instant::now();
        let shifted = self.prepare(input)?;
        let iterations = self.settings.iterations;
        let (solver, xs, us) = self.prepared().expect("prepared above");
        let status = solver.solve(SolveArgs::from_guess(xs, us).max_iter(iterations))?;
        let solve_ms = t0.elapsed().as_secs_f64() * 1e3;
        self.write_output(input, status, solve_ms, out);
        out.shifted = shifted;
        Ok(())
    }

    fn write_output(&self, input: &MpcInput, status: SolveStatus, solve_ms: f64, out: &mut MpcOutput) {
        let sl = state_layout(self.settings.kind);
        let h = self.horizon.as_ref().expect("solved");
        let (xs, us) = (h.solver.xs(), h.solver.us());
        let layout = &self.layout;
        let first_force = layout.iter().position(|n| matches!(n, NodeKind::Force(_))).unwrap_or(0);
        out.forces.copy_from_slice(us[first_force].as_slice());
        let (predicted, force_plan) = (&mut out.predicted, &mut out.force_plan);
        predicted.clear();
        force_plan.clear();
        for (j, node) in layout.iter().enumerate() {
            if matches!(node, NodeKind::Force(_)) {
                let mut x = [0.0; 12];
                x.copy_from_slice(&xs[j].as_slice()[sl.base()]);
                predicted.push(x);
                let mut f = [0.0; 12];
                f.copy_from_slice(us[j].as_slice());
                force_plan.push(f);
            }
        }
        let mut x = [0.0; 12];
        x.copy_from_slice(&xs[layout.len()].as_slice()[sl.base()]);
        predicted.push(x);
        let footholds = &mut out.footholds;
        *footholds = input.footholds[0];
        for i in 0..4 {
            if let Some(c) = sl.foothold(i) {
                // the foothold held after the first step node moving this foot, else the current one
                let after = layout.iter().position(|nd| matches!(nd, NodeKind::Step(_, l) if l[i]));
                let y = &xs[after.map(|j| j + 1).unwrap_or(0)];
                footholds[i].copy_from_slice(&y.as_slice()[c]);
            }
        }
        out.phase_dt = sl.dt().map(|dti| {
            let after = layout.iter().position(|nd| matches!(nd, NodeKind::Time(1))).map(|j| j + 1).unwrap_or(0);
            xs[after][dti]
        });
        out.phase_dts.clear();
        out.phase_dts.extend(layout.iter().enumerate().filter_map(|(j, nd)| {
            if let NodeKind::Time(k) = nd {
                Some((*k, us[j][0]))
            } else {
                None
            }
        }));
        (out.status, out.iterations, out.cost, out.solve_ms) =
            (status, h.solver.iterations(), h.solver.cost(), solve_ms);
    }
}
