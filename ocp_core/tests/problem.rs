//! Shooting problem: calc, rollout, parallel determinism, MPC helpers, input validation.
mod common;
use common::*;
use ocp_core::*;
use std::sync::Arc;

fn model() -> Arc<dyn ActionModel> {
    Arc::new(Pendulumish::new())
}

fn problem(t: usize) -> ShootingProblem {
    let m = model();
    ShootingProblem::new(DVector::from_vec(vec![0.5, -0.3]), vec![m.clone(); t], m).unwrap()
}

fn random_traj(pb: &ShootingProblem, seed: u64) -> (Vec<DVector<f64>>, Vec<DVector<f64>>) {
    let mut r = rng(seed);
    let xs = (0..=pb.horizon()).map(|_| DVector::from_vec(random_vec(&mut r, 2))).collect();
    let us = (0..pb.horizon()).map(|k| DVector::from_vec(random_vec(&mut r, pb.nu(k)))).collect();
    (xs, us)
}

#[test]
fn parallel_calc_diff_is_bit_identical_to_sequential() {
    let mut seq = problem(40);
    let mut par = problem(40);
    par.set_threads(2).unwrap();
    let (xs, us) = random_traj(&seq, 5);
    let c1 = seq.calc(&xs, &us).unwrap();
    let c2 = par.calc(&xs, &us).unwrap();
    assert_eq!(c1.to_bits(), c2.to_bits());
    seq.calc_diff(&xs, &us).unwrap();
    par.calc_diff(&xs, &us).unwrap();
    for k in 0..seq.horizon() {
        let (a, b) = (seq.running_data(k), par.running_data(k));
        for (p, q) in [(&a.fx, &b.fx), (&a.fu, &b.fu), (&a.l.lxx, &b.l.lxx), (&a.l.lxu, &b.l.lxu), (&a.l.luu, &b.l.luu)]
        {
            assert!(p.iter().zip(q.iter()).all(|(x, y)| x.to_bits() == y.to_bits()));
        }
        for (p, q) in [(&a.l.lx, &b.l.lx), (&a.l.lu, &b.l.lu), (&a.xnext, &b.xnext)] {
            assert!(p.iter().zip(q.iter()).all(|(x, y)| x.to_bits() == y.to_bits()));
        }
        assert_eq!(a.cost.to_bits(), b.cost.to_bits());
    }
    assert_eq!(seq.terminal_data().l.lx, par.terminal_data().l.lx);
}

#[test]
fn rollout_follows_the_dynamics_and_cost_sums_nodes() {
    let mut pb = problem(5);
    let us = vec![DVector::from_vec(vec![0.2, -0.1]); 5];
    let xs = pb.rollout_vec(&us).unwrap();
    let m = Pendulumish::new();
    let mut d = m.create_data();
    let mut expected = 0.0;
    for k in 0..5 {
        m.calc(&mut d, xs[k].as_slice(), us[k].as_slice());
        assert_eq!(d.xnext, xs[k + 1]);
        expected += d.cost;
    }
    m.calc_terminal(&mut d, xs[5].as_slice());
    expected += d.cost;
    assert!((pb.calc(&xs, &us).unwrap() - expected).abs() < 1e-14);
}

#[test]
fn trial_evaluations_do_not_touch_current_data_until_accepted() {
    let mut pb = problem(3);
    let (xs, us) = random_traj(&pb, 6);
    let c = pb.calc(&xs, &us).unwrap();
    let trial_cost = pb.calc_trial(0, &[9.0, 9.0], &[0.0, 0.0]).cost;
    assert_eq!(pb.cost(), c);
    pb.calc_trial(1, xs[1].as_slice(), us[1].as_slice());
    pb.calc_trial(2, xs[2].as_slice(), us[2].as_slice());
    pb.calc_trial_terminal(xs[3].as_slice());
    pb.accept_trials();
    assert_eq!(pb.running_data(0).cost, trial_cost);
}

#[test]
fn circular_append_shifts_in_place() {
    let mut pb = problem(4);
    let other: Arc<dyn ActionModel> = Arc::new(Pendulumish { dt: 0.2, ..Pendulumish::new() });
    let first = pb.running_model(0).clone();
    let data_ptr = pb.running_data(0).fx.as_ptr();
    pb.circular_append(first.clone()).unwrap();
    // same model: the dropped node's buffers were reused at the end
    assert_eq!(pb.running_data(3).fx.as_ptr(), data_ptr);
    assert_eq!(pb.shifts(), 1);
    pb.circular_append(other.clone()).unwrap();
    assert!(Arc::ptr_eq(pb.running_model(3), &other));
    assert_eq!(pb.horizon(), 4);
    pb.replace_node(1, other.clone()).unwrap();
    pb.set_x0(&[1.0, 2.0]).unwrap();
    assert_eq!(pb.x0().as_slice(), &[1.0, 2.0]);
}

struct WrongState;
impl ActionModel for WrongState {
    fn state(&self) -> &Arc<dyn StateManifold> {
        static S: std::sync::OnceLock<Arc<dyn StateManifold>> = std::sync::OnceLock::new();
        S.get_or_init(|| Arc::new(VectorState::new(3)))
    }
    fn nu(&self) -> usize {
        1
    }
    fn create_data(&self) -> ActionData {
        ActionData::for_model(self)
    }
    fn calc(&self, _: &mut ActionData, _: &[f64], _: &[f64]) {}
    fn calc_diff(&self, _: &mut ActionData, _: &[f64], _: &[f64]) {}
}

#[test]
fn bad_input_returns_typed_errors_with_clear_messages() {
    let m = model();
    let x0 = DVector::from_vec(vec![0.0, 0.0]);
    let e = ShootingProblem::new(x0.clone(), vec![], m.clone()).err().unwrap();
    assert_eq!(e, OcpError::EmptyHorizon);
    assert!(e.to_string().contains("empty horizon"));

    let e = ShootingProblem::new(DVector::from_vec(vec![0.0, f64::NAN]), vec![m.clone()], m.clone()).err().unwrap();
    assert_eq!(e.to_string(), "the initial state x0 is not finite (entry 1 = NaN)");

    let e = ShootingProblem::new(DVector::zeros(3), vec![m.clone()], m.clone()).err().unwrap();
    assert_eq!(e.to_string(), "the initial state x0 has size 3, expected 2");

    let e =
        ShootingProblem::new(x0.clone(), vec![m.clone(), Arc::new(WrongState), m.clone()], m.clone()).err().unwrap();
    assert_eq!(e.to_string(), "state nx at running node 1 has size 3, expected 2");

    let e = ControlBounds::new(DVector::from_vec(vec![0.0, 2.0]), DVector::from_vec(vec![1.0, 1.0])).unwrap_err();
    assert_eq!(e.to_string(), "the control bounds: the lower bound u_lb[1] = 2 is above the upper bound u_ub[1] = 1");

    let mut bad = Pendulumish::new();
    bad.bounds = Some(ControlBounds::symmetric(3, 1.0).unwrap());
    let e = ShootingProblem::new(x0.clone(), vec![m.clone(), Arc::new(bad)], m.clone()).err().unwrap();
    assert_eq!(e.to_string(), "control bounds at running node 1 has size 3, expected 2");

    let mut pb = problem(3);
    let us = vec![DVector::zeros(2), DVector::zeros(1), DVector::zeros(2)];
    let e = pb.rollout_vec(&us).unwrap_err();
    assert_eq!(e.to_string(), "u at running node 1 has size 1, expected 2");
    let e = pb.calc(&[DVector::zeros(2)], &pb.zero_controls()).unwrap_err();
    assert!(e.to_string().contains("the trajectory xs holds 1 states, expected 4"));
    let e = pb.set_x0(&[f64::INFINITY, 0.0]).unwrap_err();
    assert!(e.to_string().contains("not finite"));
    assert_eq!(pb.replace_node(7, m.clone()).unwrap_err(), OcpError::NodeOutOfRange { index: 7, horizon: 3 });
    assert!(pb.set_threads(0).is_err());
    let e = pb.circular_append(Arc::new(WrongState)).unwrap_err();
    assert_eq!(e.to_string(), "state nx at running node 2 has size 3, expected 2");
    assert_eq!(pb.horizon(), 3);
}

#[test]
fn nodes_can_be_inserted_and_removed_without_touching_others() {
    let mut pb = problem(3);
    let other: Arc<dyn ActionModel> = Arc::new(Pendulumish { dt: 0.2, ..Pendulumish::new() });
    let front = pb.remove_node(0).unwrap();
    assert_eq!(pb.horizon(), 2);
    pb.insert_node(2, Node::new(other.clone())).unwrap();
    pb.insert_node(3, front).unwrap();
    assert_eq!(pb.horizon(), 4);
    assert!(Arc::ptr_eq(pb.running_model(2), &other));
    pb.remove_node(3).unwrap();
    assert_eq!(pb.horizon(), 3);
    let xs = pb.rollout_vec(&pb.zero_controls()).unwrap();
    assert_eq!(xs.len(), 4);
    // errors
    assert_eq!(pb.remove_node(9).err().unwrap(), OcpError::NodeOutOfRange { index: 9, horizon: 3 });
    let e = pb.insert_node(3, Node::new(Arc::new(WrongState))).unwrap_err();
    assert_eq!(e.to_string(), "state nx at running node 3 has size 3, expected 2");
    pb.insert_node(1, Node::new(other.clone())).unwrap();
    assert!(Arc::ptr_eq(pb.running_model(1), &other));
    assert_eq!(pb.horizon(), 4);
    pb.remove_node(1).unwrap();
    assert_eq!(pb.horizon(), 3);
    assert_eq!(
        pb.insert_node(5, Node::new(other.clone())).err().unwrap(),
        OcpError::NodeOutOfRange { index: 5, horizon: 3 }
    );
    let mut one = problem(1);
    assert_eq!(one.remove_node(0).err().unwrap(), OcpError::EmptyHorizon);
}
