//! Parametric augmentation: hold and update nodes are FD-correct and mix in one problem.
mod common;
use common::*;
use ocp_core::*;
use std::sync::Arc;

fn base() -> Arc<dyn StateManifold> {
    Arc::new(VectorState::new(2))
}

#[test]
fn hold_node_derivatives_pass_the_checker() {
    let hold = HoldNode::new(Arc::new(ParamToy::new()));
    assert_eq!((hold.state().nx(), hold.nu()), (4, 1));
    let mut r = rng(20);
    for _ in 0..20 {
        let (y, u) = (random_vec(&mut r, 4), random_vec(&mut r, 1));
        check_action_model(&hold, &y, &u, &CheckOptions::default()).unwrap().assert_passed();
        check_terminal_model(&hold, &y, &CheckOptions::default()).unwrap().assert_passed();
    }
}

#[test]
fn hold_node_keeps_parameters() {
    let hold = HoldNode::new(Arc::new(ParamToy::new()));
    let mut d = hold.create_data();
    hold.calc(&mut d, &[0.1, 0.2, 0.3, 0.4], &[0.5]);
    assert_eq!(&d.xnext.as_slice()[2..], &[0.3, 0.4]);
}

#[test]
fn additive_update_node_passes_the_checker() {
    let s = DMatrix::from_row_slice(2, 2, &[1.0, 0.5, 0.0, 2.0]);
    let node = ParameterUpdateNode::new(base(), 2, ParameterUpdate::Additive(s))
        .unwrap()
        .with_cost(Arc::new(UpdateCost { w: 3.0 }));
    let mut r = rng(21);
    for _ in 0..20 {
        let (y, u) = (random_vec(&mut r, 4), random_vec(&mut r, 2));
        check_action_model(&node, &y, &u, &CheckOptions::default()).unwrap().assert_passed();
    }
    let mut d = node.create_data();
    node.calc(&mut d, &[1.0, 2.0, 0.0, 0.0], &[1.0, 1.0]);
    assert_eq!(d.xnext.as_slice(), &[1.0, 2.0, 1.5, 2.0]);
}

#[test]
fn assign_update_node_passes_the_checker_and_assigns() {
    let node = ParameterUpdateNode::new(base(), 2, ParameterUpdate::Assign(vec![1]))
        .unwrap()
        .with_cost(Arc::new(UpdateCost { w: 1.0 }))
        .with_bounds(ControlBounds::new(DVector::from_element(1, 0.1), DVector::from_element(1, 0.5)).unwrap())
        .unwrap();
    let mut r = rng(22);
    for _ in 0..20 {
        let (y, u) = (random_vec(&mut r, 4), random_vec(&mut r, 1));
        check_action_model(&node, &y, &u, &CheckOptions::default()).unwrap().assert_passed();
    }
    let mut d = node.create_data();
    node.calc(&mut d, &[1.0, 2.0, 3.0, 4.0], &[0.25]);
    assert_eq!(d.xnext.as_slice(), &[1.0, 2.0, 3.0, 0.25]);
    assert!(node.control_bounds().unwrap().is_active());
}

#[test]
fn update_node_without_cost_is_free() {
    let node = ParameterUpdateNode::new(base(), 2, ParameterUpdate::Assign(vec![0, 1])).unwrap();
    check_action_model(&node, &[0.1, 0.2, 0.3, 0.4], &[1.0, 2.0], &CheckOptions::default()).unwrap().assert_passed();
}

#[test]
fn update_node_rejects_bad_definitions() {
    let e = ParameterUpdateNode::new(base(), 2, ParameterUpdate::Assign(vec![2])).err().unwrap();
    assert!(e.to_string().contains("assigned index 2 (control 0) is out of range for 2 parameters"), "{e}");
    let e = ParameterUpdateNode::new(base(), 2, ParameterUpdate::Assign(vec![1, 1])).err().unwrap();
    assert!(e.to_string().contains("parameter 1 is assigned twice"), "{e}");
    let e = ParameterUpdateNode::new(base(), 3, ParameterUpdate::Additive(DMatrix::zeros(2, 1))).err().unwrap();
    assert_eq!(e.to_string(), "rows of S of parameter update has size 2, expected 3");
    let node = ParameterUpdateNode::new(base(), 2, ParameterUpdate::Assign(vec![0])).unwrap();
    let e = node.with_bounds(ControlBounds::symmetric(2, 1.0).unwrap()).err().unwrap();
    assert_eq!(e.to_string(), "control bounds of parameter update has size 2, expected 1");
}

/// A plain model on the augmented space y = (x, p) ∈ ℝ⁴ with nu = 3.
struct PlainOnAugmented {
    state: Arc<dyn StateManifold>,
}
impl ActionModel for PlainOnAugmented {
    fn state(&self) -> &Arc<dyn StateManifold> {
        &self.state
    }
    fn nu(&self) -> usize {
        3
    }
    fn create_data(&self) -> ActionData {
        let mut d = ActionData::for_model(self);
        d.fx.fill_with_identity();
        d.fu.view_mut((0, 0), (3, 3)).fill_with_identity();
        d.l.luu.fill_with_identity();
        d
    }
    fn calc(&self, d: &mut ActionData, y: &[f64], u: &[f64]) {
        d.xnext.as_mut_slice().copy_from_slice(y);
        for i in 0..3 {
            d.xnext[i] += u[i];
        }
        d.cost = 0.5 * u.iter().map(|a| a * a).sum::<f64>();
    }
    fn calc_diff(&self, d: &mut ActionData, _y: &[f64], u: &[f64]) {
        d.l.lu.copy_from_slice(u);
    }
}

#[test]
fn problem_mixes_plain_hold_and_update_nodes_of_different_nu() {
    let aug: Arc<dyn StateManifold> = Arc::new(ProductState::augmented(base(), 2));
    let hold: Arc<dyn ActionModel> = Arc::new(HoldNode::new(Arc::new(ParamToy::new())));
    let step: Arc<dyn ActionModel> = Arc::new(
        ParameterUpdateNode::new(base(), 2, ParameterUpdate::Additive(DMatrix::identity(2, 2)))
            .unwrap()
            .with_cost(Arc::new(UpdateCost { w: 1.0 })),
    );
    let time: Arc<dyn ActionModel> =
        Arc::new(ParameterUpdateNode::new(base(), 2, ParameterUpdate::Assign(vec![0])).unwrap());
    let plain: Arc<dyn ActionModel> = Arc::new(PlainOnAugmented { state: aug });
    let running = vec![hold.clone(), hold.clone(), step, hold.clone(), time, plain, hold.clone()];
    let mut pb = ShootingProblem::new(DVector::from_vec(vec![0.1, 0.2, 0.3, 0.4]), running, hold).unwrap();
    let nus: Vec<usize> = (0..pb.horizon()).map(|k| pb.nu(k)).collect();
    assert_eq!(nus, vec![1, 1, 2, 1, 1, 3, 1]);
    let us: Vec<DVector<f64>> = nus.iter().map(|&n| DVector::from_element(n, 0.1)).collect();
    let xs = pb.rollout_vec(&us).unwrap();
    assert!(xs.iter().all(|x| x.len() == 4));
    // the step node moved both parameters by 0.1; the time node assigned p₀ = 0.1
    assert!((xs[3][2] - 0.4).abs() < 1e-15 && (xs[3][3] - 0.5).abs() < 1e-15);
    assert_eq!(xs[5][2], 0.1);
    let cost = pb.calc(&xs, &us).unwrap();
    pb.calc_diff(&xs, &us).unwrap();
    assert!(cost.is_finite());
    assert_eq!(pb.running_data(2).fu.shape(), (4, 2));
    assert_eq!(pb.running_data(5).fu.shape(), (4, 3));
}

#[test]
fn update_cost_changes_the_cost_in_place_and_stays_fd_correct() {
    let cost = Arc::new(UpdateCost { w: 1.0 });
    let mut node = ParameterUpdateNode::new(base(), 2, ParameterUpdate::Assign(vec![0])).unwrap().with_cost(cost);
    let (y, u) = ([0.1, 0.2, 0.3, 0.4], [0.5]);
    let mut d = node.create_data();
    node.calc(&mut d, &y, &u);
    let before = d.cost;
    node.update_cost(Location::Node(0), |c: &mut UpdateCost| c.w = 4.0).unwrap();
    node.calc(&mut d, &y, &u);
    assert!((d.cost - before - 0.5 * 3.0 * 0.25).abs() < 1e-15);
    check_action_model(&node, &y, &u, &CheckOptions::default()).unwrap().assert_passed();
}

#[test]
fn update_cost_refuses_a_shared_cost_a_cost_of_another_type_and_a_missing_cost() {
    let cost = Arc::new(UpdateCost { w: 1.0 });
    let update = || ParameterUpdateNode::new(base(), 2, ParameterUpdate::Assign(vec![0])).unwrap();
    let mut shared = update().with_cost(cost.clone());
    let e = shared.update_cost(Location::Node(3), |c: &mut UpdateCost| c.w = 2.0).unwrap_err();
    assert_eq!(e, OcpError::SharedModel { location: Location::Node(3) });
    assert!(e.to_string().contains("running node 3"), "{e}");
    drop(cost);
    let mut mine = shared;
    let e = mine.update_cost(Location::Node(1), |_: &mut ZeroCost| ()).unwrap_err();
    assert!(matches!(e, OcpError::ModelType { location: Location::Node(1), .. }), "{e}");
    mine.update_cost(Location::Node(1), |c: &mut UpdateCost| c.w = 2.0).unwrap();
    let e = update().update_cost(Location::Terminal, |c: &mut UpdateCost| c.w = 2.0).unwrap_err();
    assert!(matches!(e, OcpError::ModelType { location: Location::Terminal, .. }), "{e}");
}

#[test]
fn the_problem_updates_a_node_in_place_and_names_the_node_when_it_cannot() {
    let held = || -> Arc<dyn ActionModel> { Arc::new(HoldNode::new(Arc::new(ParamToy::new()))) };
    let kept = held();
    let running = vec![held(), kept.clone(), held()];
    let mut pb = ShootingProblem::new(DVector::from_vec(vec![0.1, 0.2, 0.3, 0.4]), running, held()).unwrap();
    // node 2 is the problem's own: updated in place, through the hold node to its parametric model
    let toy =
        pb.update_model(2, |h: &mut HoldNode| h.update_model(Location::Node(2), |m: &mut ParamToy| m.name().len()));
    assert!(matches!(toy, Ok(Ok(_))), "{toy:?}");
    pb.update_terminal(|_: &mut HoldNode| ()).unwrap();
    // node 1 is shared with `kept`
    let e = pb.update_model(1, |_: &mut HoldNode| ()).unwrap_err();
    assert_eq!(e, OcpError::SharedModel { location: Location::Node(1) });
    assert!(e.to_string().contains("running node 1"), "{e}");
    // another type, named with the node and the model's name
    let e = pb.update_model(0, |_: &mut ParameterUpdateNode| ()).unwrap_err();
    assert!(matches!(&e, OcpError::ModelType { location: Location::Node(0), .. }), "{e}");
    assert!(e.to_string().contains("running node 0") && e.to_string().contains("ParameterUpdateNode"), "{e}");
    let e = pb.update_model(2, |h: &mut HoldNode| h.update_model(Location::Node(2), |_: &mut NoParamToy| ()));
    assert!(matches!(e, Ok(Err(OcpError::ModelType { location: Location::Node(2), .. }))), "{e:?}");
    assert_eq!(
        pb.update_model(3, |_: &mut HoldNode| ()).unwrap_err(),
        OcpError::NodeOutOfRange { index: 3, horizon: 3 }
    );
    drop(kept);
    pb.update_model(1, |_: &mut HoldNode| ()).unwrap();
}

/// A cost of another type than [`UpdateCost`], for the type check.
struct ZeroCost;

impl ParametricCost for ZeroCost {
    fn calc(&self, d: &mut ParametricData, _x: &[f64], _p: &[f64], _u: &[f64]) {
        d.cost = 0.0;
    }
    fn calc_diff(&self, _d: &mut ParametricData, _x: &[f64], _p: &[f64], _u: &[f64]) {}
}

/// A parameter-free parametric model (np = 0) that sets the constant part of `∂f/∂x` once in
/// `create_data` and writes only the varying entries in `calc_diff` — the case where the hold node
/// exchanges its buffers with the model's instead of copying them.
struct NoParamToy {
    state: Arc<dyn StateManifold>,
}

impl ParametricActionModel for NoParamToy {
    fn state(&self) -> &Arc<dyn StateManifold> {
        &self.state
    }
    fn np(&self) -> usize {
        0
    }
    fn nu(&self) -> usize {
        1
    }
    fn name(&self) -> &str {
        "parameter-free toy"
    }
    fn create_data(&self) -> ParametricData {
        let mut d = ParametricData::with_shape(ParametricShape { nx: 2, ndx: 2, np: 0, nu: 1 });
        // x⁺₀ = x₀ + 0.1 x₁ (constant row), x⁺₁ = x₁ + 0.1 (u − x₀²)
        d.fx[(0, 0)] = 1.0;
        d.fx[(0, 1)] = 0.1;
        d.fx[(1, 1)] = 1.0;
        d.fu[(1, 0)] = 0.1;
        d
    }
    fn calc(&self, d: &mut ParametricData, x: &[f64], _p: &[f64], u: &[f64]) {
        d.xnext[0] = x[0] + 0.1 * x[1];
        d.xnext[1] = x[1] + 0.1 * (u[0] - x[0] * x[0]);
        d.cost = 0.5 * (x[0] * x[0] + 3.0 * x[1] * x[1] + u[0] * u[0]) + x[0] * u[0];
    }
    fn calc_diff(&self, d: &mut ParametricData, x: &[f64], _p: &[f64], u: &[f64]) {
        d.fx[(1, 0)] = -0.2 * x[0];
        d.l.lx[0] = x[0] + u[0];
        d.l.lx[1] = 3.0 * x[1];
        d.l.lu[0] = u[0] + x[0];
        d.l.lxx[(0, 0)] = 1.0;
        d.l.lxx[(1, 1)] = 3.0;
        d.l.lxu[(0, 0)] = 1.0;
        d.l.luu[(0, 0)] = 1.0;
    }
}

#[test]
fn a_parameter_free_hold_node_keeps_the_models_constant_blocks_across_calls() {
    let hold = HoldNode::new(Arc::new(NoParamToy { state: base() }));
    assert_eq!((hold.state().nx(), hold.nu()), (2, 1));
    let mut r = rng(23);
    let mut d = hold.create_data();
    for _ in 0..20 {
        let (y, u) = (random_vec(&mut r, 2), random_vec(&mut r, 1));
        check_action_model(&hold, &y, &u, &CheckOptions::default()).unwrap().assert_passed();
        // the same data, reused: constant entries survive the exchanges
        hold.calc(&mut d, &y, &u);
        hold.calc_diff(&mut d, &y, &u);
        assert_eq!((d.fx[(0, 0)], d.fx[(0, 1)], d.fx[(1, 1)], d.fu[(1, 0)]), (1.0, 0.1, 1.0, 0.1));
        assert_eq!(d.fx[(1, 0)], -0.2 * y[0]);
        assert_eq!(d.l.lu[0], u[0] + y[0]);
    }
}
