//! The shooting problem: `x0`, `T` running nodes and a terminal node, with their datas.
//!
//! `J(xs, us) = Σ_{k<T} ℓ_k(x_k, u_k) + ℓ_T(x_T)` subject to `x_{k+1} = f_k(x_k, u_k)`.

use crate::action::{check_point, ActionData, ActionModel};
use crate::downcast::update_in_place;
use crate::error::{check_finite, check_len, check_vector, Location, OcpError, Result};
use crate::linalg::DVector;
use crate::state::StateManifold;
use rayon::prelude::*;
use std::collections::VecDeque;
use std::sync::Arc;

/// One node: a (shared) model, the data of the current iterate and a second data for trial
/// evaluations (line searches), swapped in O(1) when a trial is accepted.
pub struct Node {
    model: Arc<dyn ActionModel>,
    /// Data at the current iterate.
    pub data: ActionData,
    trial: ActionData,
}

impl Node {
    /// A node of `model` with freshly created datas (allocates; do it off the hot path).
    pub fn new(model: Arc<dyn ActionModel>) -> Self {
        let data = model.create_data();
        let trial = model.create_data();
        Self { model, data, trial }
    }
    /// The node's model.
    pub fn model(&self) -> &Arc<dyn ActionModel> {
        &self.model
    }
    /// Runs `f` on the node's model as an `M`, in place (e.g. new references between solves; the
    /// datas keep their shapes, so `f` must not change `nu` or the state). Errors, naming
    /// `location`: [`OcpError::ModelType`] when the model is not an `M`, [`OcpError::SharedModel`]
    /// when another `Arc` holds it.
    pub fn update_model<M: ActionModel + 'static, R>(
        &mut self,
        location: Location,
        f: impl FnOnce(&mut M) -> R,
    ) -> Result<R> {
        update_in_place(&mut self.model, location, |m| m.name().to_string(), f)
    }
}

/// A multiple-shooting optimal control problem over a horizon of nodes whose control sizes may
/// differ (plain, parametric hold and parameter-update nodes can be mixed freely as long as they
/// share the state manifold).
pub struct ShootingProblem {
    x0: DVector<f64>,
    nx: usize,
    ndx: usize,
    nodes: VecDeque<Node>,
    terminal: Node,
    threads: usize,
    pool: Option<Arc<rayon::ThreadPool>>,
    shifts: u64,
}

fn validate_model(model: &dyn ActionModel, location: Location, nx: usize, ndx: usize) -> Result<()> {
    let s = model.state();
    if s.nx() != nx {
        return Err(OcpError::Dimension { what: "state nx", location, expected: nx, found: s.nx() });
    }
    if s.ndx() != ndx {
        return Err(OcpError::Dimension { what: "state ndx", location, expected: ndx, found: s.ndx() });
    }
    if let Some(b) = model.control_bounds() {
        if b.len() != model.nu() {
            return Err(OcpError::Dimension { what: "control bounds", location, expected: model.nu(), found: b.len() });
        }
    }
    Ok(())
}

/// [`validate_model`] and both datas of the node against its model.
fn validate_node(node: &Node, location: Location, nx: usize, ndx: usize) -> Result<()> {
    validate_model(node.model.as_ref(), location.clone(), nx, ndx)?;
    node.model.validate_data(&node.data, location.clone())?;
    node.model.validate_data(&node.trial, location)
}

impl ShootingProblem {
    /// Builds a problem, checking that every node shares the terminal node's state sizes, that
    /// every data a model creates fits the model ([`ActionModel::validate_data`]), that `x0` has
    /// `nx` finite entries and that the horizon is not empty.
    pub fn new(x0: DVector<f64>, running: Vec<Arc<dyn ActionModel>>, terminal: Arc<dyn ActionModel>) -> Result<Self> {
        if running.is_empty() {
            return Err(OcpError::EmptyHorizon);
        }
        let (nx, ndx) = (terminal.state().nx(), terminal.state().ndx());
        if ndx == 0 {
            return Err(OcpError::InvalidArgument("the state manifold has no dimensions (ndx = 0)".into()));
        }
        check_vector("x0", Location::InitialState, x0.as_slice(), nx)?;
        let terminal = Node::new(terminal);
        validate_node(&terminal, Location::Terminal, nx, ndx)?;
        let mut nodes = VecDeque::with_capacity(running.len());
        for (k, m) in running.into_iter().enumerate() {
            let node = Node::new(m);
            validate_node(&node, Location::Node(k), nx, ndx)?;
            nodes.push_back(node);
        }
        Ok(Self { x0, nx, ndx, nodes, terminal, threads: 1, pool: None, shifts: 0 })
    }

    /// Number of running nodes `T`.
    pub fn horizon(&self) -> usize {
        self.nodes.len()
    }
    /// Size of a state point.
    pub fn nx(&self) -> usize {
        self.nx
    }
    /// Size of a state tangent vector.
    pub fn ndx(&self) -> usize {
        self.ndx
    }
    /// The state manifold (the terminal node's).
    pub fn state(&self) -> &Arc<dyn StateManifold> {
        self.terminal.model.state()
    }
    /// The initial state.
    pub fn x0(&self) -> &DVector<f64> {
        &self.x0
    }
    /// Replaces the initial state (size and finiteness checked).
    pub fn set_x0(&mut self, x0: &[f64]) -> Result<()> {
        check_vector("x0", Location::InitialState, x0, self.nx)?;
        self.x0.as_mut_slice().copy_from_slice(x0);
        Ok(())
    }
    /// Control size of running node `k` (`k < T`).
    pub fn nu(&self, k: usize) -> usize {
        self.nodes[k].model.nu()
    }
    /// Running node `k`.
    pub fn node(&self, k: usize) -> &Node {
        &self.nodes[k]
    }
    /// The running nodes in order.
    pub fn nodes(&self) -> impl ExactSizeIterator<Item = &Node> {
        self.nodes.iter()
    }
    /// Model of running node `k`.
    pub fn running_model(&self, k: usize) -> &Arc<dyn ActionModel> {
        &self.nodes[k].model
    }
    /// Data of running node `k` at the current iterate.
    pub fn running_data(&self, k: usize) -> &ActionData {
        &self.nodes[k].data
    }
    /// The terminal model.
    pub fn terminal_model(&self) -> &Arc<dyn ActionModel> {
        &self.terminal.model
    }
    /// The terminal data at the current iterate.
    pub fn terminal_data(&self) -> &ActionData {
        &self.terminal.data
    }
    /// How many times the horizon was shifted by [`Self::circular_append`] (lets solvers rotate
    /// their per-node buffers along).
    pub fn shifts(&self) -> u64 {
        self.shifts
    }

    /// Number of threads used by `calc` / `calc_diff` (1 = sequential).
    pub fn threads(&self) -> usize {
        self.threads
    }
    /// Sets the number of threads for node-parallel `calc` / `calc_diff`. Results are
    /// bit-identical to the sequential ones: nodes are independent and the cost is summed in
    /// node order afterwards.
    pub fn set_threads(&mut self, threads: usize) -> Result<()> {
        if threads == 0 {
            return Err(OcpError::InvalidArgument("the thread count must be at least 1".into()));
        }
        self.pool = if threads > 1 {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .map_err(|e| OcpError::InvalidArgument(format!("cannot start {threads} threads: {e}")))?;
            Some(Arc::new(pool))
        } else {
            None
        };
        self.threads = threads;
        Ok(())
    }

    /// Checks a trajectory's shape: `T + 1` states of size `nx`, `T` controls of each node's
    /// `nu`, all finite.
    pub fn check_trajectory(&self, xs: &[DVector<f64>], us: &[DVector<f64>]) -> Result<()> {
        self.check_controls(us)?;
        if xs.len() != self.horizon() + 1 {
            return Err(OcpError::Count {
                what: "states",
                location: Location::Item("the trajectory xs"),
                expected: self.horizon() + 1,
                found: xs.len(),
            });
        }
        for (k, x) in xs.iter().enumerate() {
            let loc = if k == self.horizon() { Location::Terminal } else { Location::Node(k) };
            check_vector("x", loc, x.as_slice(), self.nx)?;
        }
        Ok(())
    }

    /// Checks `T` controls of each node's size, all finite.
    pub fn check_controls(&self, us: &[DVector<f64>]) -> Result<()> {
        if us.len() != self.horizon() {
            return Err(OcpError::Count {
                what: "controls",
                location: Location::Item("the trajectory us"),
                expected: self.horizon(),
                found: us.len(),
            });
        }
        for (k, (u, n)) in us.iter().zip(&self.nodes).enumerate() {
            check_vector("u", Location::Node(k), u.as_slice(), n.model.nu())?;
        }
        Ok(())
    }

    fn for_each_node(&mut self, f: impl Fn(usize, &mut Node) + Sync + Send) {
        match &self.pool {
            Some(pool) => {
                let nodes = &mut self.nodes;
                pool.install(|| nodes.par_iter_mut().enumerate().for_each(|(k, n)| f(k, n)));
            }
            None => self.nodes.iter_mut().enumerate().for_each(|(k, n)| f(k, n)),
        }
    }

    /// Evaluates every node at `(xs, us)` and returns the total cost.
    pub fn calc(&mut self, xs: &[DVector<f64>], us: &[DVector<f64>]) -> Result<f64> {
        self.check_trajectory(xs, us)?;
        Ok(self.calc_unchecked(xs, us))
    }

    /// [`Self::calc`] without the shape checks, for solvers that validated their buffers once.
    pub fn calc_unchecked(&mut self, xs: &[DVector<f64>], us: &[DVector<f64>]) -> f64 {
        self.for_each_node(|k, n| n.model.calc(&mut n.data, xs[k].as_slice(), us[k].as_slice()));
        let t = self.nodes.len();
        self.terminal.model.calc_terminal(&mut self.terminal.data, xs[t].as_slice());
        self.cost()
    }

    /// Evaluates every node's derivatives at `(xs, us)`; call [`Self::calc`] at the same point
    /// first (models may reuse what it cached).
    pub fn calc_diff(&mut self, xs: &[DVector<f64>], us: &[DVector<f64>]) -> Result<()> {
        self.check_trajectory(xs, us)?;
        self.calc_diff_unchecked(xs, us);
        Ok(())
    }

    /// [`Self::calc_diff`] without the shape checks.
    pub fn calc_diff_unchecked(&mut self, xs: &[DVector<f64>], us: &[DVector<f64>]) {
        self.for_each_node(|k, n| n.model.calc_diff(&mut n.data, xs[k].as_slice(), us[k].as_slice()));
        let t = self.nodes.len();
        self.terminal.model.calc_diff_terminal(&mut self.terminal.data, xs[t].as_slice());
    }

    /// [`Self::calc`] and [`Self::calc_diff`] at `(xs, us)` in one sweep over the nodes
    /// ([`ActionModel::calc_and_diff`]); returns the total cost.
    pub fn calc_and_diff(&mut self, xs: &[DVector<f64>], us: &[DVector<f64>]) -> Result<f64> {
        self.check_trajectory(xs, us)?;
        Ok(self.calc_and_diff_unchecked(xs, us))
    }

    /// [`Self::calc_and_diff`] without the shape checks.
    pub fn calc_and_diff_unchecked(&mut self, xs: &[DVector<f64>], us: &[DVector<f64>]) -> f64 {
        self.for_each_node(|k, n| n.model.calc_and_diff(&mut n.data, xs[k].as_slice(), us[k].as_slice()));
        let t = self.nodes.len();
        self.terminal.model.calc_terminal(&mut self.terminal.data, xs[t].as_slice());
        self.terminal.model.calc_diff_terminal(&mut self.terminal.data, xs[t].as_slice());
        self.cost()
    }

    /// Total cost stored in the current datas (`Σ ℓ_k + ℓ_T`, summed in node order).
    pub fn cost(&self) -> f64 {
        self.nodes.iter().map(|n| n.data.cost).sum::<f64>() + self.terminal.data.cost
    }

    /// Simulates `x_{k+1} = f_k(x_k, u_k)` from `x0` into `xs` (evaluating every node). A
    /// non-finite `x_{k+1}` or cost is an [`OcpError::NonFinite`] naming the node; `xs` then holds
    /// the states up to it.
    pub fn rollout(&mut self, us: &[DVector<f64>], xs: &mut [DVector<f64>]) -> Result<()> {
        self.check_controls(us)?;
        if xs.len() != self.horizon() + 1 {
            return Err(OcpError::Count {
                what: "states",
                location: Location::Item("the rollout buffer xs"),
                expected: self.horizon() + 1,
                found: xs.len(),
            });
        }
        for (k, x) in xs.iter().enumerate() {
            check_len("x", Location::Node(k), x.as_slice(), self.nx)?;
        }
        xs[0].copy_from(&self.x0);
        for k in 0..self.horizon() {
            let n = &mut self.nodes[k];
            n.model.calc(&mut n.data, xs[k].as_slice(), us[k].as_slice());
            check_finite("xnext", Location::Node(k), n.data.xnext.as_slice())?;
            check_finite("cost", Location::Node(k), std::slice::from_ref(&n.data.cost))?;
            xs[k + 1].copy_from(&n.data.xnext);
        }
        Ok(())
    }

    /// Allocating convenience for [`Self::rollout`].
    pub fn rollout_vec(&mut self, us: &[DVector<f64>]) -> Result<Vec<DVector<f64>>> {
        let mut xs = vec![DVector::zeros(self.nx); self.horizon() + 1];
        self.rollout(us, &mut xs)?;
        Ok(xs)
    }

    /// Zero controls of the right size for every node (allocates).
    pub fn zero_controls(&self) -> Vec<DVector<f64>> {
        self.nodes.iter().map(|n| DVector::zeros(n.model.nu())).collect()
    }

    /// Evaluates running node `k` at a trial point into its trial data and returns it. For solver
    /// implementers (line searches); the current data is left untouched. Sizes are not checked.
    pub fn calc_trial(&mut self, k: usize, x: &[f64], u: &[f64]) -> &ActionData {
        let n = &mut self.nodes[k];
        n.model.calc(&mut n.trial, x, u);
        &n.trial
    }
    /// Evaluates the terminal node at a trial point into its trial data.
    pub fn calc_trial_terminal(&mut self, x: &[f64]) -> &ActionData {
        let n = &mut self.terminal;
        n.model.calc_terminal(&mut n.trial, x);
        &n.trial
    }
    /// Makes the last trial evaluations the current ones (O(1) swap per node): after an accepted
    /// line-search step, the datas then hold `calc` at the new iterate.
    pub fn accept_trials(&mut self) {
        for n in self.nodes.iter_mut().chain(std::iter::once(&mut self.terminal)) {
            std::mem::swap(&mut n.data, &mut n.trial);
        }
    }

    /// Runs `f` on the model of running node `k` as an `M`, in place, no lock and no allocation
    /// ([`Node::update_model`]); [`OcpError::NodeOutOfRange`] past the horizon.
    pub fn update_model<M: ActionModel + 'static, R>(&mut self, k: usize, f: impl FnOnce(&mut M) -> R) -> Result<R> {
        if k >= self.horizon() {
            return Err(OcpError::NodeOutOfRange { index: k, horizon: self.horizon() });
        }
        self.nodes[k].update_model(Location::Node(k), f)
    }
    /// [`Self::update_model`] on the terminal node.
    pub fn update_terminal<M: ActionModel + 'static, R>(&mut self, f: impl FnOnce(&mut M) -> R) -> Result<R> {
        self.terminal.update_model(Location::Terminal, f)
    }

    /// Replaces the model of running node `k` (creates its datas).
    pub fn replace_node(&mut self, k: usize, model: Arc<dyn ActionModel>) -> Result<()> {
        if k >= self.horizon() {
            return Err(OcpError::NodeOutOfRange { index: k, horizon: self.horizon() });
        }
        let node = Node::new(model);
        validate_node(&node, Location::Node(k), self.nx, self.ndx)?;
        self.nodes[k] = node;
        Ok(())
    }
    /// Replaces the terminal model (creates its datas).
    pub fn replace_terminal(&mut self, model: Arc<dyn ActionModel>) -> Result<()> {
        let node = Node::new(model);
        validate_node(&node, Location::Terminal, self.nx, self.ndx)?;
        self.terminal = node;
        Ok(())
    }

    /// MPC shift in O(1): drops node 0 and appends a node of `model` at the end. When `model` is
    /// the model that was dropped (same `Arc`), its datas are reused and nothing is allocated.
    pub fn circular_append(&mut self, model: Arc<dyn ActionModel>) -> Result<()> {
        let k = self.horizon();
        validate_model(model.as_ref(), Location::Node(k - 1), self.nx, self.ndx)?;
        let fresh = if Arc::ptr_eq(&self.nodes[0].model, &model) {
            None
        } else {
            let node = Node::new(model);
            validate_node(&node, Location::Node(k - 1), self.nx, self.ndx)?;
            Some(node)
        };
        let old = self.nodes.pop_front().expect("horizon is never empty");
        self.nodes.push_back(fresh.unwrap_or(old));
        self.shifts += 1;
        Ok(())
    }

    /// Inserts a running node prepared beforehand before node `k` (`k = T` appends); O(T) moves,
    /// no allocation within the horizon's capacity.
    pub fn insert_node(&mut self, k: usize, node: Node) -> Result<()> {
        if k > self.horizon() {
            return Err(OcpError::NodeOutOfRange { index: k, horizon: self.horizon() });
        }
        validate_node(&node, Location::Node(k), self.nx, self.ndx)?;
        self.nodes.insert(k, node);
        Ok(())
    }
    /// Removes running node `k` and returns it. The last running node cannot be removed.
    pub fn remove_node(&mut self, k: usize) -> Result<Node> {
        if k >= self.horizon() {
            return Err(OcpError::NodeOutOfRange { index: k, horizon: self.horizon() });
        }
        if self.nodes.len() <= 1 {
            return Err(OcpError::EmptyHorizon);
        }
        Ok(self.nodes.remove(k).expect("checked above"))
    }

    /// Validates a single point against node `k` (sizes, finiteness).
    pub fn check_node_point(&self, k: usize, x: &[f64], u: &[f64]) -> Result<()> {
        if k >= self.horizon() {
            return Err(OcpError::NodeOutOfRange { index: k, horizon: self.horizon() });
        }
        check_point(self.nodes[k].model.as_ref(), Location::Node(k), x, Some(u))
    }
}
