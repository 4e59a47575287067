//! Finite-difference checks of every centroidal OCP model at random points covering stance/swing
//! feet, active/inactive cone and shoulder penalties, both lever arms, both integrators, and the
//! parameter layouts of the footstep and Δt OCPs (step and time nodes included).

use nalgebra::Vector3;
use ocp_core::{check_action_model, check_terminal_model, ActionModel, CheckOptions, HoldNode};
use quadruped::centroidal::*;
use rand::{Rng, SeedableRng};
use std::sync::Arc;

fn rng(seed: u64) -> rand_chacha::ChaCha8Rng {
    rand_chacha::ChaCha8Rng::seed_from_u64(seed)
}

fn random_spec(r: &mut impl Rng, params: &CentroidalParams, terminal: bool) -> ForceNodeSpec {
    let mut x_ref = [0.0; 12];
    for v in x_ref.iter_mut() {
        *v = r.random_range(-0.3..0.3);
    }
    x_ref[2] = params.com_height;
    let mut contacts = [false; 4];
    for c in contacts.iter_mut() {
        *c = r.random_bool(0.6);
    }
    let far = r.random_bool(0.5);
    let spread = if far { 0.25 } else { 0.03 };
    let feet =
        params.shoulders.map(|[x, y]| [x + r.random_range(-spread..spread), y + r.random_range(-spread..spread)]);
    let heuristic = params.shoulders.map(|[x, y]| [x + r.random_range(-0.05..0.05), y + r.random_range(-0.05..0.05)]);
    ForceNodeSpec {
        contacts,
        x_ref,
        footholds: feet,
        heuristic_footholds: heuristic,
        dt: r.random_range(0.01..0.03),
        terminal,
    }
}

fn random_point(r: &mut impl Rng, spec: &ForceNodeSpec, layout: ParamLayout) -> (Vec<f64>, Vec<f64>) {
    let mut y: Vec<f64> = (0..12).map(|_| r.random_range(-0.3..0.3)).collect();
    y[2] += 0.2;
    if layout.feet {
        for f in spec.footholds {
            y.push(f[0] + r.random_range(-0.05..0.05));
            y.push(f[1] + r.random_range(-0.05..0.05));
        }
    }
    if layout.dt {
        y.push(r.random_range(0.01..0.04));
    }
    // forces around the weight share, large enough tangential parts to leave the cone sometimes
    let u: Vec<f64> =
        (0..12).map(|j| if j % 3 == 2 { r.random_range(-2.0..30.0) } else { r.random_range(-6.0..6.0) }).collect();
    (y, u)
}

#[test]
fn force_nodes_pass_the_derivative_checker_on_every_branch() {
    let params = CentroidalParams::default();
    let mut r = rng(7);
    let (mut cone_active, mut cone_inactive, mut sh_active, mut sh_inactive) = (0, 0, 0, 0);
    let layouts = [
        ParamLayout { feet: false, dt: false },
        ParamLayout { feet: true, dt: false },
        ParamLayout { feet: true, dt: true },
        ParamLayout { feet: false, dt: true },
    ];
    for case in 0..96 {
        // every combination of layout × lever arm × integrator × hinge form, 3 random points each
        let layout = layouts[case % 4];
        let lever = if (case / 4) % 2 == 0 { LeverArm::Reference } else { LeverArm::State };
        let scheme = if (case / 8) % 2 == 0 { Integration::Implicit } else { Integration::Explicit };
        let weights = ForceWeights {
            shoulder_form: if (case / 16) % 2 == 0 { ShoulderForm::Squared } else { ShoulderForm::Linear },
            friction: 10.0,
            ..ForceWeights::default()
        };
        let terminal = r.random_bool(0.15);
        let spec = random_spec(&mut r, &params, terminal);
        let model = ForceModel::new(&params, &weights, layout, lever, scheme, spec.clone());
        let (y, u) = random_point(&mut r, &spec, layout);
        // branch bookkeeping
        for i in 0..4 {
            if !spec.contacts[i] {
                continue;
            }
            let f = Vector3::new(u[3 * i], u[3 * i + 1], u[3 * i + 2]);
            if model.cone().violation(&f) > 0.0 {
                cone_active += 1
            } else {
                cone_inactive += 1
            }
            let c = StateLayout(layout).foothold(i).map_or(spec.footholds[i], |c| [y[c.start], y[c.start + 1]]);
            let sh = ShoulderPenalty { weight: 1.0, d_lim: weights.d_lim, form: weights.shoulder_form };
            let (v, _, _) =
                sh.eval(&Vector3::new(y[0], y[1], y[2]), &Vector3::new(y[3], y[4], y[5]), params.shoulders[i], c);
            if v > 0.0 {
                sh_active += 1
            } else {
                sh_inactive += 1
            }
        }
        let node = HoldNode::new(Arc::new(model));
        let opts = CheckOptions::default();
        check_action_model(&node, &y, &u, &opts).unwrap().assert_passed();
        check_terminal_model(&node, &y, &opts).unwrap().assert_passed();
    }
    assert!(cone_active > 10 && cone_inactive > 10, "cone branches {cone_active}/{cone_inactive}");
    assert!(sh_active > 10 && sh_inactive > 10, "shoulder branches {sh_active}/{sh_inactive}");
}

fn step_cost(r: &mut impl Rng, layout: ParamLayout, landing: Vec<usize>, speed: bool) -> StepCost {
    let params = CentroidalParams::default();
    let speed = if speed {
        landing
            .iter()
            .enumerate()
            .map(|(l, _)| FootSpeedPenalty {
                weight: 5.0,
                v_lim: r.random_range(0.3..1.5),
                nodes: 8.0,
                v0: if l == 0 { [r.random_range(-1.0..1.0), r.random_range(-1.0..1.0)] } else { [0.0; 2] },
                a0: if l == 0 { [r.random_range(-5.0..5.0), r.random_range(-5.0..5.0)] } else { [0.0; 2] },
                origin: (l == 0).then(|| [r.random_range(-0.3..0.3), r.random_range(-0.3..0.3)]),
            })
            .collect()
    } else {
        vec![]
    };
    StepCost {
        state_weights: ForceWeights::default().state,
        x_ref: [0.1; 12],
        heuristic_weights: [0.3, 0.4],
        heuristic_footholds: params.shoulders,
        step_weights: [0.8, 0.6],
        landing,
        speed,
        layout,
    }
}

#[test]
fn step_and_time_nodes_pass_the_derivative_checker() {
    let mut r = rng(11);
    let mut speed_active = 0;
    for case in 0..40 {
        let dt_layout = case % 2 == 0;
        let layout = ParamLayout { feet: true, dt: dt_layout };
        let landing = match case % 4 {
            0 => vec![0, 3],
            1 => vec![1, 2],
            2 => vec![2],
            _ => vec![0, 1, 2, 3],
        };
        let cost = step_cost(&mut r, layout, landing.clone(), dt_layout);
        let probe = cost.clone();
        let node = step_node(cost).unwrap();
        assert_eq!(node.nu(), 2 * landing.len());
        let np = layout.np();
        let mut y: Vec<f64> = (0..12 + np).map(|_| r.random_range(-0.3..0.3)).collect();
        let sl = StateLayout(layout);
        if let Some(dti) = sl.dt() {
            y[dti] = r.random_range(0.01..0.05);
        }
        let u: Vec<f64> = (0..node.nu()).map(|_| r.random_range(-0.3..0.3)).collect();
        for (l, pen) in probe.speed.iter().enumerate() {
            let i = landing[l];
            let (dti, c) = (sl.dt().expect("a speed penalty needs Δt"), sl.foothold(i).expect("footholds"));
            if pen.eval(y[dti], [y[c.start], y[c.start + 1]], [u[2 * l], u[2 * l + 1]]).0 > 0.0 {
                speed_active += 1;
            }
        }
        check_action_model(&node, &y, &u, &CheckOptions::default()).unwrap().assert_passed();
        if dt_layout {
            let t = time_node(
                layout,
                TimeCost { state_weights: [0.5; 12], x_ref: [0.0; 12], dt_weight: 3.0, dt_ref: 0.02 },
                0.01,
                0.05,
            )
            .unwrap();
            check_action_model(&t, &y, &[r.random_range(0.01..0.05)], &CheckOptions::default())
                .unwrap()
                .assert_passed();
        }
    }
    assert!(speed_active > 3, "speed penalty active {speed_active} times");
}

#[test]
fn linear_model_is_affine_and_matches_paper_eq_6() {
    // B of eq. 6c: Δt²/m, Δt²·I⁻¹[r − p*]×, Δt/m, Δt·I⁻¹[r − p*]× for stance feet, A of eq. 6b.
    let params = CentroidalParams::default();
    let mut r = rng(3);
    let spec = random_spec(&mut r, &params, false);
    let spec = ForceNodeSpec { contacts: [true, false, true, true], ..spec };
    let model = ForceModel::new(
        &params,
        &ForceWeights::default(),
        ParamLayout::default(),
        LeverArm::Reference,
        Integration::Implicit,
        spec.clone(),
    );
    let node = HoldNode::new(Arc::new(model));
    let mut d = node.create_data();
    let (y, u) = random_point(&mut r, &spec, ParamLayout::default());
    node.calc(&mut d, &y, &u);
    node.calc_diff(&mut d, &y, &u);
    let dt = spec.dt;
    let iw = params.inverse_inertia_at_yaw(spec.x_ref[5]);
    for i in 0..4 {
        let lever =
            Vector3::new(spec.footholds[i][0] - spec.x_ref[0], spec.footholds[i][1] - spec.x_ref[1], -spec.x_ref[2]);
        let ang = iw * skew(&lever);
        for a in 0..3 {
            let s = if spec.contacts[i] { 1.0 } else { 0.0 };
            assert!((d.fu[(6 + a, 3 * i + a)] - s * dt / params.mass).abs() < 1e-15);
            assert!((d.fu[(a, 3 * i + a)] - s * dt * dt / params.mass).abs() < 1e-15);
            for b in 0..3 {
                assert!((d.fu[(9 + a, 3 * i + b)] - s * dt * ang[(a, b)]).abs() < 1e-12);
                assert!((d.fu[(3 + a, 3 * i + b)] - s * dt * dt * ang[(a, b)]).abs() < 1e-12);
            }
        }
    }
    for k in 0..6 {
        assert_eq!(d.fx[(k, k + 6)], dt);
    }
    // affine: the Jacobians do not depend on the point
    let (y2, u2) = random_point(&mut r, &spec, ParamLayout::default());
    let mut d2 = node.create_data();
    node.calc(&mut d2, &y2, &u2);
    node.calc_diff(&mut d2, &y2, &u2);
    assert_eq!(d.fx, d2.fx);
    assert_eq!(d.fu, d2.fu);
}

#[test]
fn quintic_coefficients_match_the_facts() {
    let half = quintic_velocity_coefficients(0.5);
    assert!((half[0] + 0.4375).abs() < 1e-15 && (half[1] + 0.03125).abs() < 1e-15 && (half[2] - 1.875).abs() < 1e-15);
    assert_eq!(quintic_velocity_coefficients(0.0), [1.0, 0.0, 0.0]);
    let one = quintic_velocity_coefficients(1.0);
    assert!(one.iter().all(|b| b.abs() < 1e-12));
}

#[test]
fn params_load_from_json_and_reject_bad_values() {
    let p = CentroidalParams::from_json(r#"{"mu": 0.7}"#).unwrap();
    assert_eq!(p.mu, 0.7);
    assert_eq!(p.mass, 2.50000279);
    let e = CentroidalParams::from_json(r#"{"mass": -1}"#).unwrap_err();
    assert_eq!(e.to_string(), "invalid centroidal parameter mass = -1: must be finite and positive");
    let e = CentroidalParams::from_json(r#"{"min_fz": 30}"#).unwrap_err();
    assert!(e.to_string().contains("max_fz = 25"), "{e}");
    assert!(CentroidalParams::from_json("{not json").is_err());
    let e = time_node(
        ParamLayout { feet: true, dt: false },
        TimeCost { state_weights: [0.0; 12], x_ref: [0.0; 12], dt_weight: 0.0, dt_ref: 0.0 },
        0.01,
        0.02,
    )
    .err()
    .unwrap();
    assert!(e.to_string().contains("needs Δt"));
    let e = time_node(
        ParamLayout { feet: true, dt: true },
        TimeCost { state_weights: [0.0; 12], x_ref: [0.0; 12], dt_weight: 0.0, dt_ref: 0.0 },
        0.03,
        0.02,
    )
    .err()
    .unwrap();
    assert!(e.to_string().contains("the lower bound u_lb[0] = 0.03 is above the upper bound u_ub[0] = 0.02"), "{e}");
}

#[test]
fn updating_a_force_node_in_place_equals_building_it_anew() {
    let params = CentroidalParams::default();
    let mut r = rng(5);
    let weights = ForceWeights::default();
    let layout = ParamLayout { feet: true, dt: false };
    let first = random_spec(&mut r, &params, false);
    let second = random_spec(&mut r, &params, false);
    let mut updated = ForceModel::new(&params, &weights, layout, LeverArm::State, Integration::Explicit, first);
    updated.update(second.clone());
    let fresh = ForceModel::new(&params, &weights, layout, LeverArm::State, Integration::Explicit, second.clone());
    assert_eq!(updated.spec(), second);
    let (a, b) = (HoldNode::new(Arc::new(updated)), HoldNode::new(Arc::new(fresh)));
    let (y, u) = random_point(&mut r, &second, layout);
    let (mut da, mut db) = (a.create_data(), b.create_data());
    for (m, d) in [(&a, &mut da), (&b, &mut db)] {
        m.calc(d, &y, &u);
        m.calc_diff(d, &y, &u);
    }
    assert_eq!(da.cost, db.cost);
    assert_eq!(da.xnext, db.xnext);
    assert_eq!(da.fx, db.fx);
    assert_eq!(da.l.lxx, db.l.lxx);
}
