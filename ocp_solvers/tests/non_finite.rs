//! Never `Converged` with a non-finite iterate: a NaN or an infinity anywhere a model writes
//! gives `SolveStatus::NonFinite` naming the node and the quantity, for every solver; the solver
//! then solves the repaired problem; a guess declared feasible must be one.
use ocp_core::*;
use ocp_solvers::*;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

/// When the poisoned block is written as NaN.
#[derive(Clone, Copy, Debug, PartialEq)]
enum When {
    /// At every evaluation.
    Always,
    /// Only away from `u = 0` (so at every line-search trial from the zero guess).
    AwayFromZeroControls,
}

/// `x⁺ = x + u` on ℝ², `ℓ = ½‖x‖² + ½‖u‖²` (a terminal node uses the same at `u = 0`), with one
/// block replaced by NaN while `on` is set.
struct Poisoned {
    state: Arc<dyn StateManifold>,
    block: DataBlock,
    when: When,
    on: Arc<AtomicBool>,
}

impl Poisoned {
    fn poisoned(&self, u: &[f64]) -> bool {
        self.on.load(Ordering::Relaxed) && (self.when == When::Always || u.iter().any(|&a| a != 0.0))
    }
    fn poison(&self, d: &mut ActionData, u: &[f64], blocks: &[DataBlock]) {
        if blocks.contains(&self.block) && self.poisoned(u) {
            let b = self.block;
            match b {
                DataBlock::Cost => d.cost = f64::NAN,
                DataBlock::Xnext => d.xnext[1] = f64::NAN,
                DataBlock::Fx => d.fx[(1, 0)] = f64::NAN,
                DataBlock::Fu => d.fu[(0, 1)] = f64::NAN,
                DataBlock::Lx => d.l.lx[1] = f64::INFINITY,
                DataBlock::Lu => d.l.lu[0] = f64::NAN,
                DataBlock::Lxx => d.l.lxx[(1, 1)] = f64::NAN,
                DataBlock::Lxu => d.l.lxu[(0, 1)] = f64::NAN,
                DataBlock::Luu => d.l.luu[(1, 1)] = f64::NAN,
            }
        }
    }
}

impl ActionModel for Poisoned {
    fn state(&self) -> &Arc<dyn StateManifold> {
        &self.state
    }
    fn nu(&self) -> usize {
        2
    }
    fn create_data(&self) -> ActionData {
        let mut d = ActionData::for_model(self);
        d.fx.fill_with_identity();
        d.fu.fill_with_identity();
        d.l.lxx.fill_with_identity();
        d.l.luu.fill_with_identity();
        d
    }
    fn calc(&self, d: &mut ActionData, x: &[f64], u: &[f64]) {
        for i in 0..2 {
            d.xnext[i] = x[i] + u[i];
        }
        d.cost = 0.5 * (x[0] * x[0] + x[1] * x[1] + u[0] * u[0] + u[1] * u[1]);
        self.poison(d, u, &DataBlock::VALUES);
    }
    fn calc_diff(&self, d: &mut ActionData, x: &[f64], u: &[f64]) {
        d.fx.fill_with_identity();
        d.fu.fill_with_identity();
        d.l.lxx.fill_with_identity();
        d.l.luu.fill_with_identity();
        d.l.lxu.fill(0.0);
        for i in 0..2 {
            d.l.lx[i] = x[i];
            d.l.lu[i] = u[i];
        }
        self.poison(d, u, &DataBlock::ALL);
    }
}

const T: usize = 8;
const POISONED_NODE: usize = 3;

/// A problem whose node 3 (or, with `terminal`, the terminal node) is poisoned; the flag turns
/// the poison off.
fn problem(block: DataBlock, when: When, terminal: bool) -> (ShootingProblem, Arc<AtomicBool>) {
    let on = Arc::new(AtomicBool::new(true));
    let state: Arc<dyn StateManifold> = Arc::new(VectorState::new(2));
    let make = |poisoned: bool| -> Arc<dyn ActionModel> {
        let flag = if poisoned { on.clone() } else { Arc::new(AtomicBool::new(false)) };
        Arc::new(Poisoned { state: state.clone(), block, when, on: flag })
    };
    let running = (0..T).map(|k| make(!terminal && k == POISONED_NODE)).collect();
    let pb = ShootingProblem::new(DVector::from_vec(vec![1.0, -0.5]), running, make(terminal)).unwrap();
    (pb, on)
}

const KINDS: [SolverKind; 4] = [SolverKind::Ddp, SolverKind::Fddp, SolverKind::BoxDdp, SolverKind::BoxFddp];

/// Solves the poisoned problem (from `guess`), expects `expected`, checks the iterate is finite,
/// then turns the poison off and expects convergence with the same solver.
fn expect(block: DataBlock, when: When, terminal: bool, feasible_start: bool, expected: SolveStatus) {
    for kind in KINDS {
        let (pb, on) = problem(block, when, terminal);
        let mut s = DdpSolver::new(kind, pb);
        let us0 = s.problem().zero_controls();
        let status = s.solve(SolveArgs::from_guess(&[], &us0).max_iter(20).is_feasible(feasible_start)).unwrap();
        let what = format!("{kind:?}, {block} {when:?}, terminal {terminal}, feasible start {feasible_start}");
        assert_eq!(status, expected, "{what}");
        assert!(!status.converged(), "{what}");
        for v in s.xs().iter().chain(s.us()) {
            assert!(v.iter().all(|a| a.is_finite()), "{what}: the returned iterate is not finite");
        }
        on.store(false, Ordering::Relaxed);
        let status = s.solve(SolveArgs::cold().max_iter(20)).unwrap();
        assert_eq!(status, SolveStatus::Converged, "{what}: the solver is not usable afterwards");
    }
}

fn at_node(node: usize, quantity: NonFiniteQuantity) -> SolveStatus {
    SolveStatus::NonFinite { node, quantity }
}

#[test]
fn every_block_at_the_iterate_is_named() {
    for block in DataBlock::ALL {
        expect(block, When::Always, false, false, at_node(POISONED_NODE, NonFiniteQuantity::Model(block)));
    }
}

#[test]
fn values_at_the_initial_rollout_are_named() {
    for block in DataBlock::VALUES {
        expect(block, When::Always, false, true, at_node(POISONED_NODE, NonFiniteQuantity::Model(block)));
    }
}

#[test]
fn values_at_every_line_search_trial_are_named() {
    for block in DataBlock::VALUES {
        for feasible in [false, true] {
            let expected = at_node(POISONED_NODE, NonFiniteQuantity::Trial(block));
            expect(block, When::AwayFromZeroControls, false, feasible, expected);
        }
    }
}

#[test]
fn the_terminal_node_is_named() {
    for block in [DataBlock::Cost, DataBlock::Lx, DataBlock::Lxx] {
        expect(block, When::Always, true, false, at_node(T, NonFiniteQuantity::Model(block)));
    }
}

#[test]
fn the_kkt_reference_names_the_block_too() {
    let (pb, _) = problem(DataBlock::Fu, When::Always, false);
    let mut s = KktSolver::new(pb);
    let status = s.solve(SolveArgs::cold().max_iter(3)).unwrap();
    assert_eq!(status, at_node(POISONED_NODE, NonFiniteQuantity::Model(DataBlock::Fu)));
}

#[test]
fn a_guess_declared_feasible_must_be_a_rollout() {
    for kind in KINDS {
        let (mut pb, on) = problem(DataBlock::Cost, When::Always, false);
        on.store(false, Ordering::Relaxed);
        let us: Vec<DVector<f64>> = (0..T).map(|k| DVector::from_vec(vec![0.1 * k as f64, -0.2])).collect();
        let xs = pb.rollout_vec(&us).unwrap();
        let mut s = DdpSolver::new(kind, pb);
        // xs[0] ≠ x0
        let mut moved = xs.clone();
        moved[0][0] += 1e-3;
        let e = s.solve(SolveArgs::from_guess(&moved, &us).max_iter(10).feasible()).unwrap_err();
        assert!(e.to_string().contains("the gap x0 ⊖ xs[0] is 1.000e-3"), "{kind:?}: {e}");
        // a state in the middle that does not follow from the one before
        let mut broken = xs.clone();
        broken[5][1] += 0.5;
        let e = s.solve(SolveArgs::from_guess(&broken, &us).max_iter(10).feasible()).unwrap_err();
        assert!(e.to_string().contains("f(xs[4], us[4]) ⊖ xs[5] is 5.000e-1"), "{kind:?}: {e}");
        // the true rollout is accepted, and the same inconsistent guess is fine when not declared
        assert_eq!(s.solve(SolveArgs::from_guess(&xs, &us).max_iter(10).feasible()).unwrap(), SolveStatus::Converged);
        assert_eq!(s.solve(SolveArgs::from_guess(&broken, &us).max_iter(10)).unwrap(), SolveStatus::Converged);
    }
}

#[test]
fn the_box_qp_never_reports_convergence_on_nan() {
    let h = DMatrix::from_row_slice(2, 2, &[2.0, 0.0, 0.0, 2.0]);
    let mut qp = BoxQp::new(2);
    let mut x = [0.0, 0.0];
    let r = qp.solve(&h, &[f64::NAN, 0.0], &[-1.0, -1.0], &[1.0, 1.0], &mut x, 20, 1e-12);
    assert!(!matches!(r, Ok(BoxQpInfo { converged: true, .. })), "{r:?}");
}
