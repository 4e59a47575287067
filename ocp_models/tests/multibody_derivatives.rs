//! ABA, M⁻¹ and the analytic derivatives of RNEA, ABA and the frame kinematics, at random states of
//! four trees (each with a fixed and a floating root): the arm of `multibody_tree.rs` (revolute and
//! prismatic joints, a joint on a frame), a branching tree with revolute and prismatic joints added
//! breadth-first (subtrees not contiguous in `v`), a Solo-12-like quadruped (4 legs × HAA, HFE, KFE)
//! and a 7-dof chain.
//!
//! Identities: ABA = CRBA + Cholesky, RNEA(q, v, ABA(q, v, τ)) = τ, M⁻¹·M = I, ∂v̇/∂τ = M⁻¹,
//! ∂τ/∂v̇ = M. Derivatives against central finite differences on the tangent space (`q ⊕ ±h e_k` by
//! `integrate`, `h = 1e-6`). Each test prints the largest error it observed (`--nocapture`).

use nalgebra::{DMatrix, DVector, Matrix3, Vector3};
use ocp_models::multibody::{
    aba, aba_derivatives, crba, forward_dynamics, forward_kinematics, forward_kinematics_acc, forward_kinematics_vel,
    frame_acceleration, frame_acceleration_derivatives, frame_classical_acceleration,
    frame_classical_acceleration_derivatives, frame_jacobian, frame_velocity, frame_velocity_derivatives, integrate,
    kinematics_derivatives, minverse, neutral, rnea, rnea_derivatives, Data, JointLimits, JointSpec, JointType, Model,
    ModelBuilder, Motion, ReferenceFrame, Se3, SpatialInertia,
};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

#[global_allocator]
static GLOBAL: ocp_core::alloc_count::CountingAllocator = ocp_core::alloc_count::CountingAllocator;

/// Finite-difference step on the tangent space.
const H: f64 = 1e-6;
/// Tolerance of a derivative against central differences, relative to `max(1, max|FD|)`: the
/// truncation error is `O(h²·|f'''|) ≈ 1e-12` and the round-off `O(ε·|f|/h) ≈ 1e-10·|f|`, so `1e-6`
/// leaves four orders of margin on either while any wrong term (of the size of the entries) fails.
/// (Observed: h = 1e-5 divides the error by 10 and h = 1e-4 multiplies it by 10, so at h = 1e-6 the
/// residual is round-off.)
const FD_TOL: f64 = 1e-6;
/// The same for forward dynamics, whose round-off is amplified by `cond(M)` (up to ~1e3 for these
/// trees, with accelerations up to ~2e3): one order more.
const FD_TOL_ABA: f64 = 1e-5;
/// Tolerance of the exact identities (ABA = CRBA + Cholesky, RNEA∘ABA = id, M⁻¹M = I), relative to
/// `max(1, max|x|)`.
const ID_TOL: f64 = 1e-12;
/// Random states per model and root.
const STATES: usize = 20;

fn link(mass: f64, com: [f64; 3]) -> SpatialInertia {
    let i = Matrix3::new(0.02, 0.001, 0.0, 0.001, 0.03, 0.002, 0.0, 0.002, 0.025) * mass;
    SpatialInertia::new(mass, Vector3::from(com), i).unwrap()
}

fn builder(name: &str, fixed: bool, root: SpatialInertia) -> ModelBuilder {
    if fixed {
        ModelBuilder::fixed_base(name, "base", root)
    } else {
        ModelBuilder::new(name, "base", root)
    }
}

fn joint<'a>(
    name: &'a str,
    parent: &'a str,
    placement: Se3,
    joint: JointType,
    inertia: SpatialInertia,
) -> JointSpec<'a> {
    JointSpec { joint_name: name, body_name: name, parent, placement, joint, inertia, limits: JointLimits::UNBOUNDED }
}

fn rev(x: f64, y: f64, z: f64) -> JointType {
    JointType::Revolute { axis: Vector3::new(x, y, z) }
}

fn pri(x: f64, y: f64, z: f64) -> JointType {
    JointType::Prismatic { axis: Vector3::new(x, y, z) }
}

/// root → revolute z → prismatic (1, 0.5, 0) → revolute y on a frame of the prismatic body → tool.
fn arm(fixed: bool) -> Model {
    let mut b = builder("arm", fixed, link(2.0, [0.0, 0.0, 0.05]));
    let rot = nalgebra::Rotation3::from_euler_angles(0.3, -0.2, 0.1).into_inner();
    b.add_joint(joint(
        "j1",
        "base",
        Se3::new(rot, Vector3::new(0.0, 0.1, 0.2)),
        rev(0., 0., 1.),
        link(1.0, [0.1, 0.0, 0.02]),
    ))
    .unwrap();
    b.add_joint(joint(
        "slide",
        "j1",
        Se3::from_translation(Vector3::new(0.3, 0.0, 0.0)),
        pri(1., 0.5, 0.),
        link(0.7, [0.05, 0.01, 0.0]),
    ))
    .unwrap();
    b.add_frame("mount", "slide", Se3::new(rot.transpose(), Vector3::new(0.1, 0.0, 0.05))).unwrap();
    b.add_joint(joint(
        "j3",
        "mount",
        Se3::from_translation(Vector3::new(0.0, 0.0, 0.1)),
        rev(0., 1., 0.),
        link(0.4, [0.0, 0.0, -0.1]),
    ))
    .unwrap();
    b.add_frame("tool", "j3", Se3::from_translation(Vector3::new(0.02, 0.0, -0.2))).unwrap();
    b.build()
}

/// Two branches from the root, added breadth-first: a (rev z), b (pri x), a2 (pri y, on a), b2 (rev
/// x, on b), a3 (rev (1, 1, 1), on a), a4 (pri (0, 1, 1), on a2), with a tool frame on a4.
fn branching(fixed: bool) -> Model {
    let mut b = builder("branching", fixed, link(1.5, [0.02, -0.01, 0.03]));
    let r1 = nalgebra::Rotation3::from_euler_angles(-0.4, 0.25, 0.7).into_inner();
    let r2 = nalgebra::Rotation3::from_euler_angles(0.1, 0.5, -0.3).into_inner();
    let t = |x, y, z| Se3::from_translation(Vector3::new(x, y, z));
    b.add_joint(joint(
        "a",
        "base",
        Se3::new(r1, Vector3::new(0.1, 0.2, 0.0)),
        rev(0., 0., 1.),
        link(0.8, [0.1, 0.0, 0.0]),
    ))
    .unwrap();
    b.add_joint(joint("b", "base", t(-0.2, 0.0, 0.1), pri(1., 0., 0.), link(0.6, [0.0, 0.05, 0.0]))).unwrap();
    b.add_joint(joint(
        "a2",
        "a",
        Se3::new(r2, Vector3::new(0.25, 0.0, 0.0)),
        pri(0., 1., 0.),
        link(0.5, [0.0, 0.1, 0.02]),
    ))
    .unwrap();
    b.add_joint(joint("b2", "b", t(0.0, 0.15, 0.0), rev(1., 0., 0.), link(0.4, [0.0, 0.0, -0.12]))).unwrap();
    b.add_joint(joint("a3", "a", t(0.0, -0.1, 0.05), rev(1., 1., 1.), link(0.3, [0.03, 0.03, 0.0]))).unwrap();
    b.add_joint(joint("a4", "a2", t(0.0, 0.2, 0.0), pri(0., 1., 1.), link(0.2, [0.0, 0.0, 0.05]))).unwrap();
    b.add_frame("tool", "a4", Se3::new(r2.transpose(), Vector3::new(0.05, -0.02, 0.1))).unwrap();
    b.build()
}

/// Solo-12's topology and geometry: HAA (x) at (±0.1946, ±0.0875, 0), HFE (y) at (0, ±0.014, 0),
/// KFE (y) at (0, ±0.03745, −0.16), foot frames at (0, ±0.008, −0.16); legs FL, FR, HL, HR.
fn quadruped(fixed: bool) -> Model {
    let mut b = builder("quadruped", fixed, link(1.16, [0.0, 0.0, 0.0]));
    for (leg, name) in ["FL", "FR", "HL", "HR"].iter().enumerate() {
        let sx = if leg < 2 { 1.0 } else { -1.0 };
        let sy = if leg % 2 == 0 { 1.0 } else { -1.0 };
        let (haa, hfe, kfe, foot) =
            (format!("{name}_HAA"), format!("{name}_HFE"), format!("{name}_KFE"), format!("{name}_FOOT"));
        let t = |x: f64, y: f64, z: f64| Se3::from_translation(Vector3::new(x, y * sy, z));
        b.add_joint(joint(
            &haa,
            "base",
            t(0.1946 * sx, 0.0875, 0.0),
            rev(1., 0., 0.),
            link(0.1485, [-0.0787 * sx, 0.01 * sy, 0.0]),
        ))
        .unwrap();
        b.add_joint(joint(&hfe, &haa, t(0.0, 0.014, 0.0), rev(0., 1., 0.), link(0.1485, [0.0, 0.0194 * sy, -0.0787])))
            .unwrap();
        b.add_joint(joint(
            &kfe,
            &hfe,
            t(0.0, 0.03745, -0.16),
            rev(0., 1., 0.),
            link(0.0376, [0.0, 0.0079 * sy, -0.0893]),
        ))
        .unwrap();
        b.add_frame(&foot, &kfe, t(0.0, 0.008, -0.16)).unwrap();
    }
    b.build()
}

/// Seven revolute joints with axes cycling z, y, x, 0.2 m apart along z, and a tool frame.
fn chain(fixed: bool) -> Model {
    let mut b = builder("chain", fixed, link(1.0, [0.0, 0.0, 0.05]));
    let names = ["c0", "c1", "c2", "c3", "c4", "c5", "c6"];
    let axes = [rev(0., 0., 1.), rev(0., 1., 0.), rev(1., 0., 0.)];
    let mut parent = "base";
    for (k, name) in names.iter().enumerate() {
        let p = Se3::from_translation(Vector3::new(0.0, 0.0, 0.2));
        b.add_joint(joint(name, parent, p, axes[k % 3], link(0.5, [0.0, 0.02, 0.1]))).unwrap();
        parent = name;
    }
    b.add_frame("tool", "c6", Se3::from_translation(Vector3::new(0.0, 0.05, 0.2))).unwrap();
    b.build()
}

fn models() -> Vec<Model> {
    let mut out = Vec::new();
    for fixed in [true, false] {
        out.extend([arm(fixed), branching(fixed), quadruped(fixed), chain(fixed)]);
    }
    out
}

fn random_vec(n: usize, scale: f64, rng: &mut ChaCha8Rng) -> Vec<f64> {
    (0..n).map(|_| rng.random_range(-scale..scale)).collect()
}

/// `q = neutral ⊕ δ` with `δ` uniform in `[−1, 1]^nv` (random base placement and joints), and `v`,
/// `a` uniform in `[−1, 1]^nv`.
fn random_state(model: &Model, rng: &mut ChaCha8Rng) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let q0 = neutral(model);
    let mut q = q0.clone();
    integrate(model, &q0, &random_vec(model.nv, 1.0, rng), 1.0, &mut q).unwrap();
    (q, random_vec(model.nv, 1.0, rng), random_vec(model.nv, 1.0, rng))
}

/// `max|a − b| / max(1, max|b|)`.
fn rel_err(a: &DMatrix<f64>, b: &DMatrix<f64>) -> f64 {
    assert_eq!(a.shape(), b.shape());
    (a - b).amax() / b.amax().max(1.0)
}

fn col(x: &DVector<f64>) -> DMatrix<f64> {
    DMatrix::from_column_slice(x.len(), 1, x.as_slice())
}

/// Central differences of `f` along `q ⊕ ±h e_k`, one column per tangent direction.
fn fd_q(model: &Model, q: &[f64], mut f: impl FnMut(&[f64]) -> DVector<f64>) -> DMatrix<f64> {
    let mut out: Option<DMatrix<f64>> = None;
    let (mut qp, mut qm) = (q.to_vec(), q.to_vec());
    for k in 0..model.nv {
        let mut d = vec![0.0; model.nv];
        d[k] = H;
        integrate(model, q, &d, 1.0, &mut qp).unwrap();
        integrate(model, q, &d, -1.0, &mut qm).unwrap();
        let c = (f(&qp) - f(&qm)) / (2.0 * H);
        out.get_or_insert_with(|| DMatrix::zeros(c.len(), model.nv)).set_column(k, &c);
    }
    out.unwrap()
}

/// Central differences of `f` along `x ± h e_k`.
fn fd_x(x: &[f64], mut f: impl FnMut(&[f64]) -> DVector<f64>) -> DMatrix<f64> {
    let mut out: Option<DMatrix<f64>> = None;
    for k in 0..x.len() {
        let (mut xp, mut xm) = (x.to_vec(), x.to_vec());
        xp[k] += H;
        xm[k] -= H;
        let c = (f(&xp) - f(&xm)) / (2.0 * H);
        out.get_or_insert_with(|| DMatrix::zeros(c.len(), x.len())).set_column(k, &c);
    }
    out.unwrap()
}

/// Largest error per named check, printed at the end of a test.
#[derive(Default)]
struct Worst(Vec<(&'static str, f64)>);

impl Worst {
    fn check(&mut self, what: &'static str, err: f64, tol: f64, model: &Model) {
        assert!(err <= tol, "{} ({}): error {err:e} > {tol:e}", what, model.name);
        match self.0.iter_mut().find(|(w, _)| *w == what) {
            Some((_, e)) => *e = e.max(err),
            None => self.0.push((what, err)),
        }
    }
    fn print(&self, test: &str) {
        for (what, e) in &self.0 {
            eprintln!("{test}: max {what} = {e:.2e}");
        }
    }
}

fn root_name(m: &Model) -> &'static str {
    if m.has_floating_base() {
        "floating"
    } else {
        "fixed"
    }
}

#[test]
fn aba_agrees_with_crba_cholesky_and_inverts_rnea() {
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let mut worst = Worst::default();
    for model in models() {
        let mut data = Data::new(&model);
        for _ in 0..STATES {
            let (q, v, _) = random_state(&model, &mut rng);
            let tau = random_vec(model.nv, 2.0, &mut rng);
            let a = col(aba(&model, &mut data, &q, &v, &tau).unwrap());
            let reference = col(forward_dynamics(&model, &mut data, &q, &v, &tau).unwrap());
            worst.check("|ABA - CRBA+Cholesky| (rel)", rel_err(&a, &reference), ID_TOL, &model);
            let back = col(rnea(&model, &mut data, &q, &v, a.as_slice()).unwrap());
            worst.check(
                "|RNEA(q, v, ABA(q, v, tau)) - tau| (rel)",
                rel_err(&back, &col(&DVector::from_vec(tau))),
                ID_TOL,
                &model,
            );
            let m = crba(&model, &mut data, &q).unwrap().clone();
            let minv = minverse(&model, &mut data, &q).unwrap().clone();
            let eye = DMatrix::identity(model.nv, model.nv);
            worst.check("|Minv M - I|", rel_err(&(&minv * &m), &eye), ID_TOL, &model);
            worst.check("|Minv - Minv^T| (rel)", rel_err(&minv, &minv.transpose()), ID_TOL, &model);
        }
        eprintln!("checked {} ({}, nv = {})", model.name, root_name(&model), model.nv);
    }
    worst.print("aba");
}

#[test]
fn rnea_derivatives_match_finite_differences() {
    let mut rng = ChaCha8Rng::seed_from_u64(2);
    let mut worst = Worst::default();
    for model in models() {
        let mut data = Data::new(&model);
        let mut fd_data = Data::new(&model);
        for _ in 0..STATES {
            let (q, v, a) = random_state(&model, &mut rng);
            rnea_derivatives(&model, &mut data, &q, &v, &a).unwrap();
            let tau = col(rnea(&model, &mut fd_data, &q, &v, &a).unwrap());
            worst.check("|tau - RNEA| (rel)", rel_err(&col(&data.tau), &tau), ID_TOL, &model);
            let m = crba(&model, &mut fd_data, &q).unwrap().clone();
            worst.check("|dtau/da - CRBA| (rel)", rel_err(&data.mass_matrix, &m), ID_TOL, &model);
            let dq = fd_q(&model, &q, |qq| rnea(&model, &mut fd_data, qq, &v, &a).unwrap().clone());
            worst.check("|dtau/dq - FD| (rel)", rel_err(&data.dtau_dq, &dq), FD_TOL, &model);
            let dv = fd_x(&v, |vv| rnea(&model, &mut fd_data, &q, vv, &a).unwrap().clone());
            worst.check("|dtau/dv - FD| (rel)", rel_err(&data.dtau_dv, &dv), FD_TOL, &model);
        }
    }
    worst.print("rnea_derivatives");
}

#[test]
fn aba_derivatives_match_finite_differences_and_minverse() {
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let mut worst = Worst::default();
    for model in models() {
        let mut data = Data::new(&model);
        let mut fd_data = Data::new(&model);
        for _ in 0..STATES {
            let (q, v, _) = random_state(&model, &mut rng);
            let tau = random_vec(model.nv, 2.0, &mut rng);
            aba_derivatives(&model, &mut data, &q, &v, &tau).unwrap();
            let a = col(aba(&model, &mut fd_data, &q, &v, &tau).unwrap());
            worst.check("|ddq - ABA|", rel_err(&col(&data.ddq), &a), 0.0, &model);
            let minv = minverse(&model, &mut fd_data, &q).unwrap().clone();
            worst.check("|da/dtau - Minv| (rel)", rel_err(&data.minv, &minv), ID_TOL, &model);
            let dq = fd_q(&model, &q, |qq| aba(&model, &mut fd_data, qq, &v, &tau).unwrap().clone());
            worst.check("|da/dq - FD| (rel)", rel_err(&data.ddq_dq, &dq), FD_TOL_ABA, &model);
            let dv = fd_x(&v, |vv| aba(&model, &mut fd_data, &q, vv, &tau).unwrap().clone());
            worst.check("|da/dv - FD| (rel)", rel_err(&data.ddq_dv, &dv), FD_TOL_ABA, &model);
            let dt = fd_x(&tau, |tt| aba(&model, &mut fd_data, &q, &v, tt).unwrap().clone());
            worst.check("|da/dtau - FD| (rel)", rel_err(&data.minv, &dt), FD_TOL_ABA, &model);
        }
    }
    worst.print("aba_derivatives");
}

fn stack(m: &Motion) -> DVector<f64> {
    DVector::from_column_slice(m.to_vector6().as_slice())
}

/// The three frame quantities at `(q, v, a)`: twist, spatial and classical accelerations.
fn frame_values(
    model: &Model,
    data: &mut Data,
    f: usize,
    rf: ReferenceFrame,
    q: &[f64],
    v: &[f64],
    a: &[f64],
) -> [DVector<f64>; 3] {
    forward_kinematics_acc(model, data, q, v, a).unwrap();
    [
        stack(&frame_velocity(model, data, f, rf).unwrap()),
        stack(&frame_acceleration(model, data, f, rf).unwrap()),
        stack(&frame_classical_acceleration(model, data, f, rf).unwrap()),
    ]
}

#[test]
fn frame_derivatives_match_finite_differences() {
    let mut rng = ChaCha8Rng::seed_from_u64(4);
    let mut worst = Worst::default();
    for model in models() {
        let mut data = Data::new(&model);
        let mut fd_data = Data::new(&model);
        let z = || DMatrix::zeros(6, model.nv);
        let (mut vq, mut vv, mut aq, mut av, mut aa) = (z(), z(), z(), z(), z());
        let (mut cq, mut cv, mut ca, mut vq2, mut vv2) = (z(), z(), z(), z(), z());
        let frames: Vec<usize> =
            (0..model.frames.len()).filter(|&f| f % 3 == 0 || f + 1 == model.frames.len()).collect();
        for _ in 0..STATES {
            let (q, v, a) = random_state(&model, &mut rng);
            kinematics_derivatives(&model, &mut data, &q, &v, &a).unwrap();
            for &f in &frames {
                for rf in [ReferenceFrame::Local, ReferenceFrame::LocalWorldAligned] {
                    frame_velocity_derivatives(&model, &data, f, rf, &mut vq2, &mut vv2).unwrap();
                    frame_acceleration_derivatives(&model, &data, f, rf, &mut vq, &mut aq, &mut av, &mut aa).unwrap();
                    frame_classical_acceleration_derivatives(&model, &data, f, rf, &mut cq, &mut cv, &mut ca).unwrap();
                    assert_eq!((&vq, &vv2), (&vq2, &aa), "velocity derivatives differ between the two calls");
                    vv.copy_from(&vv2);
                    let mut pick = |i: usize, qq: &[f64], vv: &[f64], a2: &[f64]| {
                        frame_values(&model, &mut fd_data, f, rf, qq, vv, a2)[i].clone()
                    };
                    let fq: Vec<_> = (0..3).map(|i| fd_q(&model, &q, |qq| pick(i, qq, &v, &a))).collect();
                    let fv: Vec<_> = (0..3).map(|i| fd_x(&v, |x| pick(i, &q, x, &a))).collect();
                    let fa: Vec<_> = (1..3).map(|i| fd_x(&a, |x| pick(i, &q, &v, x))).collect();
                    worst.check("|dv_f/dq - FD| (rel)", rel_err(&vq, &fq[0]), FD_TOL, &model);
                    worst.check("|dv_f/dv - FD| (rel)", rel_err(&vv, &fv[0]), FD_TOL, &model);
                    worst.check("|da_f/dq - FD| (rel)", rel_err(&aq, &fq[1]), FD_TOL, &model);
                    worst.check("|da_f/dv - FD| (rel)", rel_err(&av, &fv[1]), FD_TOL, &model);
                    worst.check("|da_f/da - FD| (rel)", rel_err(&aa, &fa[0]), FD_TOL, &model);
                    worst.check("|dacl_f/dq - FD| (rel)", rel_err(&cq, &fq[2]), FD_TOL, &model);
                    worst.check("|dacl_f/dv - FD| (rel)", rel_err(&cv, &fv[2]), FD_TOL, &model);
                    worst.check("|dacl_f/da - FD| (rel)", rel_err(&ca, &fa[1]), FD_TOL, &model);
                    forward_kinematics(&model, &mut fd_data, &q).unwrap();
                    let j = frame_jacobian(&model, &fd_data, f, rf).unwrap();
                    worst.check("|dv_f/dv - J|", rel_err(&vv, &j), 1e-14, &model);
                }
            }
        }
    }
    worst.print("frame_derivatives");
}

#[test]
fn base_columns_of_dtau_dq_vanish_without_gravity() {
    // Moving the whole robot leaves its body-frame motion unchanged: only gravity sees the base.
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    for mut model in [quadruped(false), branching(false)] {
        model.gravity = Vector3::zeros();
        let mut data = Data::new(&model);
        for _ in 0..STATES {
            let (q, v, a) = random_state(&model, &mut rng);
            rnea_derivatives(&model, &mut data, &q, &v, &a).unwrap();
            let base = data.dtau_dq.columns(0, 6).amax();
            assert!(base < 1e-12 * data.dtau_dq.amax().max(1.0), "{}: base columns {base:e}", model.name);
        }
    }
}

#[test]
fn algorithms_do_not_allocate_and_check_sizes() {
    use ocp_core::alloc_count::allocations_in;
    let mut rng = ChaCha8Rng::seed_from_u64(6);
    for model in models() {
        let mut data = Data::new(&model);
        let (q, v, a) = random_state(&model, &mut rng);
        let z = || DMatrix::zeros(6, model.nv);
        let (mut m1, mut m2, mut m3, mut m4) = (z(), z(), z(), z());
        let f = model.frames.len() - 1;
        let rf = ReferenceFrame::LocalWorldAligned;
        let n = allocations_in(|| {
            aba(&model, &mut data, &q, &v, &a).unwrap();
            minverse(&model, &mut data, &q).unwrap();
            rnea_derivatives(&model, &mut data, &q, &v, &a).unwrap();
            aba_derivatives(&model, &mut data, &q, &v, &a).unwrap();
            kinematics_derivatives(&model, &mut data, &q, &v, &a).unwrap();
            frame_velocity_derivatives(&model, &data, f, rf, &mut m1, &mut m2).unwrap();
            frame_acceleration_derivatives(&model, &data, f, rf, &mut m1, &mut m2, &mut m3, &mut m4).unwrap();
            frame_classical_acceleration_derivatives(&model, &data, f, rf, &mut m1, &mut m2, &mut m3).unwrap();
        });
        assert_eq!(n, 0, "{} allocated {n} times", model.name);
        let short = vec![0.0; model.nv - 1];
        assert!(aba(&model, &mut data, &q, &v, &short).is_err());
        assert!(rnea_derivatives(&model, &mut data, &q, &short, &a).is_err());
        assert!(aba_derivatives(&model, &mut data, &q, &v, &short).is_err());
        let mut bad = DMatrix::zeros(6, model.nv + 1);
        assert!(frame_velocity_derivatives(&model, &data, f, rf, &mut bad, &mut m2).is_err());
        assert!(frame_velocity_derivatives(&model, &data, model.frames.len(), rf, &mut m1, &mut m2).is_err());
    }
    assert!(allocations_in(|| drop(std::hint::black_box(vec![1.0f64; 4]))) > 0, "the counter counts");
}

#[test]
fn velocity_derivative_call_matches_forward_kinematics_vel_values() {
    // kinematics_derivatives leaves the same body twists as forward_kinematics_vel.
    let model = quadruped(false);
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let (q, v, a) = random_state(&model, &mut rng);
    let mut d1 = Data::new(&model);
    let mut d2 = Data::new(&model);
    kinematics_derivatives(&model, &mut d1, &q, &v, &a).unwrap();
    forward_kinematics_vel(&model, &mut d2, &q, &v).unwrap();
    assert_eq!(d1.v, d2.v);
    assert_eq!(d1.o_m_f, d2.o_m_f);
}

#[test]
fn algorithms_leave_the_frame_placements_of_forward_kinematics() {
    // Callers (e.g. the contact derivatives) read `data.o_m_f` after these algorithms.
    let model = quadruped(false);
    let mut rng = ChaCha8Rng::seed_from_u64(8);
    let (q, v, a) = random_state(&model, &mut rng);
    let mut reference = Data::new(&model);
    forward_kinematics(&model, &mut reference, &q).unwrap();
    let (q0, _, _) = random_state(&model, &mut rng);
    let mut data = Data::new(&model);
    let fresh = |data: &mut Data| forward_kinematics(&model, data, &q0).unwrap();
    fresh(&mut data);
    aba(&model, &mut data, &q, &v, &a).unwrap();
    assert_eq!(data.o_m_f, reference.o_m_f, "aba");
    fresh(&mut data);
    minverse(&model, &mut data, &q).unwrap();
    assert_eq!(data.o_m_f, reference.o_m_f, "minverse");
    fresh(&mut data);
    rnea_derivatives(&model, &mut data, &q, &v, &a).unwrap();
    assert_eq!(data.o_m_f, reference.o_m_f, "rnea_derivatives");
    fresh(&mut data);
    aba_derivatives(&model, &mut data, &q, &v, &a).unwrap();
    assert_eq!(data.o_m_f, reference.o_m_f, "aba_derivatives");
}
