//! The multibody action models and residuals (`ocp_models::multibody_ocp`) on a four-legged
//! floating tree: every residual's Jacobians through its model, the integrated models (free,
//! contact, terminal) and the impulse model with the public checker at 20 random points each,
//! both branches of every barrier visited, Crocoddyl's terminal and quasi-static conventions, no
//! allocation after set-up, and bad input refused by name.

use nalgebra::{DVector, Vector3};
use ocp_core::alloc_count::{allocations_in, CountingAllocator};
use ocp_core::{check_action_model, check_terminal_model, ActionModel, CheckOptions, StateManifold};
use ocp_models::multibody::{
    integrate, neutral, ContactKind, ContactSet, Model, MultibodyState, ReferenceFrame, RigidContact, Se3,
};
use ocp_models::multibody_ocp::{
    Actuation, ComPositionResidual, ContactForceResidual, ContactForwardDynamics, FramePlacementResidual,
    FrameTranslationResidual, FrameVelocityResidual, FreeForwardDynamics, FrictionCone, FrictionConeResidual,
    ImpulseDynamics, MultibodyCosts,
};
use ocp_models::{
    Activation, ControlResidual, DifferentialActionModel, QuadraticActivation, QuadraticBarrierActivation, Rk4,
    SemiImplicitEuler, StateResidual, WeightedQuadraticActivation,
};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::sync::Arc;

#[path = "support/legged_tree.rs"]
mod legged_tree;
use legged_tree::quadruped_tree;

#[global_allocator]
static ALLOC: CountingAllocator = CountingAllocator;

const POINTS: usize = 20;

fn setup() -> (Arc<Model>, Arc<MultibodyState>) {
    let model = Arc::new(quadruped_tree());
    let state = Arc::new(MultibodyState::new(model.clone()));
    (model, state)
}

fn foot(model: &Model, i: usize) -> usize {
    model.frame_id(&format!("foot{i}")).unwrap()
}

/// Point contacts on `feet`, world-aligned, Crocoddyl's quadruped gains `(0, 50)` unless given.
fn contacts(model: &Model, feet: &[usize], gains: (f64, f64), damping: f64) -> ContactSet {
    let list = feet
        .iter()
        .map(|&f| RigidContact {
            name: format!("c{f}"),
            frame: foot(model, f),
            kind: ContactKind::Point,
            reference: ReferenceFrame::LocalWorldAligned,
            gains,
            target: Se3::from_translation(Vector3::new(0.1 * f as f64, 0.0, -0.3)),
        })
        .collect();
    let mut set = ContactSet::new(model, list).unwrap();
    set.damping = damping;
    set
}

fn random(rng: &mut ChaCha8Rng, n: usize, scale: f64) -> DVector<f64> {
    DVector::from_fn(n, |_, _| scale * rng.random_range(-1.0..1.0))
}

/// `x = (q0 ⊕ dq, v)` with moderate joint angles and velocities.
fn random_x(rng: &mut ChaCha8Rng, model: &Model) -> DVector<f64> {
    let q0 = neutral(model);
    let dq = random(rng, model.nv, 0.5);
    let mut x = DVector::zeros(model.nq + model.nv);
    integrate(model, &q0, dq.as_slice(), 1.0, &mut x.as_mut_slice()[..model.nq]).unwrap();
    x.rows_mut(model.nq, model.nv).copy_from(&random(rng, model.nv, 0.5));
    x
}

fn quad(n: usize) -> Arc<dyn Activation> {
    Arc::new(QuadraticActivation::new(n))
}

/// Every residual kind, references drawn at random; force residuals when `contacts` is given.
fn all_costs(state: &Arc<MultibodyState>, nu: usize, contacts: Option<&ContactSet>, seed: u64) -> MultibodyCosts {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let model = state.model().clone();
    let s: Arc<dyn StateManifold> = state.clone();
    let xref = random_x(&mut rng, &model);
    let w = DVector::from_fn(2 * model.nv, |_, _| rng.random_range(0.1..2.0));
    let mut c = MultibodyCosts::new(s.clone(), nu);
    c.add(
        "state",
        Arc::new(StateResidual::new(s.clone(), xref, nu).unwrap()),
        Arc::new(WeightedQuadraticActivation::new(w).unwrap()),
        10.0,
    )
    .unwrap();
    if nu > 0 {
        c.add("control", Arc::new(ControlResidual::new(s.clone(), random(&mut rng, nu, 1.0)).unwrap()), quad(nu), 0.1)
            .unwrap();
    }
    c.add("com", Arc::new(ComPositionResidual::new(state, Vector3::new(0.0, 0.1, 0.2), nu).unwrap()), quad(3), 100.0)
        .unwrap();
    let p = Vector3::new(0.3, -0.1, -0.2);
    c.add(
        "translation",
        Arc::new(FrameTranslationResidual::new(state, foot(&model, 3), p, nu).unwrap()),
        quad(3),
        50.0,
    )
    .unwrap();
    let m = Se3::new(nalgebra::Rotation3::from_euler_angles(0.4, -0.3, 0.8).into_inner(), p);
    c.add("placement", Arc::new(FramePlacementResidual::new(state, foot(&model, 2), m, nu).unwrap()), quad(6), 5.0)
        .unwrap();
    let tw = ocp_models::multibody::Motion::new(Vector3::new(0.1, 0.2, 0.0), Vector3::new(0.0, 0.1, -0.3));
    for (name, axes) in
        [("velocity world", ReferenceFrame::LocalWorldAligned), ("velocity local", ReferenceFrame::Local)]
    {
        let r = FrameVelocityResidual::new(state, foot(&model, 1), tw, axes, nu).unwrap();
        c.add(name, Arc::new(r), quad(6), 2.0).unwrap();
    }
    // Two joint rows bounded to ±0.35 rad about the neutral point and one velocity row to ±0.4,
    // the others free: the random points fall inside at some points, outside at others.
    let (res, _) = ocp_models::multibody_ocp::joint_limits(state, nu).unwrap();
    let n = 2 * model.nv;
    let lb = DVector::from_fn(n, |i, _| match i {
        6 | 7 => -0.35,
        i if i == model.nv + 6 => -0.4,
        _ => f64::NEG_INFINITY,
    });
    c.add("limits", Arc::new(res), Arc::new(QuadraticBarrierActivation::new(lb.clone(), -lb).unwrap()), 1e3).unwrap();
    if let Some(set) = contacts {
        for contact in set.contacts() {
            let cone = FrictionCone::new(nalgebra::Matrix3::identity(), 0.7, 4, false, 0.0, f64::INFINITY).unwrap();
            let act = Arc::new(QuadraticBarrierActivation::new(cone.lb.clone(), cone.ub.clone()).unwrap());
            let r = FrictionConeResidual::new(state, set, &contact.name, cone, nu).unwrap();
            c.add(&format!("cone {}", contact.name), Arc::new(r), act, 10.0).unwrap();
        }
        let first = &set.contacts()[0].name;
        let r = ContactForceResidual::new(state, set, first, DVector::from_vec(vec![0.0, 0.0, 5.0]), nu).unwrap();
        c.add("force", Arc::new(r), quad(3), 0.01).unwrap();
    }
    c
}

fn gauss_newton() -> CheckOptions {
    CheckOptions { check_hessians: false, ..CheckOptions::default() }
}

fn contact_model(feet: &[usize], seed: u64) -> (Arc<MultibodyState>, ContactForwardDynamics) {
    let (model, state) = setup();
    let set = contacts(&model, feet, (0.0, 50.0), 0.0);
    let nu = Actuation::FloatingBase.nu(&model);
    let costs = all_costs(&state, nu, Some(&set), seed);
    (state.clone(), ContactForwardDynamics::new(state, Actuation::FloatingBase, set, costs).unwrap())
}

#[test]
fn every_residual_passes_the_checker_through_its_model() {
    let (model, state) = setup();
    let nu = Actuation::FloatingBase.nu(&model);
    let free =
        FreeForwardDynamics::new(state.clone(), Actuation::FloatingBase, all_costs(&state, nu, None, 1)).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    for _ in 0..POINTS {
        let (x, u) = (random_x(&mut rng, &model), random(&mut rng, nu, 1.0));
        for (name, _, _) in free.costs().items() {
            free.check_residual(name, x.as_slice(), u.as_slice(), &CheckOptions::default()).unwrap().assert_passed();
        }
    }
    for feet in [&[0, 3][..], &[0, 1, 2, 3]] {
        let (_, m) = contact_model(feet, 2);
        for _ in 0..POINTS {
            let (x, u) = (random_x(&mut rng, &model), random(&mut rng, nu, 1.0));
            for (name, _, _) in m.costs().items() {
                m.check_residual(name, x.as_slice(), u.as_slice(), &CheckOptions::default()).unwrap().assert_passed();
            }
        }
    }
}

#[test]
fn integrated_free_and_contact_models_pass_the_checker() {
    let (model, state) = setup();
    let nu = Actuation::FloatingBase.nu(&model);
    let free =
        FreeForwardDynamics::new(state.clone(), Actuation::FloatingBase, all_costs(&state, nu, None, 3)).unwrap();
    let models: Vec<Box<dyn ActionModel>> = vec![
        Box::new(SemiImplicitEuler::new(Arc::new(free), 0.01).unwrap()),
        Box::new(SemiImplicitEuler::new(Arc::new(contact_model(&[1, 2], 4).1), 0.01).unwrap()),
        Box::new(SemiImplicitEuler::new(Arc::new(contact_model(&[0, 1, 2, 3], 5).1), 0.02).unwrap()),
    ];
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    for m in &models {
        for _ in 0..POINTS {
            let (x, u) = (random_x(&mut rng, &model), random(&mut rng, nu, 1.0));
            check_action_model(m.as_ref(), x.as_slice(), u.as_slice(), &gauss_newton()).unwrap().assert_passed();
            check_terminal_model(m.as_ref(), x.as_slice(), &gauss_newton()).unwrap().assert_passed();
        }
    }
}

/// A fully actuated model, so that every control column of `Fu` is exercised.
#[test]
fn fully_actuated_free_dynamics_pass_the_checker() {
    let (model, state) = setup();
    let nu = model.nv;
    let free = FreeForwardDynamics::new(state.clone(), Actuation::Full, all_costs(&state, nu, None, 6)).unwrap();
    let m = SemiImplicitEuler::new(Arc::new(free), 0.05).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(12);
    for _ in 0..POINTS {
        let (x, u) = (random_x(&mut rng, &model), random(&mut rng, nu, 2.0));
        check_action_model(&m, x.as_slice(), u.as_slice(), &gauss_newton()).unwrap().assert_passed();
    }
}

#[test]
fn impulse_model_passes_the_checker() {
    let (model, state) = setup();
    let mut rng = ChaCha8Rng::seed_from_u64(13);
    for (feet, restitution) in [(&[0, 3][..], 0.0), (&[0, 1, 2, 3], 0.3)] {
        let set = contacts(&model, feet, (0.0, 0.0), 1e-12);
        let costs = all_costs(&state, 0, Some(&set), 8);
        let m = ImpulseDynamics::new(state.clone(), set, restitution, costs).unwrap();
        for _ in 0..POINTS {
            let x = random_x(&mut rng, &model);
            check_action_model(&m, x.as_slice(), &[], &gauss_newton()).unwrap().assert_passed();
            for (name, _, _) in m_costs(&m) {
                m.check_residual(&name, x.as_slice(), &[], &CheckOptions::default()).unwrap().assert_passed();
            }
        }
    }
}

fn m_costs(m: &ImpulseDynamics) -> Vec<(String, f64, bool)> {
    m.costs().items().map(|(n, w, a)| (n.to_string(), w, a)).collect()
}

/// Across the random points the barriers (friction cones, joint limits) are seen both inside and
/// outside their bounds, so both branches of their derivatives were checked above.
#[test]
fn the_checked_points_visit_both_sides_of_every_barrier() {
    let (model, _) = setup();
    let (_, m) = contact_model(&[0, 1, 2, 3], 5);
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let nu = m.nu();
    let (mut inside, mut outside) = (std::collections::BTreeSet::new(), std::collections::BTreeSet::new());
    let mut d = m.create_data();
    for _ in 0..POINTS {
        let (x, u) = (random_x(&mut rng, &model), random(&mut rng, nu, 1.0));
        m.calc(&mut d, x.as_slice(), u.as_slice());
        for (name, v) in m.cost_terms(&d).filter(|(n, _)| *n == "limits" || n.starts_with("cone")) {
            if v == 0.0 {
                inside.insert(name.to_string());
            } else {
                outside.insert(name.to_string());
            }
        }
    }
    for name in ["limits", "cone c0", "cone c1", "cone c2", "cone c3"] {
        assert!(inside.contains(name) && outside.contains(name), "{name}: inside {inside:?}, outside {outside:?}");
    }
}

#[test]
fn terminal_evaluation_reads_zero_forces_and_no_control() {
    let (model, state) = setup();
    let (_, m) = contact_model(&[0, 1, 2, 3], 9);
    let cone_only = {
        let set = m.contacts().clone();
        let cone = FrictionCone::new(nalgebra::Matrix3::identity(), 0.7, 4, false, 1.0, f64::INFINITY).unwrap();
        let act = Arc::new(QuadraticBarrierActivation::new(cone.lb.clone(), cone.ub.clone()).unwrap());
        let nu = Actuation::FloatingBase.nu(&model);
        let s: Arc<dyn StateManifold> = state.clone();
        let costs = MultibodyCosts::new(s, nu)
            .with("cone", Arc::new(FrictionConeResidual::new(&state, &set, "c0", cone, nu).unwrap()), act, 1.0)
            .unwrap();
        ContactForwardDynamics::new(state.clone(), Actuation::FloatingBase, set, costs).unwrap()
    };
    let x = random_x(&mut ChaCha8Rng::seed_from_u64(3), &model);
    let mut d = cone_only.create_data();
    cone_only.calc_terminal(&mut d, x.as_slice());
    // Zero force: only the unilateral row (f_z ≥ 1) is violated, by 1: a = ½.
    assert_eq!(d.cost, 0.5);
    // The control regularisation reads u = 0 (its reference is random, so it is not zero), and
    // the force residual reads λ = 0: r = −λ_ref.
    let mut dm = m.create_data();
    m.calc_terminal(&mut dm, x.as_slice());
    let force = m.cost_terms(&dm).find(|(n, _)| *n == "force").unwrap().1;
    assert_eq!(force, 0.5 * 25.0);
}

#[test]
fn euler_on_the_manifold_steps_q_by_the_exponential() {
    let (model, state) = setup();
    let nu = Actuation::FloatingBase.nu(&model);
    let free = Arc::new(
        FreeForwardDynamics::new(state.clone(), Actuation::FloatingBase, all_costs(&state, nu, None, 1)).unwrap(),
    );
    let euler = SemiImplicitEuler::new(free.clone(), 0.01).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let (x, u) = (random_x(&mut rng, &model), random(&mut rng, nu, 1.0));
    let mut d = euler.create_data();
    euler.calc(&mut d, x.as_slice(), u.as_slice());
    let mut dd = free.create_data();
    free.calc(&mut dd, x.as_slice(), u.as_slice());
    let (nq, nv) = (model.nq, model.nv);
    let v_next: Vec<f64> = (0..nv).map(|i| x[nq + i] + 0.01 * dd.a[i]).collect();
    let mut q_next = vec![0.0; nq];
    integrate(&model, &x.as_slice()[..nq], &v_next, 0.01, &mut q_next).unwrap();
    for i in 0..nq {
        assert!((d.xnext[i] - q_next[i]).abs() < 1e-15, "q⁺[{i}]");
    }
    for i in 0..nv {
        assert_eq!(d.xnext[nq + i], v_next[i], "v⁺[{i}]");
    }
    assert!(Rk4::new(free, 0.01).err().unwrap().to_string().contains("Euclidean states only"));
}

#[test]
fn quasi_static_controls_hold_the_robot_still() {
    let (model, _) = setup();
    let (_, m) = contact_model(&[0, 1, 2, 3], 1);
    let mut x = DVector::zeros(model.nq + model.nv);
    x.as_mut_slice()[..model.nq].copy_from_slice(&neutral(&model));
    let u = m.quasi_static(x.as_slice()).unwrap();
    let mut d = m.create_data();
    m.calc(&mut d, x.as_slice(), u.as_slice());
    assert!(d.a.amax() < 1e-9, "v̇ = {}", d.a);
}

#[test]
fn evaluations_allocate_nothing_after_set_up() {
    let (model, state) = setup();
    let (_, m) = contact_model(&[0, 1, 2, 3], 1);
    let m = SemiImplicitEuler::new(Arc::new(m), 0.01).unwrap();
    let set = contacts(&model, &[0, 3], (0.0, 0.0), 1e-12);
    let imp = ImpulseDynamics::new(state.clone(), set.clone(), 0.0, all_costs(&state, 0, Some(&set), 2)).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(2);
    let (x, u) = (random_x(&mut rng, &model), random(&mut rng, m.nu(), 1.0));
    let (mut d, mut di) = (m.create_data(), imp.create_data());
    let n = allocations_in(|| {
        m.calc(&mut d, x.as_slice(), u.as_slice());
        m.calc_diff(&mut d, x.as_slice(), u.as_slice());
        m.calc_terminal(&mut d, x.as_slice());
        m.calc_diff_terminal(&mut d, x.as_slice());
        imp.calc(&mut di, x.as_slice(), &[]);
        imp.calc_diff(&mut di, x.as_slice(), &[]);
    });
    assert_eq!(n, 0);
}

#[test]
fn bad_input_is_refused_by_name() {
    let (model, state) = setup();
    let set = contacts(&model, &[0, 3], (0.0, 50.0), 0.0);
    let nu = Actuation::FloatingBase.nu(&model);
    let cone = FrictionCone::new(nalgebra::Matrix3::identity(), 0.7, 4, false, 0.0, f64::INFINITY).unwrap();
    let e = FrictionConeResidual::new(&state, &set, "c1", cone, nu).unwrap_err().to_string();
    assert!(e.contains("no contact named 'c1'") && e.contains("c0"), "{e}");
    let e = ContactForceResidual::new(&state, &set, "c3", DVector::zeros(6), nu).unwrap_err().to_string();
    assert!(e.contains("6 entries") && e.contains("3 rows"), "{e}");
    let e = FramePlacementResidual::new(&state, 999, Se3::identity(), nu).unwrap_err().to_string();
    assert!(e.contains("frame index 999"), "{e}");
    let e = FrictionCone::new(nalgebra::Matrix3::identity(), -0.1, 4, false, 0.0, 1.0).unwrap_err().to_string();
    assert!(e.contains("friction coefficient"), "{e}");
    let e = FrictionCone::new(nalgebra::Matrix3::identity(), 0.5, 3, false, 0.0, 1.0).unwrap_err().to_string();
    assert!(e.contains("even"), "{e}");
    let wrong_nu = all_costs(&state, nu + 1, None, 1);
    let e = FreeForwardDynamics::new(state.clone(), Actuation::FloatingBase, wrong_nu).err().unwrap().to_string();
    assert!(e.contains("cost nu"), "{e}");
    let costs = all_costs(&state, nu, None, 1);
    let e = ImpulseDynamics::new(state.clone(), set.clone(), 0.0, costs).err().unwrap().to_string();
    assert!(e.contains("cost nu"), "{e}");
    let e = ImpulseDynamics::new(state.clone(), set, 1.5, all_costs(&state, 0, None, 1)).err().unwrap().to_string();
    assert!(e.contains("restitution"), "{e}");
    let s: Arc<dyn StateManifold> = state.clone();
    let mut c = MultibodyCosts::new(s.clone(), nu);
    c.add("u", Arc::new(ControlResidual::new(s.clone(), DVector::zeros(nu)).unwrap()), quad(nu), 1.0).unwrap();
    let e = c.add("u", Arc::new(ControlResidual::new(s, DVector::zeros(nu)).unwrap()), quad(nu), 1.0).unwrap_err();
    assert!(e.to_string().contains("already has a cost named 'u'"), "{e}");
}
