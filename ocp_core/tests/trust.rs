//! What the checker and the problem report is true: invalid checker options are errors, a
//! non-finite entry fails its block and is named, parametric blocks are reported under their own
//! names, and a data of the wrong size is a typed error (not a panic later in a solve).
mod common;
use common::*;
use ocp_core::doc_support::{ExampleModel, ExampleParametricModel};
use ocp_core::*;
use std::sync::Arc;

#[test]
fn options_that_cannot_check_anything_are_errors() {
    let m = Pendulumish::new();
    let o = CheckOptions::default();
    for bad in [
        CheckOptions { step: 0.0, ..o.clone() },
        CheckOptions { step: -1e-6, ..o.clone() },
        CheckOptions { step: f64::NAN, ..o.clone() },
        CheckOptions { step: f64::INFINITY, ..o.clone() },
        CheckOptions { safety: f64::INFINITY, ..o.clone() },
        CheckOptions { safety: f64::NAN, ..o.clone() },
        CheckOptions { safety: 0.0, ..o.clone() },
    ] {
        let e = check_action_model(&m, &[0.3, 0.2], &[0.1, -0.4], &bad).unwrap_err();
        assert!(e.to_string().contains("CheckOptions::"), "{e}");
        assert!(check_terminal_model(&m, &[0.3, 0.2], &bad).is_err());
    }
    let e = check_action_model(&m, &[0.3, 0.2], &[0.1, -0.4], &CheckOptions { step: 0.0, ..o }).unwrap_err();
    assert_eq!(
        e.to_string(),
        "invalid argument: CheckOptions::step must be finite and in (0, 0.1] (default ε^(1/3) ≈ 6.1e-6), got 0"
    );
}

/// [`Pendulumish`] with one analytic entry, or the value `xnext[1]`, replaced by `value`.
struct Poisoned {
    inner: Pendulumish,
    value: f64,
    in_calc: bool,
}

impl ActionModel for Poisoned {
    fn state(&self) -> &Arc<dyn StateManifold> {
        self.inner.state()
    }
    fn nu(&self) -> usize {
        2
    }
    fn create_data(&self) -> ActionData {
        ActionData::for_model(self)
    }
    fn calc(&self, d: &mut ActionData, x: &[f64], u: &[f64]) {
        self.inner.calc(d, x, u);
        if self.in_calc {
            d.xnext[1] = self.value;
        }
    }
    fn calc_diff(&self, d: &mut ActionData, x: &[f64], u: &[f64]) {
        self.inner.calc_diff(d, x, u);
        if !self.in_calc {
            d.l.lxu[(1, 0)] = self.value;
        }
    }
}

#[test]
fn a_non_finite_entry_fails_its_block_and_is_named() {
    for value in [f64::NAN, f64::INFINITY] {
        let m = Poisoned { inner: Pendulumish::new(), value, in_calc: false };
        let rep = check_action_model(&m, &[0.3, 0.2], &[0.1, -0.4], &CheckOptions::default()).unwrap();
        let b = rep.block("Lxu").unwrap();
        assert!(!b.passed() && !rep.passed());
        let e = b.non_finite.expect("the entry is named");
        assert_eq!(e.entry, (1, 0));
        assert!(e.analytic.is_nan() || e.analytic.is_infinite());
        assert!(rep.to_string().contains("FAILED: entry (1,0) is not finite"), "{rep}");
        // the numeric side: a NaN value of f makes the numeric Fx, Fu non-finite
        let m = Poisoned { inner: Pendulumish::new(), value, in_calc: true };
        let rep = check_action_model(&m, &[0.3, 0.2], &[0.1, -0.4], &CheckOptions::default()).unwrap();
        for name in ["Fx", "Fu"] {
            let b = rep.block(name).unwrap();
            assert!(!b.passed(), "{name}: {rep}");
            assert!(b.non_finite.is_some(), "{name}");
        }
    }
}

#[test]
fn parametric_nodes_report_their_parameter_blocks_by_name() {
    let node = HoldNode::new(Arc::new(ExampleParametricModel::default()));
    assert_eq!(node.parameter_count(), 1);
    let mut r = rng(4);
    for _ in 0..20 {
        let (y, u) = (random_vec(&mut r, 3), random_vec(&mut r, 1));
        let rep = check_action_model(&node, &y, &u, &CheckOptions::default()).unwrap();
        rep.assert_passed();
        let names: Vec<&str> = rep.blocks.iter().map(|b| b.name.as_str()).collect();
        for name in ["Fx", "Fp", "Fu", "Lx", "Lp", "Lu", "Lxx", "Lxp", "Lpx", "Lpp", "Lxu", "Lpu", "Luu"] {
            assert!(names.contains(&name), "{name} missing from {names:?}");
        }
        assert_eq!(rep.block("Fp").unwrap().shape, (3, 1));
        assert_eq!(rep.block("Lpu").unwrap().shape, (1, 1));
        check_terminal_model(&node, &y, &CheckOptions::default()).unwrap().assert_passed();
    }
    // an update node: the parameter blocks of its cost-free dynamics
    let update = ParameterUpdateNode::new(Arc::new(VectorState::new(2)), 2, ParameterUpdate::Assign(vec![1])).unwrap();
    let rep = check_action_model(&update, &[0.1, 0.2, 0.3, 0.4], &[0.5], &CheckOptions::default()).unwrap();
    rep.assert_passed();
    assert_eq!(rep.block("Fp").unwrap().shape, (4, 2));
    // plain models keep the plain names
    let rep = check_action_model(&ExampleModel::default(), &[0.3, -0.2], &[0.5], &CheckOptions::default()).unwrap();
    assert!(rep.block("Fp").is_none() && rep.block("Fx").unwrap().shape == (2, 2));
}

/// [`ExampleParametricModel`] with `Lpu` off by 1 %.
struct WrongLpu(ExampleParametricModel);

impl ParametricActionModel for WrongLpu {
    fn state(&self) -> &Arc<dyn StateManifold> {
        self.0.state()
    }
    fn np(&self) -> usize {
        1
    }
    fn nu(&self) -> usize {
        1
    }
    fn create_data(&self) -> ParametricData {
        ParametricData::for_model(self)
    }
    fn calc(&self, d: &mut ParametricData, x: &[f64], p: &[f64], u: &[f64]) {
        self.0.calc(d, x, p, u);
    }
    fn calc_diff(&self, d: &mut ParametricData, x: &[f64], p: &[f64], u: &[f64]) {
        self.0.calc_diff(d, x, p, u);
        d.lpu[(0, 0)] *= 1.01;
    }
}

#[test]
fn a_wrong_parameter_block_is_named() {
    let node = HoldNode::new(Arc::new(WrongLpu(ExampleParametricModel::default())));
    let rep = check_action_model(&node, &[0.3, -0.2, 0.7], &[0.5], &CheckOptions::default()).unwrap();
    let failed: Vec<&str> = rep.failures().map(|b| b.name.as_str()).collect();
    assert_eq!(failed, vec!["Lpu"], "{rep}");
}

/// A one-state model whose `create_data` is sized for another model (3 states, 2 controls).
struct WrongData {
    state: Arc<dyn StateManifold>,
}

impl ActionModel for WrongData {
    fn state(&self) -> &Arc<dyn StateManifold> {
        &self.state
    }
    fn nu(&self) -> usize {
        1
    }
    fn name(&self) -> &str {
        "mis-sized model"
    }
    fn create_data(&self) -> ActionData {
        ActionData::with_shape(DataShape { nx: 3, ndx: 3, nu: 2 })
    }
    fn calc(&self, d: &mut ActionData, x: &[f64], u: &[f64]) {
        d.xnext.as_mut_slice()[..1].copy_from_slice(&[x[0] + u[0]]);
    }
    fn calc_diff(&self, _: &mut ActionData, _: &[f64], _: &[f64]) {}
}

fn good() -> Arc<dyn ActionModel> {
    Arc::new(ocp_models_free_integrator())
}

/// `x⁺ = x + u` on ℝ with `ℓ = ½(x² + u²)`: a correct one-state model.
fn ocp_models_free_integrator() -> impl ActionModel {
    struct Good(Arc<dyn StateManifold>);
    impl ActionModel for Good {
        fn state(&self) -> &Arc<dyn StateManifold> {
            &self.0
        }
        fn nu(&self) -> usize {
            1
        }
        fn create_data(&self) -> ActionData {
            ActionData::for_model(self)
        }
        fn calc(&self, d: &mut ActionData, x: &[f64], u: &[f64]) {
            d.xnext[0] = x[0] + u[0];
            d.cost = 0.5 * (x[0] * x[0] + u[0] * u[0]);
        }
        fn calc_diff(&self, d: &mut ActionData, x: &[f64], u: &[f64]) {
            d.fx[(0, 0)] = 1.0;
            d.fu[(0, 0)] = 1.0;
            d.l.lx[0] = x[0];
            d.l.lu[0] = u[0];
            d.l.lxx[(0, 0)] = 1.0;
            d.l.luu[(0, 0)] = 1.0;
        }
    }
    Good(Arc::new(VectorState::new(1)))
}

#[test]
fn data_of_the_wrong_size_is_a_typed_error_wherever_a_node_enters() {
    let bad: Arc<dyn ActionModel> = Arc::new(WrongData { state: Arc::new(VectorState::new(1)) });
    let x0 = DVector::from_vec(vec![1.0]);
    let e = ShootingProblem::new(x0.clone(), vec![good(), bad.clone()], good()).err().unwrap();
    assert!(matches!(&e, OcpError::DataShape { location: Location::Node(1), block: DataBlock::Xnext, .. }), "{e:?}");
    assert_eq!(
        e.to_string(),
        "the data of model `mis-sized model` at running node 1 has xnext of shape 3×1, expected 1×1 \
         (create_data must size every buffer for the model's nx, ndx and nu)"
    );
    let e = ShootingProblem::new(x0.clone(), vec![good()], bad.clone()).err().unwrap();
    assert!(matches!(e, OcpError::DataShape { location: Location::Terminal, .. }), "{e:?}");
    let mut pb = ShootingProblem::new(x0, vec![good(), good(), good()], good()).unwrap();
    let is_shape = |e: OcpError| matches!(e, OcpError::DataShape { .. });
    assert!(is_shape(pb.replace_node(1, bad.clone()).unwrap_err()));
    assert!(is_shape(pb.replace_terminal(bad.clone()).unwrap_err()));
    assert!(is_shape(pb.circular_append(bad.clone()).unwrap_err()));
    assert!(is_shape(pb.insert_node(0, Node::new(bad.clone())).unwrap_err()));
    assert!(is_shape(pb.insert_node(3, Node::new(bad.clone())).unwrap_err()));
    // the problem is unchanged by the refused operations
    assert_eq!(pb.horizon(), 3);
    assert_eq!(pb.rollout_vec(&pb.zero_controls()).unwrap().len(), 4);
    // and the checker refuses the model instead of panicking in a matrix product
    let e = check_action_model(bad.as_ref(), &[0.5], &[0.1], &CheckOptions::default()).unwrap_err();
    assert!(is_shape(e));
}

/// A parametric model whose data has no room for its parameter.
struct WrongParametricData(ExampleParametricModel);

impl ParametricActionModel for WrongParametricData {
    fn state(&self) -> &Arc<dyn StateManifold> {
        self.0.state()
    }
    fn np(&self) -> usize {
        1
    }
    fn nu(&self) -> usize {
        1
    }
    fn name(&self) -> &str {
        "mis-sized parametric model"
    }
    fn create_data(&self) -> ParametricData {
        ParametricData::with_shape(ParametricShape { nx: 2, ndx: 2, np: 0, nu: 1 })
    }
    fn calc(&self, _: &mut ParametricData, _: &[f64], _: &[f64], _: &[f64]) {}
    fn calc_diff(&self, _: &mut ParametricData, _: &[f64], _: &[f64], _: &[f64]) {}
}

#[test]
fn parametric_data_of_the_wrong_size_names_the_parameter_block() {
    let node: Arc<dyn ActionModel> = Arc::new(HoldNode::new(Arc::new(WrongParametricData(Default::default()))));
    let e = ShootingProblem::new(DVector::zeros(3), vec![node.clone()], node).err().unwrap();
    assert!(matches!(e, OcpError::ParametricDataShape { block: "Fp", .. }), "{e:?}");
    assert!(e.to_string().contains("has Fp of shape 2×0, expected 2×1"), "{e}");
}

#[test]
fn rollout_of_a_non_finite_model_is_a_typed_error() {
    let m: Arc<dyn ActionModel> = Arc::new(Poisoned { inner: Pendulumish::new(), value: f64::NAN, in_calc: true });
    let ok: Arc<dyn ActionModel> = Arc::new(Pendulumish::new());
    let mut pb = ShootingProblem::new(DVector::zeros(2), vec![ok.clone(), ok.clone(), m, ok.clone()], ok).unwrap();
    let e = pb.rollout_vec(&pb.zero_controls()).unwrap_err();
    assert!(matches!(e, OcpError::NonFinite { what: "xnext", location: Location::Node(2), index: 1, .. }), "{e:?}");
    assert_eq!(e.to_string(), "xnext at running node 2 is not finite (entry 1 = NaN)");
}

#[test]
fn bounds_errors_read_naturally() {
    let e = ControlBounds::symmetric(1, -1.0).unwrap_err();
    assert_eq!(e.to_string(), "invalid argument: ControlBounds::symmetric needs a limit ≥ 0 (|u_i| ≤ limit), got -1");
    let e = ControlBounds::new(DVector::from_vec(vec![0.0, 2.0]), DVector::from_vec(vec![1.0, 1.0])).unwrap_err();
    assert_eq!(e.to_string(), "the control bounds: the lower bound u_lb[1] = 2 is above the upper bound u_ub[1] = 1");
}
