//! Rigid-body algorithms on two trees: RNEA, CRBA, ABA, CRBA + Cholesky forward dynamics, M⁻¹,
//! the RNEA derivatives and the ABA derivatives, at one fixed random state.
//!
//! `cargo bench -p ocp_models --bench multibody`
//!
//! The trees, the same as `benches/peer/pinocchio_dynamics.cpp` builds on Pinocchio's side:
//! - `solo12`: Solo-12 as `quadruped::robot::solo12()` describes it (copied here: `ocp_models`
//!   cannot depend on `quadruped`), i.e. example-robot-data's `solo12.urdf` — a free-flyer base
//!   (nq = 19, nv = 18) and the legs FL, FR, HL, HR, each HAA (revolute about x) → HFE (about y) →
//!   KFE (about y), the feet merged into the shanks and kept as frames; 13 bodies, 17 frames.
//! - `chain30`: a fixed root and 30 revolute joints in series (nq = nv = 30), joint `k` about `z`,
//!   `y`, `x` for `k mod 3 = 0, 1, 2`, the first at the root origin and each next `(0, 0, 0.1)`
//!   from its parent with no rotation; every link 1 kg, CoM `(0, 0, 0.05)`, rotational inertia
//!   `diag(0.01, 0.01, 0.005)` about the CoM; a massless root.
//!
//! Joint axes are general unit vectors to the algorithms (no axis-aligned special case). State:
//! `q = neutral ⊕ δ`; `δ`, `v`, `v̇` and `τ` uniform in `[−1, 1]` from `ChaCha8Rng::seed_from_u64(42)`
//! (values do not change the operation counts).

use criterion::{criterion_group, criterion_main, Criterion};
use nalgebra::{Matrix3, Vector3};
use ocp_models::multibody::{
    aba, aba_derivatives, crba, forward_dynamics, integrate, minverse, neutral, rnea, rnea_derivatives, Data,
    JointLimits, JointSpec, JointType, Model, ModelBuilder, Se3, SpatialInertia,
};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::hint::black_box;

fn inertia(mass: f64, com: [f64; 3], i: [f64; 6]) -> SpatialInertia {
    let [ixx, ixy, ixz, iyy, iyz, izz] = i;
    let rot = Matrix3::new(ixx, ixy, ixz, ixy, iyy, iyz, ixz, iyz, izz);
    SpatialInertia::new(mass, Vector3::from(com), rot).unwrap()
}

fn revolute<'a>(
    name: &'a str,
    parent: &'a str,
    at: Vector3<f64>,
    axis: Vector3<f64>,
    y: SpatialInertia,
) -> JointSpec<'a> {
    JointSpec {
        joint_name: name,
        body_name: name,
        parent,
        placement: Se3::from_translation(at),
        joint: JointType::Revolute { axis },
        inertia: y,
        limits: JointLimits::UNBOUNDED,
    }
}

/// Solo-12 (the figures of `quadruped/src/robot/solo12.rs`): left-leg values, mirrored in `y` for
/// the right legs (`com_y`, `ixy`, `iyz` change sign) and in `x` for the hind shoulders' CoM.
fn solo12() -> Model {
    let mut b = ModelBuilder::new(
        "solo12",
        "base_link",
        inertia(1.16115091, [0.0; 3], [0.00578574, 0.0, 0.0, 0.01938108, 0.0, 0.02476124]),
    );
    for (leg, name) in ["FL", "FR", "HL", "HR"].iter().enumerate() {
        let sx = if leg < 2 { 1.0 } else { -1.0 };
        let sy = if leg % 2 == 0 { 1.0 } else { -1.0 };
        let (haa, hfe, kfe) = (format!("{name}_HAA"), format!("{name}_HFE"), format!("{name}_KFE"));
        let v = |x: f64, y: f64, z: f64| Vector3::new(x, y * sy, z);
        let shoulder = inertia(
            0.14853845,
            [-0.078707 * sx, 0.01 * sy, 0.0],
            [0.00003024, 0.00004671 * sy, 0.0, 0.00041193, 0.0, 0.00041107],
        );
        let upper = inertia(
            0.14853845,
            [0.00001377 * sy, 0.01935853 * sy, -0.078707],
            [0.00041107, 0.0, 0.0, 0.00041193, 0.00004671 * sy, 0.00003024],
        );
        let lower = inertia(
            0.03070001,
            [0.0, 0.00787644 * sy, -0.08928215],
            [0.00012024, 0.0, 0.0, 0.00012029, 0.00000305 * sy, 0.00000216],
        );
        let foot = inertia(0.00693606, [0.0, 0.0, 0.00035767], [0.00000057, 0.0, 0.0, 0.00000084, 0.0, 0.00000053]);
        b.add_joint(revolute(&haa, "base_link", Vector3::new(0.1946 * sx, 0.0875 * sy, 0.0), Vector3::x(), shoulder))
            .unwrap();
        b.add_joint(revolute(&hfe, &haa, v(0.0, 0.014, 0.0), Vector3::y(), upper)).unwrap();
        b.add_joint(revolute(&kfe, &hfe, v(0.0, 0.03745, -0.16), Vector3::y(), lower)).unwrap();
        b.add_fixed_link(&format!("{name}_FOOT"), &kfe, Se3::from_translation(v(0.0, 0.008, -0.16)), foot).unwrap();
    }
    b.build()
}

/// 30 revolute joints in series on a fixed root (see the file header).
fn chain30() -> Model {
    let mut b = ModelBuilder::fixed_base("chain30", "base", SpatialInertia::zero());
    let axes = [Vector3::z(), Vector3::y(), Vector3::x()];
    let names: Vec<String> = (0..30).map(|k| format!("j{k}")).collect();
    for k in 0..30 {
        let (parent, at) = if k == 0 { ("base", 0.0) } else { (names[k - 1].as_str(), 0.1) };
        let link = inertia(1.0, [0.0, 0.0, 0.05], [0.01, 0.0, 0.0, 0.01, 0.0, 0.005]);
        b.add_joint(revolute(&names[k], parent, Vector3::new(0.0, 0.0, at), axes[k % 3], link)).unwrap();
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
    bench_model(c, &solo12());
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
