//! Timings of the rigid-body algorithms, printed as JSON lines in the format of the Pinocchio
//! benchmark (`benches/peer/pinocchio_dynamics.cpp`) so the two can be run alternately and compared
//! (`benches/peer/pinocchio_compare.py`; recipe in docs/multibody.md):
//!
//! ```text
//! cargo run --release -p ocp_models --example multibody_bench -- [SOLO12_URDF]
//! ```
//!
//! Models: Solo-12 loaded from its URDF with a free-flyer (when a path is given) and `chain30`, a
//! 30-joint fixed-base chain: joint k about z, y, x (k mod 3), placed 0.1 m along z from its parent
//! (the first at the origin), link mass 1 kg, CoM (0, 0, 0.05), rotational inertia
//! diag(0.01, 0.01, 0.005) about the CoM. Each line is the minimum over 200 batches (about 2 ms
//! each) of the mean time per call over 16 fixed random states.

use std::hint::black_box;
use std::time::Instant;

use nalgebra::{Matrix3, Vector3};
use ocp_models::multibody::urdf::{model_from_urdf_file, RootJoint};
use ocp_models::multibody::{
    aba, aba_derivatives, crba, integrate, neutral, rnea, rnea_derivatives, Data, JointLimits, JointSpec, JointType,
    Model, ModelBuilder, Se3, SpatialInertia,
};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn chain30() -> Model {
    let mut b = ModelBuilder::fixed_base("chain30", "base", SpatialInertia::zero());
    let link = SpatialInertia::new(
        1.0,
        Vector3::new(0.0, 0.0, 0.05),
        Matrix3::from_diagonal(&Vector3::new(0.01, 0.01, 0.005)),
    )
    .expect("valid inertia");
    let mut parent = "base".to_string();
    for k in 0..30 {
        let name = format!("link{k}");
        let axis = [Vector3::z(), Vector3::y(), Vector3::x()][k % 3];
        b.add_joint(JointSpec {
            joint_name: &format!("j{k}"),
            body_name: &name,
            parent: &parent,
            placement: Se3::from_translation(Vector3::new(0.0, 0.0, if k == 0 { 0.0 } else { 0.1 })),
            joint: JointType::Revolute { axis },
            inertia: link,
            limits: JointLimits::UNBOUNDED,
        })
        .expect("valid joint");
        parent = name;
    }
    b.build()
}

fn min_us(mut f: impl FnMut(usize)) -> f64 {
    let states = 16;
    let mut n = 1;
    loop {
        let t = Instant::now();
        for i in 0..n {
            f(i % states);
        }
        if t.elapsed().as_secs_f64() > 2e-3 {
            break;
        }
        n *= 2;
    }
    (0..200)
        .map(|_| {
            let t = Instant::now();
            for i in 0..n {
                f(i % states);
            }
            t.elapsed().as_secs_f64() * 1e6 / n as f64
        })
        .fold(f64::INFINITY, f64::min)
}

fn run(name: &str, model: &Model) {
    let mut data = Data::new(model);
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let mut u = |n: usize| -> Vec<f64> { (0..n).map(|_| rng.random_range(-1.0..1.0)).collect() };
    let mut qs = Vec::new();
    let (mut vs, mut acc, mut taus) = (Vec::new(), Vec::new(), Vec::new());
    for _ in 0..16 {
        let mut q = neutral(model);
        let q0 = q.clone();
        integrate(model, &q0, &u(model.nv), 1.0, &mut q).expect("sizes match");
        qs.push(q);
        vs.push(u(model.nv));
        acc.push(u(model.nv));
        taus.push(u(model.nv));
    }
    let report = |algorithm: &str, us: f64| {
        println!("{{\"model\": \"{name}\", \"algorithm\": \"{algorithm}\", \"us\": {us:.4}}}")
    };
    report(
        "rnea",
        min_us(|s| {
            black_box(rnea(model, &mut data, &qs[s], &vs[s], &acc[s]).expect("valid state"));
        }),
    );
    report(
        "aba",
        min_us(|s| {
            black_box(aba(model, &mut data, &qs[s], &vs[s], &taus[s]).expect("valid state"));
        }),
    );
    report(
        "crba",
        min_us(|s| {
            black_box(crba(model, &mut data, &qs[s]).expect("valid state"));
        }),
    );
    report(
        "rnea_derivatives",
        min_us(|s| {
            rnea_derivatives(model, &mut data, &qs[s], &vs[s], &acc[s]).expect("valid state");
            black_box(&data.dtau_dq);
        }),
    );
    report(
        "aba_derivatives",
        min_us(|s| {
            aba_derivatives(model, &mut data, &qs[s], &vs[s], &taus[s]).expect("valid state");
            black_box(&data.ddq_dq);
        }),
    );
}

fn main() {
    if let Some(path) = std::env::args().nth(1) {
        match model_from_urdf_file(&path, RootJoint::FreeFlyer) {
            Ok(model) => run("solo12", &model),
            Err(e) => {
                eprintln!("multibody_bench: {path}: {e}");
                std::process::exit(2);
            }
        }
    }
    run("chain30", &chain30());
}
