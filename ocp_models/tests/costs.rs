//! Activations, residuals, residual costs and cost sums, through a cost-only action model.

mod common;
#[path = "support/legged_tree.rs"]
mod legged_tree;

use common::*;
use nalgebra::{DMatrix, DVector};
use ocp_core::{check_action_model, CheckOptions, OcpError, StateManifold, VectorState};
use ocp_models::*;
use std::sync::Arc;

const NX: usize = 4;
const NU: usize = 3;

fn state() -> Arc<dyn StateManifold> {
    Arc::new(VectorState::new(NX))
}

/// An affine residual of size `nr` with random `C`, `D`, `e`.
fn linear(nr: usize, seed: u64) -> Arc<LinearResidual> {
    let mut r = rng(seed);
    Arc::new(
        LinearResidual::new(random_mat(&mut r, nr, NX), random_mat(&mut r, nr, NU), random_vec(&mut r, nr, 0.5))
            .unwrap(),
    )
}

fn cost_model(residual: Arc<dyn Residual>, activation: Arc<dyn Activation>) -> CostModel {
    CostModel { cost: Arc::new(ResidualCost::new(residual, activation).unwrap()) }
}

#[test]
fn quadratic_activation_on_every_residual() {
    let s = state();
    let xref = DVector::from_vec(vec![0.1, -0.2, 0.3, 0.4]);
    let residuals: Vec<Arc<dyn Residual>> = vec![
        Arc::new(StateResidual::new(s.clone(), xref, NU).unwrap()),
        Arc::new(ControlResidual::new(s.clone(), DVector::from_vec(vec![0.5, -1.0, 2.0])).unwrap()),
        linear(5, 1),
    ];
    for (k, res) in residuals.into_iter().enumerate() {
        let nr = res.nr();
        check_model(&cost_model(res, Arc::new(QuadraticActivation::new(nr))), 100 + k as u64);
    }
}

#[test]
fn weighted_quadratic_activation() {
    let w = DVector::from_vec(vec![1.0, 0.0, 3.5, 10.0, 0.2]);
    check_model(&cost_model(linear(5, 2), Arc::new(WeightedQuadraticActivation::new(w).unwrap())), 200);
}

#[test]
fn smooth_abs_activation_default_and_small_eps() {
    check_model(&cost_model(linear(5, 3), Arc::new(SmoothAbsActivation::new(5))), 300);
    let a = SmoothAbsActivation::with_eps(5, 1e-2).unwrap();
    check_model(&cost_model(linear(5, 4), Arc::new(a)), 301);
    assert!((SmoothAbsActivation::new(2).calc(&[0.0, 0.0]) - 2.0).abs() < 1e-15);
    assert!((SmoothAbsActivation::new(1).calc(&[3.0]) - 10f64.sqrt()).abs() < 1e-15);
}

#[test]
fn barrier_activation_covers_below_inside_and_above() {
    let lb = DVector::from_vec(vec![-0.4, -0.2, -0.5, f64::NEG_INFINITY, -0.3]);
    let ub = DVector::from_vec(vec![0.4, 0.1, 0.5, 0.3, f64::INFINITY]);
    let barrier = Arc::new(QuadraticBarrierActivation::new(lb.clone(), ub.clone()).unwrap());
    let res = linear(5, 5);
    let model = cost_model(res.clone(), barrier.clone());
    let mut r = rng(500);
    let mut data = res.create_data();
    let (mut below, mut inside, mut above) = (0, 0, 0);
    for _ in 0..3 * POINTS {
        let x = random_vec(&mut r, NX, 0.6);
        let u = random_vec(&mut r, NU, 0.6);
        check_action_model(&model, x.as_slice(), u.as_slice(), &CheckOptions::default()).unwrap().assert_passed();
        res.calc(&mut data, x.as_slice(), u.as_slice());
        for i in 0..5 {
            let ri = data.r[i];
            if ri < lb[i] {
                below += 1;
            } else if ri > ub[i] {
                above += 1;
            } else {
                inside += 1;
            }
        }
        // The value is the formula's.
        let expect: f64 = (0..5)
            .map(|i| 0.5 * (data.r[i] - ub[i]).max(0.0).powi(2) + 0.5 * (data.r[i] - lb[i]).min(0.0).powi(2))
            .sum();
        assert!((barrier.calc(data.r.as_slice()) - expect).abs() < 1e-14);
    }
    assert!(
        below >= 10 && inside >= 10 && above >= 10,
        "branch coverage: {below} below, {inside} inside, {above} above"
    );
    // Entirely inside: zero cost and zero derivatives.
    let (mut ar, mut arr) = (DVector::zeros(5), DMatrix::zeros(5, 5));
    barrier.calc_diff(&[0.0; 5], &mut ar, &mut arr);
    assert_eq!(barrier.calc(&[0.0; 5]), 0.0);
    assert!(ar.iter().chain(arr.iter()).all(|&a| a == 0.0));
}

#[test]
fn barrier_with_lb_above_ub_is_infeasible() {
    let err = QuadraticBarrierActivation::new(DVector::from_vec(vec![0.0, 2.0]), DVector::from_vec(vec![1.0, 1.0]))
        .unwrap_err();
    assert_eq!(
        err,
        OcpError::InfeasibleBounds {
            location: ocp_core::Location::Item("the quadratic barrier activation"),
            index: 1,
            lb: 2.0,
            ub: 1.0
        }
    );
    let msg = err.to_string();
    assert!(
        msg == "the quadratic barrier activation: the lower bound u_lb[1] = 2 is above the upper bound u_ub[1] = 1",
        "{msg}"
    );
    let err = QuadraticBarrierActivation::new(DVector::zeros(2), DVector::zeros(3)).unwrap_err();
    assert!(err.to_string().contains("ub of the quadratic barrier activation has size 3, expected 2"), "{err}");
    let err = QuadraticBarrierActivation::new(DVector::from_vec(vec![f64::NAN]), DVector::zeros(1)).unwrap_err();
    assert!(matches!(err, OcpError::NonFinite { .. }));
}

#[test]
fn activation_and_residual_input_validation() {
    assert!(WeightedQuadraticActivation::new(DVector::from_vec(vec![1.0, -1.0]))
        .unwrap_err()
        .to_string()
        .contains("negative"));
    assert!(matches!(
        WeightedQuadraticActivation::new(DVector::from_vec(vec![f64::NAN])),
        Err(OcpError::NonFinite { .. })
    ));
    assert!(SmoothAbsActivation::with_eps(2, 0.0).unwrap_err().to_string().contains("ε of the smooth-abs activation"));
    let err = StateResidual::new(state(), DVector::zeros(3), NU).unwrap_err();
    assert!(err.to_string().contains("x_ref of the state residual has size 3, expected 4"), "{err}");
    let err = LinearResidual::new(DMatrix::zeros(2, 4), DMatrix::zeros(3, 1), DVector::zeros(2)).unwrap_err();
    assert!(err.to_string().contains("rows of D of the linear residual has size 3, expected 2"), "{err}");
    let err = ResidualCost::new(linear(5, 1), Arc::new(QuadraticActivation::new(4))).err().unwrap();
    assert!(err.to_string().contains("activation nr of the residual cost has size 4, expected 5"), "{err}");
}

fn sum_of_everything() -> CostSum {
    let s = state();
    let barrier =
        QuadraticBarrierActivation::new(DVector::from_element(3, -0.3), DVector::from_element(3, 0.2)).unwrap();
    CostSum::new(s.clone(), NU)
        .with(
            "state",
            Arc::new(
                ResidualCost::new(Arc::new(StateResidual::zero(s.clone(), NU)), Arc::new(QuadraticActivation::new(NX)))
                    .unwrap(),
            ),
            2.0,
        )
        .unwrap()
        .with(
            "control",
            Arc::new(ResidualCost::new(Arc::new(ControlResidual::zero(s.clone(), NU)), Arc::new(barrier)).unwrap()),
            0.5,
        )
        .unwrap()
        .with(
            "l1",
            Arc::new(
                ResidualCost::new(linear(2, 7), Arc::new(SmoothAbsActivation::with_eps(2, 0.1).unwrap())).unwrap(),
            ),
            3.0,
        )
        .unwrap()
}

#[test]
fn cost_sum_passes_the_checker_with_items_on_and_off() {
    let mut sum = sum_of_everything();
    check_model(&CostModel { cost: Arc::new(sum_of_everything()) }, 600);
    sum.set_active("state", false).unwrap();
    sum.set_weight("l1", -1.5).unwrap();
    check_model(&CostModel { cost: Arc::new(sum) }, 601);
}

#[test]
fn cost_sum_value_is_the_weighted_sum_of_active_items() {
    let s = state();
    let quad = |_: f64| {
        Arc::new(
            ResidualCost::new(Arc::new(StateResidual::zero(s.clone(), NU)), Arc::new(QuadraticActivation::new(NX)))
                .unwrap(),
        ) as Arc<dyn Cost>
    };
    let mut sum = CostSum::new(s.clone(), NU);
    sum.add("a", quad(1.0), 2.0).unwrap();
    sum.add("b", quad(1.0), 3.0).unwrap();
    let x = [1.0, 2.0, 0.0, 0.0];
    let mut d = sum.create_data();
    assert!((sum.calc(&mut d, &x, &[0.0; NU]) - 5.0 * 2.5).abs() < 1e-14);
    sum.set_active("b", false).unwrap();
    assert!((sum.calc(&mut d, &x, &[0.0; NU]) - 2.0 * 2.5).abs() < 1e-14);
    let names: Vec<_> = sum.items().map(|(n, w, a)| (n.to_string(), w, a)).collect();
    assert_eq!(names, vec![("a".to_string(), 2.0, true), ("b".to_string(), 3.0, false)]);
    // Errors.
    let err = sum.add("a", quad(1.0), 1.0).unwrap_err();
    assert!(err.to_string().contains("already has a cost named 'a'"), "{err}");
    assert!(sum.set_active("nope", true).unwrap_err().to_string().contains("no cost named 'nope'"));
    assert!(matches!(sum.add("c", quad(1.0), f64::NAN), Err(OcpError::NonFinite { .. })));
    let other = Arc::new(
        ResidualCost::new(Arc::new(StateResidual::zero(s.clone(), 1)), Arc::new(QuadraticActivation::new(NX))).unwrap(),
    );
    let err = sum.add("c", other, 1.0).unwrap_err();
    assert!(err.to_string().contains("cost nu of the cost sum has size 1, expected 3"), "{err}");
    assert_eq!(sum.len(), 2);
}

#[test]
fn cost_sums_nest() {
    let inner = sum_of_everything();
    let outer = CostSum::new(state(), NU)
        .with("inner", Arc::new(inner), 0.7)
        .unwrap()
        .with("again", Arc::new(sum_of_everything()), 0.3)
        .unwrap();
    check_model(&CostModel { cost: Arc::new(outer) }, 700);
}

#[test]
fn state_residual_on_a_product_manifold() {
    let s: Arc<dyn StateManifold> = Arc::new(ocp_core::ProductState::augmented(Arc::new(VectorState::new(2)), 2));
    let res = StateResidual::new(s.clone(), DVector::from_vec(vec![0.3, 0.1, -0.2, 0.5]), 1).unwrap();
    let w = WeightedQuadraticActivation::new(DVector::from_vec(vec![1.0, 2.0, 3.0, 4.0])).unwrap();
    check_model(&CostModel { cost: Arc::new(ResidualCost::new(Arc::new(res), Arc::new(w)).unwrap()) }, 800);
}

#[test]
fn stage_costs_tracking_validates_sizes() {
    let err =
        StageCosts::tracking(state(), DVector::zeros(NX), DVector::zeros(3), DVector::zeros(NU), DVector::zeros(NX))
            .err()
            .unwrap();
    assert!(err.to_string().contains("state weights of the tracking costs has size 3, expected 4"), "{err}");
    let err = StageCosts::new(CostSum::new(state(), 2), CostSum::new(state(), 1)).err().unwrap();
    assert!(err.to_string().contains("terminal cost nu"), "{err}");
}

/// Every residual's declared Jacobian structure holds at random points (a wrong declaration
/// would make the residual cost skip a nonzero product), and the declarations are the useful
/// ones: identity `Rx` on a vector space only.
#[test]
fn declared_jacobian_blocks_hold_at_random_points() {
    use ocp_models::JacobianBlock::{General, Identity, IdentityBut, Zero};
    let s = state();
    let arm = Arc::new(ocp_models::multibody::MultibodyState::new(Arc::new(legged_tree::quadruped_tree())));
    let floating: Arc<dyn StateManifold> = arm.clone();
    let product: Arc<dyn StateManifold> = Arc::new(ocp_core::ProductState::augmented(Arc::new(VectorState::new(2)), 2));
    let cases: Vec<(Arc<dyn Residual>, [JacobianBlock; 2])> = vec![
        (
            Arc::new(StateResidual::new(s.clone(), DVector::from_vec(vec![0.1, -0.2, 0.3, 0.4]), NU).unwrap()),
            [Identity, Zero],
        ),
        (
            Arc::new(StateResidual::new(product, DVector::from_vec(vec![0.3, 0.1, -0.2, 0.5]), 1).unwrap()),
            [General, Zero],
        ),
        (Arc::new(ControlResidual::new(s.clone(), DVector::from_vec(vec![0.5, -1.0, 2.0])).unwrap()), [Zero, Identity]),
        (linear(5, 1), [General, General]),
        (
            Arc::new(StateResidual::new(floating.clone(), floating.random(&mut rng(3)), 2).unwrap()),
            [IdentityBut(6), Zero],
        ),
    ];
    let mut r = rng(11);
    for (k, (res, want)) in cases.into_iter().enumerate() {
        assert_eq!(res.jacobian_blocks(), want, "residual {k}");
        let mut d = res.create_data();
        for _ in 0..5 {
            let x = res.state().random(&mut r);
            let u = random_vec(&mut r, res.nu(), 2.0);
            res.calc(&mut d, x.as_slice(), u.as_slice());
            res.calc_diff(&mut d, x.as_slice(), u.as_slice());
            for (block, m) in want.iter().zip([&d.rx, &d.ru]) {
                match block {
                    Zero => assert_eq!(m.amax(), 0.0, "residual {k}: a zero block is not zero"),
                    Identity => assert_eq!(*m, DMatrix::identity(m.nrows(), m.ncols()), "residual {k}"),
                    IdentityBut(b) => {
                        let mut rest = m.clone();
                        rest.view_mut((0, 0), (*b, *b)).fill_with_identity();
                        assert_eq!(rest, DMatrix::identity(m.nrows(), m.ncols()), "residual {k}: outside the block");
                    }
                    General => {}
                }
            }
        }
    }
}

/// Every residual that declares `r = z − c` computes it, and only the state residual on a
/// vector space and the control residual declare it.
#[test]
fn shifted_identity_declarations_hold_at_random_points() {
    let s = state();
    let product: Arc<dyn StateManifold> = Arc::new(ocp_core::ProductState::augmented(Arc::new(VectorState::new(2)), 2));
    let cases: Vec<(Arc<dyn Residual>, Option<Variable>)> = vec![
        (
            Arc::new(StateResidual::new(s.clone(), DVector::from_vec(vec![0.1, -0.2, 0.3, 0.4]), NU).unwrap()),
            Some(Variable::State),
        ),
        (Arc::new(StateResidual::new(product, DVector::from_vec(vec![0.3, 0.1, -0.2, 0.5]), 1).unwrap()), None),
        (
            Arc::new(ControlResidual::new(s.clone(), DVector::from_vec(vec![0.5, -1.0, 2.0])).unwrap()),
            Some(Variable::Control),
        ),
        (linear(5, 1), None),
    ];
    let mut r = rng(12);
    for (k, (res, want)) in cases.into_iter().enumerate() {
        let declared = res.as_shifted_identity();
        assert_eq!(declared.map(|d| d.of), want, "residual {k}");
        let Some(d) = declared else { continue };
        let mut data = res.create_data();
        for _ in 0..5 {
            let x = res.state().random(&mut r);
            let u = random_vec(&mut r, res.nu(), 2.0);
            res.calc(&mut data, x.as_slice(), u.as_slice());
            let z = if d.of == Variable::State { x.as_slice() } else { u.as_slice() };
            let expected: Vec<f64> = z.iter().zip(d.offset).map(|(z, c)| z - c).collect();
            assert_eq!(data.r.as_slice(), &expected[..], "residual {k}");
        }
    }
}

/// A cost that hides its declaration, so that a cost sum evaluates it through its layers.
struct Layered(Arc<dyn Cost>);

impl Cost for Layered {
    fn state(&self) -> &Arc<dyn StateManifold> {
        self.0.state()
    }
    fn nu(&self) -> usize {
        self.0.nu()
    }
    fn create_data(&self) -> CostData {
        self.0.create_data()
    }
    fn calc(&self, data: &mut CostData, x: &[f64], u: &[f64]) -> f64 {
        self.0.calc(data, x, u)
    }
    fn calc_diff(&self, data: &mut CostData, x: &[f64], u: &[f64], w: f64, out: &mut ocp_core::CostDerivatives) {
        self.0.calc_diff(data, x, u, w, out)
    }
}

/// The diagonal quadratic items a cost sum evaluates itself (state and control residuals under
/// quadratic and weighted quadratic activations) give the numbers of their layers bit for bit,
/// mixed with items that take the layers (a linear residual, a barrier), with items switched off.
#[test]
fn diagonal_quadratic_items_equal_their_layers_bit_for_bit() {
    let s = state();
    let mut r = rng(13);
    let weighted = |n, r: &mut _| -> Arc<dyn Activation> {
        Arc::new(WeightedQuadraticActivation::new(random_vec(r, n, 1.0).abs()).unwrap())
    };
    let rc = |res: Arc<dyn Residual>, act: Arc<dyn Activation>| -> Arc<dyn Cost> {
        Arc::new(ResidualCost::new(res, act).unwrap())
    };
    let unit = |n| Arc::new(QuadraticActivation::new(n)) as Arc<dyn Activation>;
    let barrier = QuadraticBarrierActivation::new(DVector::from_element(NU, -0.3), DVector::from_element(NU, 0.2));
    let xref = random_vec(&mut r, NX, 1.0);
    let uref = random_vec(&mut r, NU, 1.0);
    let items: Vec<(&str, Arc<dyn Cost>, bool)> = vec![
        ("x", rc(Arc::new(StateResidual::new(s.clone(), xref, NU).unwrap()), weighted(NX, &mut r)), true),
        ("u", rc(Arc::new(ControlResidual::zero(s.clone(), NU)), unit(NU)), true),
        ("lin", rc(linear(3, 5), weighted(3, &mut r)), false),
        ("x2", rc(Arc::new(StateResidual::zero(s.clone(), NU)), unit(NX)), true),
        ("u2", rc(Arc::new(ControlResidual::new(s.clone(), uref).unwrap()), weighted(NU, &mut r)), true),
        ("off", rc(Arc::new(ControlResidual::zero(s.clone(), NU)), unit(NU)), true),
        ("barrier", rc(Arc::new(ControlResidual::zero(s.clone(), NU)), Arc::new(barrier.unwrap())), false),
    ];
    let (mut fused, mut layered) = (CostSum::new(s.clone(), NU), CostSum::new(s.clone(), NU));
    for (k, (name, cost, declares)) in items.into_iter().enumerate() {
        assert_eq!(cost.as_diagonal_quadratic().is_some(), declares, "item {name}");
        let w = 0.3 + k as f64 * 0.7;
        fused.add(name, cost.clone(), w).unwrap();
        layered.add(name, Arc::new(Layered(cost)), w).unwrap();
    }
    for sum in [&mut fused, &mut layered] {
        sum.set_active("off", false).unwrap();
    }
    let (mut df, mut dl) = (fused.create_data(), layered.create_data());
    let (mut of, mut ol) = (ocp_core::CostDerivatives::zeros(NX, NU), ocp_core::CostDerivatives::zeros(NX, NU));
    for _ in 0..5 {
        let x = random_vec(&mut r, NX, 2.0);
        let u = random_vec(&mut r, NU, 2.0);
        let (x, u) = (x.as_slice(), u.as_slice());
        assert_eq!(fused.calc(&mut df, x, u).to_bits(), layered.calc(&mut dl, x, u).to_bits());
        fused.calc_diff_set(&mut df, x, u, 0.7, &mut of);
        layered.calc_diff_set(&mut dl, x, u, 0.7, &mut ol);
        let bits = |m: &[f64]| m.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
        for (a, b) in [(&of.lx, &ol.lx), (&of.lu, &ol.lu)] {
            assert_eq!(bits(a.as_slice()), bits(b.as_slice()), "gradients");
        }
        for (a, b) in [(&of.lxx, &ol.lxx), (&of.lxu, &ol.lxu), (&of.luu, &ol.luu)] {
            assert_eq!(bits(a.as_slice()), bits(b.as_slice()), "Hessians");
        }
    }
}

/// `calc_diff_owned` keeps the constant Hessian of an all-diagonal-quadratic running sum in its
/// `out` and rewrites only the gradients: its blocks equal `calc_diff`'s on a fresh data bit for
/// bit, call after call, across a terminal call on the same data, a change of scale, a change
/// of weight and a switched item, and with an item that takes the layers (never held).
#[test]
fn owned_calc_diff_equals_calc_diff_bit_for_bit() {
    let s = state();
    let mut r = rng(14);
    let mut costs = StageCosts::tracking(
        s.clone(),
        random_vec(&mut r, NX, 1.0),
        random_vec(&mut r, NX, 1.0).abs(),
        random_vec(&mut r, NU, 1.0).abs(),
        random_vec(&mut r, NX, 1.0).abs(),
    )
    .unwrap();
    let bits = |o: &ocp_core::CostDerivatives| -> Vec<u64> {
        [&o.lx, &o.lu]
            .iter()
            .flat_map(|v| v.iter())
            .chain([&o.lxx, &o.lxu, &o.luu].iter().flat_map(|m| m.iter()))
            .map(|v| v.to_bits())
            .collect()
    };
    let mut owned = costs.create_data();
    let mut out = ocp_core::CostDerivatives::zeros(NX, NU);
    let mut check =
        |costs: &StageCosts, owned: &mut StageCostsData, out: &mut ocp_core::CostDerivatives, scale: f64, k: usize| {
            let x = random_vec(&mut r, NX, 2.0);
            let u = random_vec(&mut r, NU, 2.0);
            let (x, u) = (x.as_slice(), u.as_slice());
            costs.calc(owned, x, u);
            costs.calc_diff_owned(owned, x, u, scale, out);
            let (mut fresh, mut want) = (costs.create_data(), ocp_core::CostDerivatives::zeros(NX, NU));
            costs.calc(&mut fresh, x, u);
            costs.calc_diff(&mut fresh, x, u, scale, &mut want);
            assert_eq!(bits(out), bits(&want), "call {k}");
        };
    for k in 0..3 {
        check(&costs, &mut owned, &mut out, 1.0, k);
    }
    costs.calc_diff_terminal(&mut owned, &[0.1; NX], &mut out);
    check(&costs, &mut owned, &mut out, 1.0, 10);
    check(&costs, &mut owned, &mut out, 0.5, 11);
    check(&costs, &mut owned, &mut out, 0.5, 12);
    costs.running_mut().set_weight("state", 3.0).unwrap();
    check(&costs, &mut owned, &mut out, 0.5, 20);
    costs.running_mut().set_active("control", false).unwrap();
    check(&costs, &mut owned, &mut out, 0.5, 30);
    check(&costs, &mut owned, &mut out, 0.5, 31);
    let barrier = QuadraticBarrierActivation::new(DVector::from_element(NU, -0.3), DVector::from_element(NU, 0.2));
    let layered = ResidualCost::new(Arc::new(ControlResidual::zero(s.clone(), NU)), Arc::new(barrier.unwrap()));
    costs.running_mut().add("barrier", Arc::new(layered.unwrap()), 2.0).unwrap();
    let mut owned = costs.create_data();
    for k in 40..43 {
        check(&costs, &mut owned, &mut out, 0.5, k);
    }
}
