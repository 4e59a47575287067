//! Gait scheduler: hand-computed contact timelines, roll, event queries and validation.

use quadruped::planning::{Foot, Gait, GaitError, Phase, ALL_STANCE, MAX_PHASES};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

const A: [bool; 4] = [true, false, false, true]; // FL + HR
const B: [bool; 4] = [false, true, true, false]; // FR + HL
const DT: f64 = 0.02;

fn rows(g: &Gait) -> Vec<(usize, [bool; 4])> {
    (0..g.phase_count()).map(|i| g.phase(i).unwrap()).map(|p| (p.nodes, p.stance)).collect()
}

fn close(a: Option<f64>, b: f64) -> bool {
    a.is_some_and(|a| (a - b).abs() < 1e-12)
}

#[test]
fn walking_trot_rows_and_contacts() {
    let g = Gait::walking_trot(0.32, DT).unwrap();
    assert_eq!(rows(&g), vec![(1, ALL_STANCE), (7, A), (1, ALL_STANCE), (7, B)]);
    assert_eq!(g.horizon_nodes(), 16);
    assert!((g.period() - 0.32).abs() < 1e-15);
    for k in 0..=20 {
        let expected = match k % 16 {
            0 | 8 => ALL_STANCE,
            1..=7 => A,
            _ => B,
        };
        assert_eq!(g.contacts(k), expected, "node {k}");
    }
}

#[test]
fn trot_pace_bound_static_rows() {
    let t = Gait::trot(0.32, DT).unwrap();
    assert_eq!(rows(&t), vec![(8, A), (8, B)]);
    assert_eq!(t.contacts(7), A);
    assert_eq!(t.contacts(8), B);
    assert_eq!(t.contacts(16), A);
    let p = Gait::pace(0.32, DT).unwrap();
    assert_eq!(rows(&p), vec![(8, [true, false, true, false]), (8, [false, true, false, true])]);
    let b = Gait::bound(0.32, DT).unwrap();
    assert_eq!(rows(&b), vec![(8, [true, true, false, false]), (8, [false, false, true, true])]);
    let s = Gait::static_stand(0.32, DT).unwrap();
    assert_eq!(rows(&s), vec![(16, ALL_STANCE)]);
    // The original's T = 0.64 walking trot: [1, 15, 1, 15].
    let w = Gait::walking_trot(0.64, DT).unwrap();
    assert_eq!(rows(&w).iter().map(|r| r.0).collect::<Vec<_>>(), vec![1, 15, 1, 15]);
}

#[test]
fn walk_has_one_swing_foot_per_quarter() {
    let g = Gait::walk(0.32, DT).unwrap();
    assert_eq!(g.phase_count(), 4);
    let mut swings = [0; 4];
    for i in 0..4 {
        let p = g.phase(i).unwrap();
        assert_eq!(p.nodes, 4);
        assert_eq!(p.stance_count(), 3);
        for (count, stance) in swings.iter_mut().zip(p.stance) {
            *count += usize::from(!stance);
        }
    }
    assert_eq!(swings, [1, 1, 1, 1]);
    for foot in Foot::ALL {
        assert!((g.swing_duration(foot) - 0.08).abs() < 1e-12);
        assert!((g.stance_duration(foot) - 0.24).abs() < 1e-12);
    }
}

#[test]
fn roll_sixteen_times_returns_to_the_same_gait() {
    let g0 = Gait::walking_trot(0.32, DT).unwrap();
    let mut g = g0.clone();
    for _ in 0..16 {
        g.roll();
        assert_eq!(g.horizon_nodes(), 16);
    }
    assert_eq!(rows(&g), rows(&g0));
    // Halfway, the two diagonal pairs are exchanged.
    let mut h = g0.clone();
    for _ in 0..8 {
        h.roll();
    }
    assert_eq!(rows(&h), vec![(1, ALL_STANCE), (7, B), (1, ALL_STANCE), (7, A)]);
}

#[test]
fn roll_follows_the_original_rule() {
    let mut g = Gait::walking_trot(0.32, DT).unwrap();
    g.roll(); // first (all) differs from last (B): append [1 all]; first row reaches 0 and is removed
    assert_eq!(rows(&g), vec![(7, A), (1, ALL_STANCE), (7, B), (1, ALL_STANCE)]);
    g.roll(); // A differs from last (all): append [1 A]; first row 7 → 6
    assert_eq!(rows(&g), vec![(6, A), (1, ALL_STANCE), (7, B), (1, ALL_STANCE), (1, A)]);
    g.roll(); // A equals last (A): last row +1
    assert_eq!(rows(&g), vec![(5, A), (1, ALL_STANCE), (7, B), (1, ALL_STANCE), (2, A)]);
    let mut s = Gait::static_stand(0.32, DT).unwrap();
    s.roll();
    assert_eq!(rows(&s), vec![(16, ALL_STANCE)]);
}

#[test]
fn roll_shifts_contacts_by_one_node_and_stays_within_capacity() {
    let mut rng = ChaCha8Rng::seed_from_u64(4);
    let mut gaits = vec![
        Gait::walking_trot(0.32, DT).unwrap(),
        Gait::trot(0.32, DT).unwrap(),
        Gait::walk(0.32, DT).unwrap(),
        Gait::pace(0.64, DT).unwrap(),
        Gait::bound(0.16, DT).unwrap(),
        Gait::static_stand(0.1, DT).unwrap(),
    ];
    for _ in 0..20 {
        // Random custom gaits, up to the capacity, with repeated adjacent patterns.
        let n = rng.random_range(1..MAX_PHASES);
        let phases: Vec<Phase> = (0..n)
            .map(|_| {
                let bits: u8 = rng.random_range(0..3);
                Phase::new(rng.random_range(1..4), std::array::from_fn(|f| (bits >> (f % 2)) & 1 == 1))
            })
            .collect();
        gaits.push(Gait::new(&phases, DT).unwrap());
    }
    for mut g in gaits {
        let p = g.horizon_nodes();
        for _ in 0..3 * p + 1 {
            let before: Vec<[bool; 4]> = (0..2 * p + 1).map(|k| g.contacts(k)).collect();
            g.roll();
            assert!(g.phase_count() <= MAX_PHASES);
            assert_eq!(g.horizon_nodes(), p);
            for k in 0..2 * p {
                assert_eq!(g.contacts(k), before[k + 1]);
            }
        }
    }
}

#[test]
fn events_and_durations_walking_trot() {
    let g = Gait::walking_trot(0.32, DT).unwrap();
    // FL: stance on nodes 0..=8 (it landed at node 0, after node 15 ≡ −1 in swing), swing 9..=15.
    assert!(close(g.time_to_touchdown(Foot::FL), 0.0));
    assert!(close(g.time_to_liftoff(Foot::FL), 0.18));
    // FR: stance at node 0, swing 1..=7, lands at node 8.
    assert!(close(g.time_to_liftoff(Foot::FR), 0.02));
    assert!(close(g.time_to_touchdown(Foot::FR), 0.16));
    assert!((g.swing_duration(Foot::FR) - 0.14).abs() < 1e-12);
    assert!((g.stance_duration(Foot::FR) - 0.18).abs() < 1e-12);
    assert!((g.stance_duration(Foot::FL) - 0.18).abs() < 1e-12);
    assert_eq!(g.touchdown_nodes(0), A);
    assert_eq!(g.touchdown_nodes(8), B);
    assert_eq!(g.touchdown_nodes(16), A);
    assert_eq!(g.touchdown_nodes(3), [false; 4]);
    assert_eq!(g.liftoff_nodes(1), B);
    assert_eq!(g.liftoff_nodes(9), A);
    assert_eq!(g.liftoff_nodes(8), [false; 4]);
}

#[test]
fn events_after_three_rolls() {
    let mut g = Gait::walking_trot(0.32, DT).unwrap();
    for _ in 0..3 {
        g.roll();
    }
    // Rows [5 A, 1 all, 7 B, 1 all, 2 A]: nodes 0..=4 A, 5 all, 6..=12 B, 13 all, 14..=15 A.
    assert!(close(g.time_to_liftoff(Foot::FL), 0.12));
    assert!(close(g.time_to_touchdown(Foot::FL), 0.26));
    assert!(close(g.time_to_touchdown(Foot::FR), 0.10));
    assert!(close(g.time_to_liftoff(Foot::FR), 0.28));
    assert!((g.stance_duration(Foot::FR) - 0.18).abs() < 1e-12);
    // The swing of FR starting at node 14 wraps: 2 + 5 nodes.
    assert!((g.swing_duration(Foot::FR) - 0.14).abs() < 1e-12);
    let slot = g.phase_at(20); // node 20 ≡ node 4, in the first row (nodes 16..=20 of the second period)
    assert_eq!((slot.index, slot.start, slot.phase.nodes), (0, 16, 5));
    let slot = g.phase_at(21);
    assert_eq!((slot.index, slot.start, slot.phase.stance), (1, 21, ALL_STANCE));
}

#[test]
fn static_and_flying_feet_have_no_events() {
    let s = Gait::static_stand(0.32, DT).unwrap();
    for foot in Foot::ALL {
        assert_eq!(s.time_to_touchdown(foot), None);
        assert_eq!(s.time_to_liftoff(foot), None);
        assert!((s.stance_duration(foot) - 0.32).abs() < 1e-12);
        assert_eq!(s.swing_duration(foot), 0.0);
    }
    // A custom gait where HR never touches the ground.
    let g = Gait::new(&[Phase::new(3, [true, true, true, false]), Phase::new(2, [false, true, true, false])], 0.01)
        .unwrap();
    assert_eq!(g.time_to_touchdown(Foot::HR), None);
    assert_eq!(g.stance_duration(Foot::HR), 0.0);
    assert!((g.swing_duration(Foot::HR) - 0.05).abs() < 1e-12);
    assert!(close(g.time_to_liftoff(Foot::FL), 0.03));
    assert!(close(g.time_to_touchdown(Foot::FL), 0.0));
}

#[test]
fn phase_iterator_and_phase_at() {
    let g = Gait::walking_trot(0.32, DT).unwrap();
    let nodes: Vec<usize> = g.phases(20).map(|p| p.nodes).collect();
    assert_eq!(nodes, vec![1, 7, 1, 7, 1, 3]);
    assert_eq!(g.phases(16).count(), 4);
    assert_eq!(g.phases(0).count(), 0);
    assert_eq!(g.phases(5).map(|p| p.nodes).collect::<Vec<_>>(), vec![1, 4]);
    let slot = g.phase_at(9);
    assert_eq!((slot.index, slot.start, slot.phase), (3, 9, Phase::new(7, B)));
    let slot = g.phase_at(25);
    assert_eq!((slot.index, slot.start), (3, 25));
    assert_eq!(g.phase(4), None);
}

#[test]
fn invalid_gaits_give_typed_errors() {
    let err = Gait::new(&[], DT).unwrap_err();
    assert_eq!(err, GaitError::Empty);
    assert_eq!(err.to_string(), "a gait needs at least one phase");

    let err = Gait::new(&[Phase::new(3, A), Phase::new(0, B)], DT).unwrap_err();
    assert_eq!(err.to_string(), "phase 1 has zero nodes; every phase must last at least one node");

    for dt in [0.0, -0.02, f64::NAN, f64::INFINITY] {
        let err = Gait::trot(0.32, dt).unwrap_err();
        assert!(matches!(err, GaitError::InvalidDt { .. }));
    }
    assert_eq!(Gait::trot(0.32, 0.0).unwrap_err().to_string(), "node duration dt must be positive and finite, got 0");

    let err = Gait::walking_trot(0.33, DT).unwrap_err();
    assert_eq!(err.to_string(), "gait period 0.33 s is not a whole number of nodes of dt = 0.02 s");
    assert!(matches!(Gait::trot(-1.0, DT).unwrap_err(), GaitError::InvalidPeriod { .. }));

    let err = Gait::trot(0.30, DT).unwrap_err();
    assert_eq!(
        err.to_string(),
        "a two-beat gait needs a period that splits into 2 equal whole-node parts, got 15 nodes"
    );
    let err = Gait::walk(0.36, DT).unwrap_err();
    assert_eq!(err.to_string(), "a walk needs a period that splits into 4 equal whole-node parts, got 18 nodes");
    let err = Gait::walking_trot(0.04, DT).unwrap_err();
    assert_eq!(err.to_string(), "a two-beat gait with transitions needs at least 4 nodes per period, got 2");

    let many = vec![Phase::new(1, A); MAX_PHASES];
    let err = Gait::new(&many, DT).unwrap_err();
    assert_eq!(err.to_string(), "a gait has at most 19 phases (one slot is kept for rolling), got 20");
}
