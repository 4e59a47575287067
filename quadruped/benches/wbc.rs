//! One whole-body-controller tick (kinematics and dynamics, QP build and solve, joint PD) for Solo-12,
//! standing (4 stance feet) and trotting (2 stance, 2 swing), and the reduced 12-variable QP alone,
//! solved by the built-in Goldfarb–Idnani solver and by clarabel (setup + solve) for comparison.
//! Budget: well under 1 ms per tick (1 kHz).
//!
//! Run with `cargo bench -p quadruped --bench wbc -- --noplot`.

use std::hint::black_box;
use std::time::Duration;

use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSettings, DefaultSolver, IPSolver, SupportedConeT};
use criterion::{criterion_group, criterion_main, Criterion};
use nalgebra::Vector3;
use quadruped::robot::solo12::q0_standing;
use quadruped::wbc::{BaseReference, DenseQp, SwingSample, WbcInput, WbcSettings, WholeBodyController};

fn state() -> ([f64; 19], [f64; 18]) {
    let mut q = q0_standing();
    q[7] += 0.05;
    q[11] -= 0.1;
    q[15] += 0.08;
    let mut v = [0.0; 18];
    v[0] = 0.2;
    v[3] = 0.1;
    v[7] = 0.5;
    v[14] = -0.4;
    (q, v)
}

fn clarabel_solve(n: usize, m: usize, h: &[f64], g: &[f64], c: &[f64], d: &[f64]) -> Vec<f64> {
    let (mut pi, mut pj, mut pv) = (vec![], vec![], vec![]);
    for j in 0..n {
        for i in 0..=j {
            pi.push(i);
            pj.push(j);
            pv.push(h[i * n + j]);
        }
    }
    let p = CscMatrix::new_from_triplets(n, n, pi, pj, pv);
    let (mut ai, mut aj, mut av) = (vec![], vec![], vec![]);
    for i in 0..m {
        for j in 0..n {
            ai.push(i);
            aj.push(j);
            av.push(-c[i * n + j]);
        }
    }
    let a = CscMatrix::new_from_triplets(m, n, ai, aj, av);
    let b: Vec<f64> = d.iter().map(|x| -x).collect();
    let tol = 1e-10;
    let settings = DefaultSettings {
        verbose: false,
        tol_gap_abs: tol,
        tol_gap_rel: tol,
        tol_feas: tol,
        ..DefaultSettings::default()
    };
    let cones = [SupportedConeT::NonnegativeConeT(m)];
    let mut solver = DefaultSolver::new(&p, g, &a, &b, &cones, settings).unwrap();
    solver.solve();
    solver.solution.x.clone()
}

fn bench(c: &mut Criterion) {
    let mut wbc = WholeBodyController::solo12(WbcSettings::default()).unwrap();
    let (q, v) = state();
    let mg = wbc.model().total_mass() * 9.81;
    let swing = SwingSample {
        position: Vector3::new(0.2, 0.15, 0.03),
        velocity: Vector3::new(0.3, 0.0, 0.2),
        acceleration: Vector3::new(1.0, 0.0, -2.0),
    };
    let base = BaseReference { roll: 0.0, pitch: 0.0, height: Some(0.24) };
    let standing = WbcInput {
        q: &q,
        v: &v,
        contacts: [true; 4],
        forces: [Vector3::new(0.0, 0.0, mg / 4.0); 4],
        swing: [swing; 4],
        base,
    };
    // trot: FL + HR in stance, with MPC forces that push on the friction pyramid (active constraints)
    let trot =
        WbcInput { contacts: [true, false, false, true], forces: [Vector3::new(12.0, 5.0, mg / 2.0); 4], ..standing };
    let mut group = c.benchmark_group("wbc");
    group.sample_size(50).measurement_time(Duration::from_secs(3)).warm_up_time(Duration::from_secs(1));
    group.bench_function("tick_4_stance", |b| b.iter(|| wbc.step(black_box(&standing)).unwrap().tau));
    group.bench_function("tick_trot_2_stance", |b| b.iter(|| wbc.step(black_box(&trot)).unwrap().tau));
    let out = wbc.step(&trot).unwrap().clone();
    println!("trot tick: {} active constraints, {} active-set changes", out.report.active, out.report.iterations);
    let r = wbc.qp().reduced();
    let (h, g, cm, d) = (r.h.to_vec(), r.g.to_vec(), r.c.to_vec(), r.d.to_vec());
    let (n, m) = (r.n, r.m);
    let mut gi = DenseQp::new(n, m);
    gi.solve(n, m, &h, &g, &cm, &d).unwrap();
    let x_ref = clarabel_solve(n, m, &h, &g, &cm, &d);
    let diff = gi.solution()[..n].iter().zip(&x_ref).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
    println!("reduced QP {n} variables, {m} inequalities; |GI − clarabel| = {diff:.1e}");
    group.bench_function("reduced_qp_goldfarb_idnani", |b| {
        b.iter(|| gi.solve(n, m, black_box(&h), black_box(&g), &cm, &d).unwrap().objective)
    });
    group.bench_function("reduced_qp_clarabel", |b| {
        b.iter(|| clarabel_solve(n, m, black_box(&h), black_box(&g), &cm, &d))
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
