//! The MPC: builds the OCP of the current horizon, warm-starts it from the previous solution
//! shifted by one node, solves, and returns the forces to apply.

use super::layout::{horizon_layout, NodeKind};
use super::settings::{MpcSettings, OcpKind};
use crate::centroidal::{
    step_node, time_node, FootSpeedPenalty, ForceModel, ForceNodeSpec, Integration, LeverArm, ParamLayout, StepCost,
    TimeCost,
};
use crate::planning::Gait;
use ocp_core::{ActionModel, DVector, HoldNode, OcpError, ShootingProblem};
use ocp_solvers::{DdpSolver, SolveStatus, Solver, SolverKind};
use std::sync::Arc;
use std::time::Instant;

/// What the MPC reads each cycle (local frame L).
#[derive(Debug, Clone, Copy)]
pub struct MpcInput<'a> {
    /// Current centroidal state `[p, rpy, v, ω]`.
    pub state: [f64; 12],
    /// Current foot positions (xy).
    pub feet: [[f64; 2]; 4],
    /// Current foot velocities (xy) (Δt OCP speed penalty of a foot already flying).
    pub foot_velocity: [[f64; 2]; 4],
    /// The contact timeline from node 0.
    pub gait: &'a Gait,
    /// Reference states `x*[0 ..= n]`.
    pub references: &'a [[f64; 12]],
    /// Foothold of every foot at every node `0 ..= n` (stance: where it stands; swing: where it
    /// will land), e.g. from the footstep heuristic.
    pub targets: &'a [[[f64; 2]; 4]],
}

/// A cycle's solver (owning the problem) and its warm-start guess.
pub struct PreparedCycle {
    /// The solver of this cycle.
    pub solver: DdpSolver,
    /// Warm-start states.
    pub xs: Vec<DVector<f64>>,
    /// Warm-start controls.
    pub us: Vec<DVector<f64>>,
    /// The node sequence.
    pub layout: Vec<NodeKind>,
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
    /// Δt OCPs; the targets otherwise).
    pub footholds: [[f64; 2]; 4],
    /// Optimised integration time of the current phase (Δt OCP).
    pub phase_dt: Option<f64>,
    /// Every time node of the horizon as `(first force node, optimised Δt)` (Δt OCP).
    pub phase_dts: Vec<(usize, f64)>,
    /// Wall time of the solve (ms).
    pub solve_ms: f64,
}

/// Model predictive controller over one of the four OCPs. Each cycle builds the horizon's nodes
/// from the gait, references and footholds, warm-starts from the previous solution shifted by one
/// node (matched node by node, so inserted or removed step/time nodes are handled), and runs
/// `settings.iterations` iterations of FDDP (box-FDDP for the Δt OCP, whose time nodes are
/// bounded).
///
/// This first version rebuilds the problem every cycle; allocation-free shifting of a persistent
/// problem is planned (see `docs/mpc.md`).
pub struct Mpc {
    settings: MpcSettings,
    previous: Option<Solution>,
}

/// The previous cycle's node sequence and solution.
type Solution = (Vec<NodeKind>, Vec<DVector<f64>>, Vec<DVector<f64>>);

fn layout_of(kind: OcpKind) -> ParamLayout {
    match kind {
        OcpKind::Linear | OcpKind::NonLinear => ParamLayout::default(),
        OcpKind::Footstep => ParamLayout { feet: true, dt: false },
        OcpKind::DtOptim => ParamLayout { feet: true, dt: true },
    }
}

impl Mpc {
    /// An MPC with validated settings.
    pub fn new(settings: MpcSettings) -> Result<Self, OcpError> {
        settings.params.validate().map_err(|e| OcpError::InvalidArgument(e.to_string()))?;
        if settings.nodes == 0 || !(settings.dt > 0.0 && settings.dt.is_finite()) {
            return Err(OcpError::InvalidArgument("the MPC needs at least one node and a positive dt".into()));
        }
        Ok(Self { settings, previous: None })
    }
    /// The settings.
    pub fn settings(&self) -> &MpcSettings {
        &self.settings
    }
    /// Forgets the warm start.
    pub fn reset(&mut self) {
        self.previous = None;
    }

    fn force_model(&self, input: &MpcInput, k: usize, terminal: bool) -> ForceModel {
        let s = &self.settings;
        let (lever, scheme) = match s.kind {
            OcpKind::Linear => (LeverArm::Reference, Integration::Implicit),
            _ => (LeverArm::State, Integration::Explicit),
        };
        let spec = ForceNodeSpec {
            contacts: input.gait.contacts(k),
            x_ref: input.references[k],
            feet: input.targets[k],
            heuristic: input.targets[k],
            dt: s.dt,
            terminal,
        };
        ForceModel::new(&s.params, &s.weights, layout_of(s.kind), lever, scheme, spec)
    }

    /// Number of nodes of the flying phase ending at force node `k` for `foot`.
    fn swing_nodes(gait: &Gait, foot: usize, k: usize) -> usize {
        (0..k).rev().take_while(|&j| !gait.contacts(j)[foot]).count().max(1)
    }

    fn build(&self, input: &MpcInput, layout: &[NodeKind]) -> Result<ShootingProblem, OcpError> {
        let s = &self.settings;
        let n = s.nodes;
        let pl = layout_of(s.kind);
        let mut running: Vec<Arc<dyn ActionModel>> = Vec::with_capacity(layout.len());
        for node in layout {
            let m: Arc<dyn ActionModel> = match node {
                NodeKind::Force(k) => Arc::new(HoldNode::new(Arc::new(self.force_model(input, *k, false)))),
                NodeKind::Step(k, landing) => {
                    let speed = if pl.dt {
                        landing
                            .iter()
                            .map(|&i| {
                                let flying_now = !input.gait.contacts(0)[i];
                                let first = flying_now && (1..*k).all(|j| !input.gait.contacts(j)[i]);
                                FootSpeedPenalty {
                                    weight: s.speed_weight,
                                    v_lim: s.speed_limit,
                                    nodes: Self::swing_nodes(input.gait, i, *k) as f64,
                                    v0: if first { input.foot_velocity[i] } else { [0.0; 2] },
                                    a0: [0.0; 2],
                                    origin: first.then_some(input.feet[i]),
                                }
                            })
                            .collect()
                    } else {
                        vec![]
                    };
                    Arc::new(step_node(StepCost {
                        state_weights: s.weights.state,
                        x_ref: input.references[*k],
                        heuristic_weights: s.step_heuristic_weights,
                        heuristic: input.targets[*k],
                        step_weights: s.step_weights,
                        landing: landing.clone(),
                        speed,
                        layout: pl,
                    })?)
                }
                NodeKind::Time(k) => Arc::new(time_node(
                    pl,
                    TimeCost {
                        state_weights: s.weights.state,
                        x_ref: input.references[*k],
                        dt_weight: s.dt_weight,
                        dt_ref: s.dt,
                    },
                    s.dt * s.dt_bounds.0,
                    s.dt * s.dt_bounds.1,
                )?),
            };
            running.push(m);
        }
        let terminal: Arc<dyn ActionModel> = Arc::new(HoldNode::new(Arc::new(self.force_model(input, n, true))));
        ShootingProblem::new(self.initial_state(input), running, terminal)
    }

    fn initial_state(&self, input: &MpcInput) -> DVector<f64> {
        let pl = layout_of(self.settings.kind);
        let mut y = input.state.to_vec();
        if pl.feet {
            let stance = input.gait.contacts(0);
            for i in 0..4 {
                // stance feet stand where they are; a swing foot's parameter starts at its current
                // position and its step node moves it to the landing point
                let _ = stance;
                let f = input.feet[i];
                y.extend_from_slice(&f);
            }
        }
        if pl.dt {
            y.push(self.settings.dt);
        }
        DVector::from_vec(y)
    }

    fn default_guess(
        &self,
        input: &MpcInput,
        pb: &ShootingProblem,
        layout: &[NodeKind],
    ) -> (Vec<DVector<f64>>, Vec<DVector<f64>>) {
        let s = &self.settings;
        let x0 = pb.x0().clone();
        let mut xs = Vec::with_capacity(layout.len() + 1);
        let mut us = Vec::with_capacity(layout.len());
        for node in layout {
            let mut x = x0.clone();
            x.rows_mut(0, 12).copy_from_slice(&input.references[node.node()]);
            xs.push(x);
            us.push(match node {
                NodeKind::Force(k) => {
                    let c = input.gait.contacts(*k);
                    let nc = c.iter().filter(|b| **b).count().max(1) as f64;
                    DVector::from_fn(12, |j, _| {
                        if j % 3 == 2 && c[j / 3] {
                            s.params.mass * s.params.gravity / nc
                        } else {
                            0.0
                        }
                    })
                }
                NodeKind::Step(_, l) => DVector::zeros(2 * l.len()),
                NodeKind::Time(_) => DVector::from_element(1, s.dt),
            });
        }
        let mut xt = x0.clone();
        xt.rows_mut(0, 12).copy_from_slice(&input.references[s.nodes]);
        xs.push(xt);
        xs[0].copy_from(&x0);
        (xs, us)
    }

    /// Warm start: each node takes the previous solution of the node it was one step earlier.
    fn warm_start(&self, layout: &[NodeKind], guess: &mut (Vec<DVector<f64>>, Vec<DVector<f64>>)) {
        let Some((prev, pxs, pus)) = &self.previous else { return };
        for (j, node) in layout.iter().enumerate() {
            let earlier = match node {
                NodeKind::Force(k) => NodeKind::Force(k + 1),
                NodeKind::Step(k, l) => NodeKind::Step(k + 1, l.clone()),
                NodeKind::Time(k) => NodeKind::Time(k + 1),
            };
            if let Some(i) = prev.iter().position(|p| *p == earlier) {
                if pus[i].len() == guess.1[j].len() {
                    guess.1[j].copy_from(&pus[i]);
                }
                if j > 0 && pxs[i].len() == guess.0[j].len() {
                    guess.0[j].copy_from(&pxs[i]);
                }
            }
        }
        if let (Some(last), Some(prev_last)) = (guess.0.last_mut(), pxs.last()) {
            if last.len() == prev_last.len() {
                last.copy_from(prev_last);
            }
        }
    }

    /// Builds this cycle's problem and solver and the warm-start guess, without solving (the
    /// benchmark times iterations on it).
    pub fn prepare(&self, input: &MpcInput) -> Result<PreparedCycle, OcpError> {
        let s = &self.settings;
        let n = s.nodes;
        if input.references.len() < n + 1 || input.targets.len() < n + 1 {
            return Err(OcpError::InvalidArgument(format!(
                "the MPC needs {} references and targets, got {} and {}",
                n + 1,
                input.references.len(),
                input.targets.len()
            )));
        }
        let layout = horizon_layout(s.kind, input.gait, n);
        let pb = self.build(input, &layout)?;
        let mut guess = self.default_guess(input, &pb, &layout);
        self.warm_start(&layout, &mut guess);
        let kind = if s.kind == OcpKind::DtOptim { SolverKind::BoxFddp } else { SolverKind::Fddp };
        Ok(PreparedCycle { solver: DdpSolver::new(kind, pb), xs: guess.0, us: guess.1, layout })
    }

    /// One MPC cycle.
    pub fn solve(&mut self, input: &MpcInput) -> Result<MpcOutput, OcpError> {
        let t0 = Instant::now();
        let PreparedCycle { mut solver, xs, us, layout } = self.prepare(input)?;
        let s = &self.settings;
        let n = s.nodes;
        let status = solver.solve(&xs, &us, s.iterations, false, None)?;
        let solve_ms = t0.elapsed().as_secs_f64() * 1e3;
        let (xs, us) = (solver.xs().to_vec(), solver.us().to_vec());
        let first_force = layout.iter().position(|n| matches!(n, NodeKind::Force(_))).unwrap_or(0);
        let mut forces = [0.0; 12];
        forces.copy_from_slice(us[first_force].as_slice());
        let mut predicted = Vec::with_capacity(n + 1);
        let mut force_plan = Vec::with_capacity(n);
        for (j, node) in layout.iter().enumerate() {
            if matches!(node, NodeKind::Force(_)) {
                let mut x = [0.0; 12];
                x.copy_from_slice(&xs[j].as_slice()[..12]);
                predicted.push(x);
                let mut f = [0.0; 12];
                f.copy_from_slice(us[j].as_slice());
                force_plan.push(f);
            }
        }
        let mut x = [0.0; 12];
        x.copy_from_slice(&xs[layout.len()].as_slice()[..12]);
        predicted.push(x);
        let pl = layout_of(s.kind);
        let mut footholds = input.targets[0];
        if pl.feet {
            for i in 0..4 {
                // the foothold held after the first step node moving this foot, else the current one
                let after = layout.iter().position(|nd| matches!(nd, NodeKind::Step(_, l) if l.contains(&i)));
                let y = &xs[after.map(|j| j + 1).unwrap_or(0)];
                footholds[i] = [y[12 + 2 * i], y[13 + 2 * i]];
            }
        }
        let phase_dt = pl.dt.then(|| {
            let after = layout.iter().position(|nd| matches!(nd, NodeKind::Time(1))).map(|j| j + 1).unwrap_or(0);
            xs[after][20]
        });
        let phase_dts = layout
            .iter()
            .enumerate()
            .filter_map(|(j, nd)| if let NodeKind::Time(k) = nd { Some((*k, us[j][0])) } else { None })
            .collect();
        let out = MpcOutput {
            phase_dts,
            force_plan,
            forces,
            status,
            iterations: solver.iterations(),
            cost: solver.cost(),
            predicted,
            footholds,
            phase_dt,
            solve_ms,
        };
        self.previous = Some((layout, xs, us));
        Ok(out)
    }
}
