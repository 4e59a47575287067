//! Rigid-body algorithms on two trees: RNEA, CRBA, ABA, CRBA + Cholesky forward dynamics, M⁻¹,
//! the RNEA derivatives and the ABA derivatives, at one fixed random state.
//!
//! `cargo bench -p ocp_models --bench multibody`
//!
//! The trees, to rebuild them elsewhere (e.g. in Pinocchio with `Model.addJoint` /
//! `appendBodyToJoint`, or from Solo-12's URDF for `quadruped12`, which has the same topology):
//! - `quadruped12`: a free-flyer base (nq = 19, nv = 18) and four legs FL, FR, HL, HR (in this order,
//!   each leg's joints consecutive), each HAA (revolute about x) → HFE (about y) → KFE (about y),
//!   with Solo-12's joint origins: HAA at `(±0.1946, ±0.0875, 0)` in the base (x sign + for the front
//!   legs, y sign + for the left ones), HFE at `(0, ±0.014, 0)`, KFE at `(0, ±0.03745, −0.16)`, no
//!   joint rotations; a foot frame at `(0, ±0.008, −0.16)` on each shank. 13 bodies.
//! - `chain30`: a fixed root and 30 revolute joints in series (nq = nv = 30), joint `k` about
//!   `z`, `y`, `x` for `k mod 3 = 0, 1, 2`, placed `(0, 0, 0.1)` from its parent with no rotation.
//!
//! Every body has the inertia `link(m, c)` below (mass `m`, CoM `c`, rotational inertia
//! `m·[[0.02, 0.001, 0], [0.001, 0.03, 0.002], [0, 0.002, 0.025]]`); joint axes are general unit
//! vectors to the algorithms (no axis-aligned special case). State: `q = neutral ⊕ δ`, `δ`, `v`,
//! `v̇` and `τ` uniform in `[−1, 1]` from `ChaCha8Rng::seed_from_u64(42)` (values do not change the
//! operation counts).

use criterion::{criterion_group, criterion_main, Criterion};
use nalgebra::{Matrix3, Vector3};
use ocp_models::multibody::{
    aba, aba_derivatives, crba, forward_dynamics, integrate, minverse, neutral, rnea, rnea_derivatives, Data,
    JointLimits, JointSpec, JointType, Model, ModelBuilder, Se3, SpatialInertia,
};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::hint::black_box;

fn link(mass: f64, com: [f64; 3]) -> SpatialInertia {
    let i = Matrix3::new(0.02, 0.001, 0.0, 0.001, 0.03, 0.002, 0.0, 0.002, 0.025) * mass;
    SpatialInertia::new(mass, Vector3::from(com), i).unwrap()
}

fn spec<'a>(
    name: &'a str,
    parent: &'a str,
    at: Vector3<f64>,
    axis: Vector3<f64>,
    inertia: SpatialInertia,
) -> JointSpec<'a> {
    JointSpec {
        joint_name: name,
        body_name: name,
        parent,
        placement: Se3::from_translation(at),
        joint: JointType::Revolute { axis },
        inertia,
        limits: JointLimits::UNBOUNDED,
    }
}

/// Solo-12's topology and joint origins (see the file header).
fn quadruped12() -> Model {
    let mut b = ModelBuilder::new("quadruped12", "base", link(1.16, [0.0; 3]));
    for (leg, name) in ["FL", "FR", "HL", "HR"].iter().enumerate() {
        let sx = if leg < 2 { 1.0 } else { -1.0 };
        let sy = if leg % 2 == 0 { 1.0 } else { -1.0 };
        let (haa, hfe, kfe) = (format!("{name}_HAA"), format!("{name}_HFE"), format!("{name}_KFE"));
        let v = |x: f64, y: f64, z: f64| Vector3::new(x, y * sy, z);
        b.add_joint(spec(
            &haa,
            "base",
            v(0.1946 * sx, 0.0875, 0.0),
            Vector3::x(),
            link(0.1485, [-0.0787 * sx, 0.01 * sy, 0.0]),
        ))
        .unwrap();
        b.add_joint(spec(&hfe, &haa, v(0.0, 0.014, 0.0), Vector3::y(), link(0.1485, [0.0, 0.0194 * sy, -0.0787])))
            .unwrap();
        b.add_joint(spec(&kfe, &hfe, v(0.0, 0.03745, -0.16), Vector3::y(), link(0.0376, [0.0, 0.0079 * sy, -0.0893])))
            .unwrap();
        b.add_frame(&format!("{name}_FOOT"), &kfe, Se3::from_translation(v(0.0, 0.008, -0.16))).unwrap();
    }
    b.build()
}

/// 30 revolute joints in series on a fixed root (see the file header).
fn chain30() -> Model {
    let mut b = ModelBuilder::fixed_base("chain30", "base", link(1.0, [0.0, 0.0, 0.05]));
    let axes = [Vector3::z(), Vector3::y(), Vector3::x()];
    let names: Vec<String> = (0..30).map(|k| format!("j{k}")).collect();
    for k in 0..30 {
        let parent = if k == 0 { "base" } else { names[k - 1].as_str() };
        b.add_joint(spec(&names[k], parent, Vector3::new(0.0, 0.0, 0.1), axes[k % 3], link(0.5, [0.0, 0.02, 0.05])))
            .unwrap();
    }
    b.build()
}

fn bench_model(c: &mut Criterion, model: &Model) {
    let mut rng = ChaCha8Rng::seed_from_u64(42);
    let mut r = |n: usize| -> Vec<f64> { (0..n).map(|_| rng.random_range(-1.0..1.0)).collect() };
    let q0 = neutral(model);
    let mut q = q0.clone();
    integrate(model, &q0, &r(model.nv), 1.0, &mut q).unwrap();
    let (v, a, tau) = (r(model.nv), r(model.nv), r(model.nv));
    let mut d = Data::new(model);
    let name = &model.name;
    let mut group = c.benchmark_group(name.as_str());
    group.bench_function("rnea", |b| b.iter(|| rnea(model, &mut d, black_box(&q), &v, &a).unwrap()[0]));
    group.bench_function("crba", |b| b.iter(|| crba(model, &mut d, black_box(&q)).unwrap()[(0, 0)]));
    group.bench_function("aba", |b| b.iter(|| aba(model, &mut d, black_box(&q), &v, &tau).unwrap()[0]));
    group.bench_function("forward_dynamics (crba+cholesky)", |b| {
        b.iter(|| forward_dynamics(model, &mut d, black_box(&q), &v, &tau).unwrap()[0])
    });
    group.bench_function("minverse", |b| b.iter(|| minverse(model, &mut d, black_box(&q)).unwrap()[(0, 0)]));
    group.bench_function("rnea_derivatives", |b| {
        b.iter(|| {
            rnea_derivatives(model, &mut d, black_box(&q), &v, &a).unwrap();
            d.dtau_dq[(0, 0)]
        })
    });
    group.bench_function("aba_derivatives", |b| {
        b.iter(|| {
            aba_derivatives(model, &mut d, black_box(&q), &v, &tau).unwrap();
            d.ddq_dq[(0, 0)]
        })
    });
    group.finish();
}

fn bench(c: &mut Criterion) {
    bench_model(c, &quadruped12());
    bench_model(c, &chain30());
}

criterion_group! {
    name = benches;
    config = Criterion::default()
        .sample_size(40)
        .warm_up_time(std::time::Duration::from_millis(500))
        .measurement_time(std::time::Duration::from_secs(2));
    targets = bench
}
criterion_main!(benches);
