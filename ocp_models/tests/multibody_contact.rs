//! Contact and impulse dynamics on a four-legged floating tree: the KKT conditions hold, the
//! solution equals a dense solve of the full KKT matrix, the drift makes the constrained frames'
//! accelerations what the Baumgarte law asks (checked by finite differences in time), local and
//! world-aligned rows give the same motion, and bad contact sets are refused by name.

use approx::assert_relative_eq;
use nalgebra::{DMatrix, DVector, Vector3};
use ocp_models::multibody::{
    contact_dynamics, forward_kinematics_vel, frame_velocity, impulse_dynamics, integrate, kinetic_energy, neutral,
    rnea, ContactData, ContactKind, ContactSet, Data, Model, ReferenceFrame, RigidContact, Se3,
};
use rand::{Rng, SeedableRng};

#[path = "support/legged_tree.rs"]
mod legged_tree;
use legged_tree::quadruped_tree;
use rand_chacha::ChaCha8Rng;

fn random_state(model: &Model, rng: &mut ChaCha8Rng) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let q0 = neutral(model);
    let dq: Vec<f64> = (0..model.nv).map(|_| rng.random_range(-0.8..0.8)).collect();
    let mut q = q0.clone();
    integrate(model, &q0, &dq, 1.0, &mut q).unwrap();
    let v = (0..model.nv).map(|_| rng.random_range(-1.0..1.0)).collect();
    let mut tau: Vec<f64> = (0..model.nv).map(|_| rng.random_range(-2.0..2.0)).collect();
    tau[..6].iter_mut().for_each(|t| *t = 0.0);
    (q, v, tau)
}

/// `‖a − b‖∞ ≤ rel·(1 + ‖b‖∞)`: the random states include badly conditioned legs (accelerations
/// in the thousands, KKT condition numbers up to ~1e7), so the comparison is relative to the
/// vector's size, not entry by entry.
fn assert_close(a: &DVector<f64>, b: &DVector<f64>, rel: f64) {
    let err = (a - b).amax();
    assert!(err <= rel * (1.0 + b.amax()), "‖a − b‖∞ = {err:e}, ‖b‖∞ = {:e}\n{a}\n{b}", b.amax());
}

fn contacts(model: &Model, kinds: &[(usize, ContactKind, ReferenceFrame)], gains: (f64, f64)) -> ContactSet {
    let list = kinds
        .iter()
        .map(|&(foot, kind, reference)| RigidContact {
            name: format!("c{foot}"),
            frame: model.frame_id(&format!("foot{foot}")).unwrap(),
            kind,
            reference,
            gains,
            target: Se3::new(
                nalgebra::Rotation3::from_euler_angles(0.1, 0.2, 0.3).into_inner(),
                Vector3::new(0.1, 0.0, -0.3),
            ),
        })
        .collect();
    ContactSet::new(model, list).unwrap()
}

#[test]
fn kkt_conditions_hold_and_match_a_dense_solve() {
    let model = quadruped_tree();
    let mut data = Data::new(&model);
    let mut rng = ChaCha8Rng::seed_from_u64(21);
    use ContactKind::*;
    use ReferenceFrame::*;
    let sets = [
        vec![(0, Point, Local), (1, Point, Local), (2, Point, LocalWorldAligned), (3, Point, Local)],
        vec![(0, Frame, Local), (3, Point, LocalWorldAligned)],
        vec![(1, Frame, LocalWorldAligned), (2, Point, Local)],
    ];
    for kinds in &sets {
        let set = contacts(&model, kinds, (10.0, 3.0));
        let mut cd = ContactData::new(&model, &set);
        for _ in 0..20 {
            let (q, v, tau) = random_state(&model, &mut rng);
            contact_dynamics(&model, &mut data, &set, &mut cd, &q, &v, &tau).unwrap();
            let (a, lam) = (cd.solution.clone(), cd.force.clone());
            let residual = &cd.jacobian * &a + &cd.drift;
            assert!(residual.amax() < 1e-12 * (1.0 + a.amax() + cd.drift.amax()), "J a + a0 = {residual}");
            let id = rnea(&model, &mut data, &q, &v, a.as_slice()).unwrap().clone();
            let expected = DVector::from_column_slice(&tau) + cd.jacobian.transpose() * &lam;
            assert_close(&id, &expected, 1e-11);
            // The full KKT matrix solved densely.
            let (nv, nc) = (model.nv, set.nc());
            let mut k = DMatrix::zeros(nv + nc, nv + nc);
            k.view_mut((0, 0), (nv, nv)).copy_from(&data.mass_matrix);
            k.view_mut((0, nv), (nv, nc)).copy_from(&cd.jacobian.transpose());
            k.view_mut((nv, 0), (nc, nv)).copy_from(&cd.jacobian);
            let mut rhs = DVector::zeros(nv + nc);
            for i in 0..nv {
                rhs[i] = tau[i] - data.nle[i];
            }
            rhs.rows_mut(nv, nc).copy_from(&(-&cd.drift));
            let x = k.lu().solve(&rhs).unwrap();
            assert_close(&x.rows(0, nv).into_owned(), &a, 1e-10);
            assert_close(&(-x.rows(nv, nc)).into_owned(), &lam, 1e-9);
        }
    }
}

/// The world velocity of a foot point (or the local twist of a foot frame) along the trajectory
/// `q(t) = q ⊕ (v t + ½ v̇ t²)`, `v(t) = v + v̇ t`: its central time derivative at t = 0.
fn frame_rate(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    v: &[f64],
    a: &[f64],
    frame: usize,
    rf: ReferenceFrame,
) -> [f64; 6] {
    let h = 1e-5;
    let mut out = [0.0; 6];
    let mut at = |t: f64| {
        let dq: Vec<f64> = v.iter().zip(a).map(|(v, a)| v * t + 0.5 * a * t * t).collect();
        let vt: Vec<f64> = v.iter().zip(a).map(|(v, a)| v + a * t).collect();
        let mut qt = q.to_vec();
        integrate(model, q, &dq, 1.0, &mut qt).unwrap();
        forward_kinematics_vel(model, data, &qt, &vt).unwrap();
        (frame_velocity(model, data, frame, rf).unwrap().to_vector6(), data.o_m_f[frame])
    };
    let (vp, _) = at(h);
    let (vm, _) = at(-h);
    for k in 0..6 {
        out[k] = (vp[k] - vm[k]) / (2.0 * h);
    }
    out
}

#[test]
fn drift_gives_the_baumgarte_acceleration() {
    let model = quadruped_tree();
    let mut data = Data::new(&model);
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let (kp, kd) = (20.0, 4.0);
    for _ in 0..10 {
        let (q, v, tau) = random_state(&model, &mut rng);
        // Point contacts, world-aligned: p̈ = −kp (p − p*) − kd ṗ.
        let set = contacts(
            &model,
            &[
                (0, ContactKind::Point, ReferenceFrame::LocalWorldAligned),
                (2, ContactKind::Point, ReferenceFrame::Local),
            ],
            (kp, kd),
        );
        let mut cd = ContactData::new(&model, &set);
        contact_dynamics(&model, &mut data, &set, &mut cd, &q, &v, &tau).unwrap();
        let a = cd.solution.as_slice().to_vec();
        let c = &set.contacts()[0];
        forward_kinematics_vel(&model, &mut data, &q, &v).unwrap();
        let p = data.o_m_f[c.frame].translation;
        let pdot = frame_velocity(&model, &data, c.frame, ReferenceFrame::LocalWorldAligned).unwrap().linear;
        let rate = frame_rate(&model, &mut data, &q, &v, &a, c.frame, ReferenceFrame::LocalWorldAligned);
        // d/dt of the world-aligned linear velocity of the origin is its classical acceleration.
        let want = -(p - c.target.translation) * kp - pdot * kd;
        assert_relative_eq!(Vector3::new(rate[0], rate[1], rate[2]), want, epsilon = 1e-5);
        // A frame contact without gains keeps its local twist constant.
        let set6 = contacts(&model, &[(1, ContactKind::Frame, ReferenceFrame::Local)], (0.0, 0.0));
        let mut cd6 = ContactData::new(&model, &set6);
        contact_dynamics(&model, &mut data, &set6, &mut cd6, &q, &v, &tau).unwrap();
        let a6 = cd6.solution.as_slice().to_vec();
        let rate = frame_rate(&model, &mut data, &q, &v, &a6, set6.contacts()[0].frame, ReferenceFrame::Local);
        assert!(rate.iter().all(|r| r.abs() < 1e-5), "local twist rate {rate:?}");
    }
}

#[test]
fn local_and_world_aligned_rows_give_the_same_motion() {
    let model = quadruped_tree();
    let mut data = Data::new(&model);
    let mut rng = ChaCha8Rng::seed_from_u64(8);
    for kind in [ContactKind::Point, ContactKind::Frame] {
        let local = contacts(&model, &[(0, kind, ReferenceFrame::Local), (3, kind, ReferenceFrame::Local)], (5.0, 1.0));
        let world = contacts(
            &model,
            &[(0, kind, ReferenceFrame::LocalWorldAligned), (3, kind, ReferenceFrame::LocalWorldAligned)],
            (5.0, 1.0),
        );
        let (mut cl, mut cw) = (ContactData::new(&model, &local), ContactData::new(&model, &world));
        for _ in 0..10 {
            let (q, v, tau) = random_state(&model, &mut rng);
            contact_dynamics(&model, &mut data, &local, &mut cl, &q, &v, &tau).unwrap();
            contact_dynamics(&model, &mut data, &world, &mut cw, &q, &v, &tau).unwrap();
            if kind == ContactKind::Point {
                // Point Baumgarte terms are the same vector in either axes; frame ones are not
                // (log6 and the twist are rotated as a whole), so only points share v̇.
                assert_relative_eq!(cl.solution, cw.solution, epsilon = 1e-9);
            }
            let r = data.o_m_f[local.contacts()[0].frame].rotation;
            let fl = Vector3::new(cl.force[0], cl.force[1], cl.force[2]);
            if kind == ContactKind::Point {
                assert_relative_eq!(r * fl, Vector3::new(cw.force[0], cw.force[1], cw.force[2]), epsilon = 1e-8);
            }
        }
    }
}

#[test]
fn impulses_stop_the_contact_points_and_dissipate() {
    let model = quadruped_tree();
    let mut data = Data::new(&model);
    let mut rng = ChaCha8Rng::seed_from_u64(13);
    let set = contacts(
        &model,
        &[(0, ContactKind::Point, ReferenceFrame::Local), (3, ContactKind::Point, ReferenceFrame::LocalWorldAligned)],
        (0.0, 0.0),
    );
    let mut cd = ContactData::new(&model, &set);
    for e in [0.0, 0.5] {
        for _ in 0..10 {
            let (q, v, _) = random_state(&model, &mut rng);
            impulse_dynamics(&model, &mut data, &set, &mut cd, &q, &v, e).unwrap();
            let vp = cd.solution.clone();
            let jv_minus = &cd.jacobian * DVector::from_column_slice(&v);
            assert_relative_eq!(&cd.jacobian * &vp, -jv_minus * e, epsilon = 1e-10);
            let momentum = &data.mass_matrix * (&vp - DVector::from_column_slice(&v));
            assert_relative_eq!(momentum, cd.jacobian.transpose() * &cd.force, epsilon = 1e-9);
            let before = kinetic_energy(&model, &mut data, &q, &v).unwrap();
            let after = kinetic_energy(&model, &mut data, &q, vp.as_slice()).unwrap();
            assert!(after <= before + 1e-12, "energy rose: {before} -> {after}");
        }
    }
}

#[test]
fn bad_contact_sets_are_refused() {
    let model = quadruped_tree();
    let mut data = Data::new(&model);
    let frame = model.frame_id("foot0").unwrap();
    let c = |name: &str, frame| RigidContact {
        name: name.into(),
        frame,
        kind: ContactKind::Frame,
        reference: ReferenceFrame::Local,
        gains: (0.0, 0.0),
        target: Se3::identity(),
    };
    assert!(ContactSet::new(&model, vec![c("a", 999)]).unwrap_err().to_string().contains("999"));
    assert!(ContactSet::new(&model, vec![c("a", frame), c("a", frame)]).unwrap_err().to_string().contains("`a`"));
    let mut set = ContactSet::new(&model, vec![c("a", frame), c("b", frame)]).unwrap();
    let mut cd = ContactData::new(&model, &set);
    let q = neutral(&model);
    let v = vec![0.0; model.nv];
    let err = contact_dynamics(&model, &mut data, &set, &mut cd, &q, &v, &v).unwrap_err().to_string();
    assert!(err.contains("redundant"), "{err}");
    set.damping = 1e-8;
    contact_dynamics(&model, &mut data, &set, &mut cd, &q, &v, &v).unwrap();
    let other = contacts(&model, &[(0, ContactKind::Point, ReferenceFrame::Local)], (0.0, 0.0));
    assert!(contact_dynamics(&model, &mut data, &other, &mut cd, &q, &v, &v).is_err());
}

/// `(f(k, +h) − f(k, −h)) / 2h` as column `k` of a `rows × cols` matrix.
fn central_differences(cols: usize, rows: usize, h: f64, mut f: impl FnMut(usize, f64) -> Vec<f64>) -> DMatrix<f64> {
    let mut fd = DMatrix::zeros(rows, cols);
    for k in 0..cols {
        let (plus, minus) = (f(k, h), f(k, -h));
        for r in 0..rows {
            fd[(r, k)] = (plus[r] - minus[r]) / (2.0 * h);
        }
    }
    fd
}

/// `q ⊕ step·e_k`.
fn along_tangent(model: &Model, q: &[f64], k: usize, step: f64) -> Vec<f64> {
    let mut dq = vec![0.0; model.nv];
    dq[k] = step;
    let mut out = q.to_vec();
    integrate(model, q, &dq, 1.0, &mut out).unwrap();
    out
}

/// The stacked `[∂v̇; ∂λ]` against central differences, to 1e-5 relative to the block's size.
fn assert_matches_fd(da: &DMatrix<f64>, df: &DMatrix<f64>, fd: &DMatrix<f64>, what: &str) {
    let (nv, nc) = (da.nrows(), df.nrows());
    let mut analytic = DMatrix::zeros(nv + nc, da.ncols());
    analytic.rows_mut(0, nv).copy_from(da);
    analytic.rows_mut(nv, nc).copy_from(df);
    let err = (&analytic - fd).amax();
    let scale = 1.0 + fd.amax();
    assert!(err <= 1e-5 * scale, "{what}: error {err:e}, scale {scale:e}");
}

/// Central differences of `(v̇, λ)` along `q ⊕ δ`, `v + δ`, `τ + δ`, step `h`; the analytic
/// derivatives must agree to `tol·(1 + ‖·‖∞)` with `tol ~ h²·(third derivative)`, here 1e-5
/// for `h = 1e-5` on accelerations of order 10–1000.
#[test]
fn contact_derivatives_match_finite_differences() {
    use ocp_models::multibody::{contact_dynamics_derivatives, ContactDerivatives};
    use ContactKind::*;
    use ReferenceFrame::*;
    let model = quadruped_tree();
    let mut data = Data::new(&model);
    let mut rng = ChaCha8Rng::seed_from_u64(31);
    let nv = model.nv;
    let h = 1e-5;
    let sets = [
        (vec![(0, Point, Local), (1, Point, LocalWorldAligned), (3, Point, Local)], (0.0, 0.0)),
        (vec![(0, Point, Local), (2, Point, LocalWorldAligned)], (30.0, 5.0)),
        (vec![(1, Frame, Local)], (0.0, 0.0)),
        (vec![(1, Frame, Local), (3, Point, LocalWorldAligned)], (15.0, 2.0)),
        (vec![(2, Frame, LocalWorldAligned), (0, Point, LocalWorldAligned)], (0.0, 3.0)),
    ];
    for (kinds, gains) in &sets {
        let set = contacts(&model, kinds, *gains);
        let mut cd = ContactData::new(&model, &set);
        let mut dd = ContactDerivatives::new(&model, &set);
        let nc = set.nc();
        for _ in 0..4 {
            let (q, v, tau) = random_state(&model, &mut rng);
            contact_dynamics_derivatives(&model, &mut data, &set, &mut cd, &mut dd, &q, &v, &tau).unwrap();
            let mut eval = |q: &[f64], v: &[f64], tau: &[f64]| {
                contact_dynamics(&model, &mut data, &set, &mut cd, q, v, tau).unwrap();
                let mut out = cd.solution.as_slice().to_vec();
                out.extend_from_slice(cd.force.as_slice());
                out
            };
            for (which, analytic_a, analytic_f) in
                [(0, &dd.da_dq, &dd.df_dq), (1, &dd.da_dv, &dd.df_dv), (2, &dd.da_dtau, &dd.df_dtau)]
            {
                let fd = central_differences(nv, nv + nc, h, |k, step| {
                    let (mut qq, mut vv, mut tt) = (q.clone(), v.clone(), tau.clone());
                    match which {
                        0 => qq = along_tangent(&model, &q, k, step),
                        1 => vv[k] += step,
                        _ => tt[k] += step,
                    }
                    eval(&qq, &vv, &tt)
                });
                let what = format!("set {kinds:?} gains {gains:?}, wrt {which}");
                assert_matches_fd(analytic_a, analytic_f, &fd, &what);
            }
        }
    }
}

/// Central differences of `(v⁺, Λ)` along `q ⊕ δ` and `v⁻ + δ` (impulse dynamics are smooth in
/// both; same tolerance rule as above).
#[test]
fn impulse_derivatives_match_finite_differences() {
    use ocp_models::multibody::{impulse_dynamics_derivatives, ContactDerivatives};
    use ContactKind::*;
    use ReferenceFrame::*;
    let model = quadruped_tree();
    let mut data = Data::new(&model);
    let mut rng = ChaCha8Rng::seed_from_u64(41);
    let nv = model.nv;
    let h = 1e-5;
    let sets = [
        vec![(0, Point, Local), (3, Point, LocalWorldAligned)],
        vec![(1, Frame, Local), (2, Point, Local)],
        vec![(2, Frame, LocalWorldAligned)],
    ];
    for kinds in &sets {
        let set = contacts(&model, kinds, (0.0, 0.0));
        let mut cd = ContactData::new(&model, &set);
        let mut dd = ContactDerivatives::new(&model, &set);
        let nc = set.nc();
        for e in [0.0, 0.3] {
            for _ in 0..4 {
                let (q, v, _) = random_state(&model, &mut rng);
                impulse_dynamics_derivatives(&model, &mut data, &set, &mut cd, &mut dd, &q, &v, e).unwrap();
                let mut eval = |q: &[f64], v: &[f64]| {
                    impulse_dynamics(&model, &mut data, &set, &mut cd, q, v, e).unwrap();
                    let mut out = cd.solution.as_slice().to_vec();
                    out.extend_from_slice(cd.force.as_slice());
                    out
                };
                for (which, analytic_a, analytic_f) in [(0, &dd.da_dq, &dd.df_dq), (1, &dd.da_dv, &dd.df_dv)] {
                    let fd = central_differences(nv, nv + nc, h, |k, step| {
                        let (mut qq, mut vv) = (q.clone(), v.clone());
                        if which == 0 {
                            qq = along_tangent(&model, &q, k, step);
                        } else {
                            vv[k] += step;
                        }
                        eval(&qq, &vv)
                    });
                    assert_matches_fd(analytic_a, analytic_f, &fd, &format!("impulse {kinds:?} e {e}, wrt {which}"));
                }
            }
        }
    }
}
