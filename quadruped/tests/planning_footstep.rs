//! Footstep heuristic: hand-computed footholds, clipping, yaw-rate transform and validation.

use nalgebra::Vector3;
use quadruped::planning::{
    yaw_rate_displacement, Foot, FootstepError, FootstepInput, FootstepParams, FootstepPlanner, Gait, StanceTime,
};

const SHOULDERS: [[f64; 2]; 4] = [[0.19, 0.15005], [0.19, -0.15005], [-0.19, 0.15005], [-0.19, -0.15005]];

fn input(v: [f64; 3], v_ref: [f64; 3], wz: f64) -> FootstepInput {
    FootstepInput {
        feet: [
            Vector3::new(0.20, 0.14, 0.001),
            Vector3::new(0.18, -0.16, 0.002),
            Vector3::new(-0.21, 0.15, 0.003),
            Vector3::new(-0.17, -0.13, 0.004),
        ],
        velocity: Vector3::from(v),
        velocity_ref: Vector3::from(v_ref),
        angular_velocity_ref: Vector3::new(0.0, 0.0, wz),
        com_height: 0.2,
    }
}

fn planner() -> FootstepPlanner {
    FootstepPlanner::new(FootstepParams::default()).unwrap()
}

fn assert_vec(a: Vector3<f64>, b: [f64; 3], tol: f64) {
    assert!((a - Vector3::from(b)).norm() < tol, "{a:?} vs {b:?}");
}

#[test]
fn zero_velocity_footholds_are_the_shoulders() {
    let gait = Gait::walking_trot(0.32, 0.02).unwrap();
    let inp = input([0.0; 3], [0.0; 3], 0.0);
    let plan = planner().plan(&gait, &inp).unwrap();
    assert_eq!(plan.len(), 4);
    // Phase 0 (all feet in stance): current positions.
    for f in 0..4 {
        assert_eq!(plan.get(0).unwrap().footholds[f], Some(inp.feet[f]));
    }
    // Phase 1 (FL + HR): they keep their positions, FR and HL swing.
    let p1 = plan.get(1).unwrap();
    assert_eq!(p1.foothold(Foot::FL), Some(inp.feet[0]));
    assert_eq!(p1.foothold(Foot::HR), Some(inp.feet[3]));
    assert_eq!(p1.foothold(Foot::FR), None);
    assert_eq!(p1.foothold(Foot::HL), None);
    // Phase 2 (all, node 8): FR and HL land on their shoulders at z = 0.
    let p2 = plan.get(2).unwrap();
    assert_eq!(p2.touchdown, [false, true, true, false]);
    assert_eq!(p2.start_node, 8);
    assert_vec(p2.foothold(Foot::FR).unwrap(), [0.19, -0.15005, 0.0], 1e-15);
    assert_vec(p2.foothold(Foot::HL).unwrap(), [-0.19, 0.15005, 0.0], 1e-15);
    assert_eq!(p2.foothold(Foot::FL), Some(inp.feet[0]));
    // Phase 3 (FR + HL): the new footholds are kept; FL, HR swing.
    let p3 = plan.get(3).unwrap();
    assert_eq!(p3.foothold(Foot::FR), p2.foothold(Foot::FR));
    assert_eq!(p3.foothold(Foot::FL), None);
    assert_eq!(plan.next_touchdown(Foot::FL), None);
    // One node more: FL and HR land at node 16 on their shoulders.
    let mut longer = quadruped::planning::FootholdPlan::new();
    planner().plan_into(&gait, 17, &inp, &mut longer).unwrap();
    assert_eq!(longer.len(), 5);
    assert_vec(longer.next_touchdown(Foot::FL).unwrap(), [0.19, 0.15005, 0.0], 1e-15);
    assert_vec(longer.foothold_at_node(16, Foot::HR).unwrap(), [-0.19, -0.15005, 0.0], 1e-15);
    assert_eq!(longer.foothold_at_node(17, Foot::HR), None);
}

#[test]
fn forward_velocity_moves_footholds_by_half_stance_time() {
    let gait = Gait::walking_trot(0.32, 0.02).unwrap();
    // v = v_ref: no feedback. T_stance = T/2 = 0.16 s, so (T_stance/2)·v = 0.08 · 0.2 = 0.016;
    // plus the displacement of the base until the touchdown at t = 0.16 s: 0.2 · 0.16 = 0.032.
    let plan = planner().plan(&gait, &input([0.2, 0.0, 0.0], [0.2, 0.0, 0.0], 0.0)).unwrap();
    let fr = plan.next_touchdown(Foot::FR).unwrap();
    assert_vec(fr, [0.19 + 0.016 + 0.032, -0.15005, 0.0], 1e-14);
    // With v_ref = 0.1 the feedback adds k_fb·(v − v_ref) = 0.03 · 0.1 = 0.003.
    let plan = planner().plan(&gait, &input([0.2, 0.0, 0.0], [0.1, 0.0, 0.0], 0.0)).unwrap();
    assert_vec(plan.next_touchdown(Foot::HL).unwrap(), [-0.19 + 0.016 + 0.003 + 0.032, 0.15005, 0.0], 1e-14);
    // The original's T = 0.64 gait: T_stance = 0.32 s, offset 0.16·v.
    let slow = Gait::walking_trot(0.64, 0.02).unwrap();
    let footholds = planner().nominal_footholds(&slow, &input([0.3, -0.1, 0.0], [0.3, -0.1, 0.0], 0.0)).unwrap();
    for f in 0..4 {
        assert_vec(footholds[f], [SHOULDERS[f][0] + 0.048, SHOULDERS[f][1] - 0.016, 0.0], 1e-15);
    }
}

#[test]
fn stance_time_rules() {
    let gait = Gait::walking_trot(0.32, 0.02).unwrap();
    let inp = input([0.2, 0.0, 0.0], [0.2, 0.0, 0.0], 0.0);
    let from_gait = FootstepParams { stance_time: StanceTime::FromGait, ..Default::default() };
    // Stance of each foot in the walking trot: 1 + 7 + 1 nodes = 0.18 s → offset 0.09 · 0.2.
    let t = FootstepPlanner::new(from_gait).unwrap().nominal_footholds(&gait, &inp).unwrap();
    assert_vec(t[1], [0.19 + 0.018, -0.15005, 0.0], 1e-15);
    let fixed = FootstepParams { stance_time: StanceTime::Fixed(0.32), ..Default::default() };
    let t = FootstepPlanner::new(fixed).unwrap().nominal_footholds(&gait, &inp).unwrap();
    assert_vec(t[1], [0.19 + 0.032, -0.15005, 0.0], 1e-15);
}

#[test]
fn offset_is_clipped_before_adding_the_shoulder() {
    let gait = Gait::walking_trot(0.32, 0.02).unwrap();
    // Raw offsets 0.08·3 = 0.24 and 0.08·(−2) = −0.16 are clipped to ±0.12 around the shoulder.
    let t = planner().nominal_footholds(&gait, &input([3.0, -2.0, 0.0], [3.0, -2.0, 0.0], 0.0)).unwrap();
    for f in 0..4 {
        assert_vec(t[f], [SHOULDERS[f][0] + 0.12, SHOULDERS[f][1] - 0.12, 0.0], 1e-15);
    }
    // Just below the clip nothing changes: 0.08 · 1.4 = 0.112.
    let t = planner().nominal_footholds(&gait, &input([1.4, 0.0, 0.0], [1.4, 0.0, 0.0], 0.0)).unwrap();
    assert_vec(t[2], [-0.19 + 0.112, 0.15005, 0.0], 1e-15);
}

#[test]
fn centrifugal_term() {
    let gait = Gait::walking_trot(0.32, 0.02).unwrap();
    let (vx, vy, wz, h) = (0.3, 0.1, 1.2, 0.2);
    let t = planner().nominal_footholds(&gait, &input([vx, vy, 0.0], [vx, vy, 0.0], wz)).unwrap();
    // v × ω = (vy·ωz, −vx·ωz, 0).
    let c = 0.5 * (h / 9.81_f64).sqrt();
    let expected = [0.19 + 0.08 * vx + c * vy * wz, -0.15005 + 0.08 * vy - c * vx * wz, 0.0];
    assert_vec(t[1], expected, 1e-15);
}

#[test]
fn turning_footholds_are_rotated_and_displaced() {
    let gait = Gait::walking_trot(0.32, 0.02).unwrap();
    let (vx, vy, wz) = (0.3, 0.1, 1.0);
    let inp = input([vx, vy, 0.0], [vx, vy, 0.0], wz);
    let p = planner().nominal_footholds(&gait, &inp).unwrap()[1];
    let plan = planner().plan(&gait, &inp).unwrap();
    let t = 0.16;
    let th = wz * t;
    let dx = (vx * th.sin() + vy * (th.cos() - 1.0)) / wz;
    let dy = (vy * th.sin() - vx * (th.cos() - 1.0)) / wz;
    let expected = [th.cos() * p.x - th.sin() * p.y + dx, th.sin() * p.x + th.cos() * p.y + dy, 0.0];
    assert_vec(plan.next_touchdown(Foot::FR).unwrap(), expected, 1e-14);
}

/// ∫₀ᵗ R_z(ω s)·v ds by the composite Simpson rule.
fn integrate(vx: f64, vy: f64, w: f64, t: f64) -> (f64, f64) {
    let n = 20_000;
    let h = t / n as f64;
    let (mut x, mut y) = (0.0, 0.0);
    for i in 0..=n {
        let s = i as f64 * h;
        let weight = if i == 0 || i == n {
            1.0
        } else if i % 2 == 1 {
            4.0
        } else {
            2.0
        };
        let (sn, cs) = (w * s).sin_cos();
        x += weight * (cs * vx - sn * vy);
        y += weight * (sn * vx + cs * vy);
    }
    (x * h / 3.0, y * h / 3.0)
}

#[test]
fn yaw_rate_displacement_matches_numerical_integration() {
    for &(vx, vy) in &[(0.3, 0.0), (0.5, -0.2), (-0.4, 0.7)] {
        for &w in &[-2.7, -0.5, 0.3, 1.0, 2.7] {
            for &t in &[0.02, 0.16, 0.32, 1.0] {
                let (dx, dy) = yaw_rate_displacement(vx, vy, w, t);
                let (ix, iy) = integrate(vx, vy, w, t);
                assert!((dx - ix).abs() < 1e-12 && (dy - iy).abs() < 1e-12, "v=({vx},{vy}) w={w} t={t}");
            }
        }
    }
}

#[test]
fn yaw_rate_displacement_is_continuous_at_zero_rate() {
    let (vx, vy, t) = (0.4, -0.3, 0.32);
    assert_eq!(yaw_rate_displacement(vx, vy, 0.0, t), (vx * t, vy * t));
    let d0 = yaw_rate_displacement(vx, vy, 0.0, t);
    for k in 1..=12 {
        let w = 10f64.powi(-k);
        for w in [w, -w] {
            let (dx, dy) = yaw_rate_displacement(vx, vy, w, t);
            // First-order term: d ≈ (vx t − vy ω t²/2, vy t + vx ω t²/2).
            let (ex, ey) = (vx * t - vy * w * t * t / 2.0, vy * t + vx * w * t * t / 2.0);
            assert!((dx - ex).abs() <= 1e-15 + w.abs().powi(2) && (dy - ey).abs() <= 1e-15 + w.abs().powi(2));
            assert!(((dx - d0.0).powi(2) + (dy - d0.1).powi(2)).sqrt() <= 0.1 * w.abs() + 1e-16);
        }
    }
    // No jump where the series hands over to the closed form (|ω t| = 1e-3).
    let w_switch = 1e-3 / t;
    // Across the switch ω changes by 2e-12·ω_s, which moves d by about |v|·t²/2·Δω ≈ 2e-16.
    let below = yaw_rate_displacement(vx, vy, w_switch * (1.0 - 1e-12), t);
    let above = yaw_rate_displacement(vx, vy, w_switch * (1.0 + 1e-12), t);
    assert!((below.0 - above.0).abs() < 5e-16 && (below.1 - above.1).abs() < 5e-16, "{below:?} {above:?}");
}

#[test]
fn stance_feet_keep_positions_after_roll() {
    let mut gait = Gait::walking_trot(0.32, 0.02).unwrap();
    gait.roll();
    gait.roll(); // rows [6 A, 1 all, 7 B, 1 all, 1 A]
    let inp = input([0.2, 0.0, 0.0], [0.2, 0.0, 0.0], 0.5);
    let plan = planner().plan(&gait, &inp).unwrap();
    assert_eq!(plan.len(), 5);
    assert_eq!(plan.foothold_at_node(0, Foot::FR), None);
    for k in 0..7 {
        assert_eq!(plan.foothold_at_node(k, Foot::FL), Some(inp.feet[0]));
    }
    // FR lands at node 6 and keeps that foothold until node 14; FL lands again at node 14.
    assert_eq!(plan.get(1).unwrap().touchdown, [false, true, true, false]);
    assert_eq!(plan.foothold_at_node(13, Foot::FR), plan.foothold_at_node(6, Foot::FR));
    assert_eq!(plan.get(3).unwrap().touchdown, [true, false, false, true]);
    assert_eq!(plan.get(4).unwrap().touchdown, [false; 4]);
    assert_eq!(plan.foothold_at_node(15, Foot::FL), plan.foothold_at_node(14, Foot::FL));
    assert!((plan.get(3).unwrap().start_time - 0.28).abs() < 1e-15);
}

#[test]
fn invalid_parameters_and_inputs() {
    let err = FootstepPlanner::new(FootstepParams { gravity: 0.0, ..Default::default() }).unwrap_err();
    assert_eq!(err.to_string(), "invalid footstep parameter `gravity` = 0: must be positive and finite");
    let err = FootstepPlanner::new(FootstepParams { max_offset: -0.1, ..Default::default() }).unwrap_err();
    assert!(matches!(err, FootstepError::InvalidParameter { name: "max_offset", .. }));
    let err = FootstepPlanner::new(FootstepParams { stance_time: StanceTime::Fixed(0.0), ..Default::default() });
    assert!(matches!(err, Err(FootstepError::InvalidParameter { name: "stance_time", .. })));
    let mut shoulders = SHOULDERS;
    shoulders[2][1] = f64::NAN;
    assert!(FootstepPlanner::new(FootstepParams { shoulders, ..Default::default() }).is_err());

    let gait = Gait::walking_trot(0.32, 0.02).unwrap();
    let mut inp = input([f64::NAN, 0.0, 0.0], [0.0; 3], 0.0);
    assert_eq!(planner().plan(&gait, &inp).unwrap_err().to_string(), "footstep input `velocity` is not finite");
    inp.velocity.x = 0.0;
    inp.com_height = -0.1;
    assert_eq!(planner().plan(&gait, &inp).unwrap_err(), FootstepError::NegativeHeight { height: -0.1 });
    inp.com_height = 0.2;
    let mut out = quadruped::planning::FootholdPlan::new();
    let err = planner().plan_into(&gait, 1000, &inp, &mut out).unwrap_err();
    assert_eq!(err.to_string(), "the horizon has more than 40 phases; use a shorter horizon");
    assert!(out.is_empty());
}
