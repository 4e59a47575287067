//! Built-in simulator throughput: 1 s of Solo-12 standing under a joint PD (1000 control steps of 1 ms,
//! default single substep). Target: ≤ 30 ms per simulated second on one core.
//!
//! Run with `cargo bench -p quadruped --bench sim -- --noplot`.

#![allow(clippy::needless_range_loop)]

use std::hint::black_box;
use std::time::Duration;

use criterion::{criterion_group, criterion_main, Criterion};
use quadruped::robot::solo12::{q0_standing, Q0_JOINTS};
use quadruped::sim::{BuiltinSimulator, SimConfig, Simulator};

fn standing_second(sim: &mut BuiltinSimulator) {
    sim.reset(&q0_standing(), &[0.0; 18]).unwrap();
    let mut tau = [0.0; 12];
    for _ in 0..1000 {
        let (q, v) = (sim.q(), sim.v());
        for j in 0..12 {
            tau[j] = 6.0 * (Q0_JOINTS[j] - q[7 + j]) - 0.3 * v[6 + j];
        }
        sim.step(&tau).unwrap();
    }
}

fn bench(c: &mut Criterion) {
    let mut sim = BuiltinSimulator::solo12(SimConfig::default()).unwrap();
    let mut group = c.benchmark_group("solo12");
    group.sample_size(20).measurement_time(Duration::from_secs(5)).warm_up_time(Duration::from_secs(1));
    group.bench_function("standing_1s_sim", |b| b.iter(|| standing_second(black_box(&mut sim))));
    group.bench_function("flight_1ms_step", |b| {
        let mut q = q0_standing();
        q[2] = 1000.0;
        sim.reset(&q, &[0.0; 18]).unwrap();
        b.iter(|| {
            if sim.time() > 0.5 {
                sim.reset(&q, &[0.0; 18]).unwrap();
            }
            sim.step(black_box(&[0.0; 12])).unwrap()
        })
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
