//! The Riccati layer alone: one knot's backward step (`KnotKernels::backward_step`) on random
//! strictly convex knots with no robot and no model evaluation, at the sizes of the size sweep,
//! with the run-time-size kernels and, for a few shapes, the fixed-shape ones.
//!
//! `cargo bench -p ocp_solvers --bench riccati -- --noplot`

use criterion::{criterion_group, criterion_main, Criterion};
use ocp_core::{ActionData, DMatrix, DVector, DataShape};
use ocp_solvers::riccati::{FixedShape, KnotKernels, KnotOutput, NextValue, StageFactor};
use ocp_solvers::SolverOptions;
use std::hint::black_box;

/// A dense strictly convex knot (`Lxx`, `Luu`, `V'xx` SPD) from a deterministic pseudo-random
/// sequence.
fn knot(ndx: usize, nu: usize) -> (ActionData, DVector<f64>, DMatrix<f64>) {
    let mut s = 0x2545_f491_4f6c_dd1du64;
    let mut g = |r: usize, c: usize| {
        DMatrix::from_fn(r, c, |_, _| {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            (s >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        })
    };
    let spd = |m: DMatrix<f64>| DMatrix::identity(m.nrows(), m.nrows()) + m.tr_mul(&m) / m.nrows() as f64;
    let mut d = ActionData::with_shape(DataShape { nx: ndx, ndx, nu });
    d.fx = DMatrix::identity(ndx, ndx) * 0.95 + g(ndx, ndx) * (0.1 / (ndx as f64).sqrt());
    d.fu = g(ndx, nu);
    d.l.lx = g(ndx, 1).column(0).into();
    d.l.lu = g(nu, 1).column(0).into();
    d.l.lxx = spd(g(ndx, ndx));
    d.l.luu = spd(g(nu, nu));
    d.l.lxu = g(ndx, nu) * 0.01;
    let vx = g(ndx, 1).column(0).into();
    let vxx = spd(g(ndx, ndx));
    (d, vx, vxx)
}

fn step(c: &mut Criterion, name: &str, ndx: usize, nu: usize, fixed: Option<FixedShape>) {
    let (d, vx1, vxx1) = knot(ndx, nu);
    let mut kernels = KnotKernels::new();
    if let Some(f) = fixed {
        kernels.add_fixed_shape(f);
    }
    kernels.reserve(ndx, nu);
    let mut f = StageFactor::new(ndx, nu);
    let (mut vx, mut vxx) = (DVector::zeros(ndx), DMatrix::zeros(ndx, ndx));
    let (mut k, mut kff) = (DMatrix::zeros(nu, ndx), DVector::zeros(nu));
    let options = SolverOptions::default();
    c.bench_function(name, |b| {
        b.iter(|| {
            let next = NextValue { vx: vx1.as_slice(), vxx: vxx1.as_slice() };
            let out = KnotOutput { vx: &mut vx, vxx: &mut vxx, k: &mut k, kff: &mut kff };
            black_box(kernels.backward_step(&mut f, black_box(&d), None, next, out, 1e-9, &options).unwrap())
        })
    });
}

fn benches(c: &mut Criterion) {
    for (ndx, nu) in [(4, 2), (8, 4), (12, 12), (20, 12), (21, 6), (30, 10), (36, 12), (48, 16), (7, 13)] {
        step(c, &format!("knot_backward/{ndx}x{nu}"), ndx, nu, None);
    }
    step(c, "knot_backward_fixed/4x2", 4, 2, FixedShape::new::<4, 2>());
    step(c, "knot_backward_fixed/12x12", 12, 12, FixedShape::new::<12, 12>());
    step(c, "knot_backward_fixed/20x12", 20, 12, FixedShape::new::<20, 12>());
}

criterion_group! {
    name = riccati;
    config = Criterion::default().sample_size(30).warm_up_time(std::time::Duration::from_millis(300)).measurement_time(std::time::Duration::from_secs(1));
    targets = benches
}
criterion_main!(riccati);
