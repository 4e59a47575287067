//! The tuned step against the reference step on random knots of many sizes and structures, and
//! the fixed-shape kernels against the run-time ones bit for bit.

use super::reference;
use super::*;
use crate::SolverOptions;
use ocp_core::{ActionData, DMatrix, DVector, DataShape};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// How a random knot's Jacobians are laid out.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Structure {
    /// Every entry nonzero.
    Dense,
    /// `Fx = I + a few entries`, `Fu` a quarter nonzero: the sparse products.
    Sparse,
    /// Every other control enters neither the dynamics nor a cross term: the decoupled step.
    Decoupled,
}

fn uniform(rng: &mut ChaCha8Rng, r: usize, c: usize) -> DMatrix<f64> {
    DMatrix::from_fn(r, c, |_, _| rng.random_range(-1.0..1.0))
}

fn spd(rng: &mut ChaCha8Rng, n: usize) -> DMatrix<f64> {
    let g = uniform(rng, n, n);
    DMatrix::identity(n, n) + g.tr_mul(&g) / n as f64
}

/// A strictly convex knot and a next value function.
fn random_knot(ndx: usize, nu: usize, s: Structure, seed: u64) -> (ActionData, DVector<f64>, DMatrix<f64>) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut d = ActionData::with_shape(DataShape { nx: ndx, ndx, nu });
    d.fx = DMatrix::identity(ndx, ndx) * 0.95 + uniform(&mut rng, ndx, ndx) * (0.1 / (ndx as f64).sqrt());
    d.fu = uniform(&mut rng, ndx, nu);
    d.l.lx = uniform(&mut rng, ndx, 1).column(0).into();
    d.l.lu = uniform(&mut rng, nu, 1).column(0).into();
    d.l.lxx = spd(&mut rng, ndx);
    d.l.luu = spd(&mut rng, nu);
    d.l.lxu = uniform(&mut rng, ndx, nu) * (0.1 / ((ndx * nu) as f64).sqrt());
    match s {
        Structure::Dense => {}
        Structure::Sparse => {
            d.fx = DMatrix::identity(ndx, ndx);
            for i in 0..ndx {
                d.fx[(i, (i * 7 + 3) % ndx)] += 0.1;
            }
            d.fu.iter_mut().enumerate().for_each(|(k, v)| *v = if k % 4 == 0 { *v } else { 0.0 });
        }
        Structure::Decoupled => {
            for j in (1..nu).step_by(2) {
                d.fu.column_mut(j).fill(0.0);
                d.l.lxu.column_mut(j).fill(0.0);
                for i in 0..nu {
                    if i != j {
                        d.l.luu[(i, j)] = 0.0;
                        d.l.luu[(j, i)] = 0.0;
                    }
                }
            }
        }
    }
    let vx = uniform(&mut rng, ndx, 1).column(0).into();
    let vxx = spd(&mut rng, ndx);
    (d, vx, vxx)
}

/// The tuned step's outputs.
struct Tuned {
    k: DMatrix<f64>,
    kff: DVector<f64>,
    vx: DVector<f64>,
    vxx: DMatrix<f64>,
    imp: StepImprovement,
}

fn tuned(kernels: &mut KnotKernels, d: &ActionData, vx1: &DVector<f64>, vxx1: &DMatrix<f64>, preg: f64) -> Tuned {
    let (ndx, nu) = (d.l.ndx(), d.l.nu());
    kernels.reserve(ndx, nu);
    let mut f = StageFactor::new(ndx, nu);
    let (mut vx, mut vxx) = (DVector::from_element(ndx, f64::NAN), DMatrix::from_element(ndx, ndx, f64::NAN));
    let (mut k, mut kff) = (DMatrix::from_element(nu, ndx, f64::NAN), DVector::from_element(nu, f64::NAN));
    let next = NextValue { vx: vx1.as_slice(), vxx: vxx1.as_slice() };
    let out = KnotOutput { vx: &mut vx, vxx: &mut vxx, k: &mut k, kff: &mut kff };
    let imp = kernels.backward_step(&mut f, d, None, next, out, preg, &SolverOptions::default()).expect("convex knot");
    Tuned { k, kff, vx, vxx, imp }
}

/// `max |a − b| / max(1, max |b|)`.
fn relative(a: &[f64], b: &[f64]) -> f64 {
    let scale = b.iter().fold(1.0f64, |s, v| s.max(v.abs()));
    a.iter().zip(b).fold(0.0f64, |s, (x, y)| s.max((x - y).abs())) / scale
}

const SHAPES: [(usize, usize); 22] = [
    (4, 2),
    (8, 4),
    (12, 12),
    (20, 12),
    (21, 6),
    (30, 10),
    (36, 12),
    (48, 16),
    (1, 1),
    (3, 1),
    (1, 3),
    (5, 3),
    (7, 5),
    (13, 7),
    (17, 13),
    (3, 17),
    (17, 5),
    (13, 13),
    (7, 1),
    (5, 30),
    (33, 27),
    (20, 6),
];

#[test]
fn the_tuned_step_equals_the_reference_on_random_knots_of_every_size() {
    let preg = 1e-9;
    let mut kernels = KnotKernels::new();
    let mut worst: f64 = 0.0;
    let mut checked = 0;
    for (ndx, nu) in SHAPES {
        for s in [Structure::Dense, Structure::Sparse, Structure::Decoupled] {
            for seed in 0..3 {
                let (d, vx1, vxx1) = random_knot(ndx, nu, s, seed + 100 * ndx as u64 + nu as u64);
                let r = reference::backward_step(&d, &vx1, &vxx1, preg, preg).expect("convex");
                let t = tuned(&mut kernels, &d, &vx1, &vxx1, preg);
                assert_eq!(t.imp.local_shift, 0.0, "({ndx}, {nu}) {s:?}: a convex knot needs no shift");
                for (name, a, b) in [
                    ("K", t.k.as_slice(), r.k.as_slice()),
                    ("k", t.kff.as_slice(), r.kff.as_slice()),
                    ("Vx", t.vx.as_slice(), r.vx.as_slice()),
                    ("Vxx", t.vxx.as_slice(), r.vxx.as_slice()),
                ] {
                    let e = relative(a, b);
                    worst = worst.max(e);
                    assert!(e <= 1e-13, "({ndx}, {nu}) {s:?} seed {seed}: {name} differs by {e:e}");
                }
                let e = (t.imp.qu_k - r.qu_k).abs() / r.qu_k.abs().max(1.0);
                assert!(e <= 1e-13, "({ndx}, {nu}) {s:?}: Qu·k differs by {e:e}");
                assert_eq!(t.imp.k_quu_k, t.imp.qu_k);
                checked += 1;
            }
        }
    }
    assert_eq!(checked, SHAPES.len() * 9);
    eprintln!("{checked} knots, largest relative difference {worst:.2e}");
}

#[test]
fn a_knot_that_is_not_convex_gets_a_local_shift_and_a_convex_value_function() {
    let (mut d, vx1, vxx1) = random_knot(6, 3, Structure::Dense, 7);
    d.l.luu = -DMatrix::identity(3, 3) * 50.0;
    let mut kernels = KnotKernels::new();
    let t = tuned(&mut kernels, &d, &vx1, &vxx1, 1e-9);
    assert!(t.imp.local_shift > 0.0);
    // the step is the reference step with the shift it used
    let r = reference::backward_step(&d, &vx1, &vxx1, 1e-9 + t.imp.local_shift, 1e-9).expect("shifted");
    assert!(relative(t.kff.as_slice(), r.kff.as_slice()) <= 1e-12);
    assert!(relative(t.vxx.as_slice(), r.vxx.as_slice()) <= 1e-12);
}

#[test]
fn fixed_shapes_give_the_run_time_results_bit_for_bit() {
    let Some(shapes) = [
        FixedShape::new::<12, 12>(),
        FixedShape::new::<20, 12>(),
        FixedShape::new::<20, 6>(),
        FixedShape::new::<5, 3>(),
        FixedShape::new::<8, 4>(),
    ]
    .into_iter()
    .collect::<Option<Vec<_>>>() else {
        eprintln!("skipped: this CPU has no AVX2 + FMA (no fixed shapes)");
        return;
    };
    let mut fixed = KnotKernels::new();
    for s in shapes {
        fixed.add_fixed_shape(s);
    }
    let mut run_time = KnotKernels::new();
    for (ndx, nu) in [(12, 12), (20, 12), (5, 3), (8, 4)] {
        for s in [Structure::Dense, Structure::Sparse, Structure::Decoupled] {
            let (d, vx1, vxx1) = random_knot(ndx, nu, s, 5);
            let a = tuned(&mut fixed, &d, &vx1, &vxx1, 1e-9);
            let b = tuned(&mut run_time, &d, &vx1, &vxx1, 1e-9);
            let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(a.k.as_slice()), bits(b.k.as_slice()), "K ({ndx}, {nu}) {s:?}");
            assert_eq!(bits(a.kff.as_slice()), bits(b.kff.as_slice()), "k ({ndx}, {nu}) {s:?}");
            assert_eq!(bits(a.vx.as_slice()), bits(b.vx.as_slice()), "Vx ({ndx}, {nu}) {s:?}");
            assert_eq!(bits(a.vxx.as_slice()), bits(b.vxx.as_slice()), "Vxx ({ndx}, {nu}) {s:?}");
            let (u, dx) = (DVector::from_fn(nu, |i, _| i as f64), DVector::from_fn(ndx, |i, _| (i as f64).sin()));
            let (mut u1, mut u2) = (DVector::zeros(nu), DVector::zeros(nu));
            fixed.control(u1.as_mut_slice(), u.as_slice(), a.kff.as_slice(), a.k.as_slice(), dx.as_slice(), 0.5);
            run_time.control(u2.as_mut_slice(), u.as_slice(), a.kff.as_slice(), a.k.as_slice(), dx.as_slice(), 0.5);
            assert_eq!(bits(u1.as_slice()), bits(u2.as_slice()));
        }
    }
}

#[test]
fn the_forward_and_gap_steps_equal_their_formulas() {
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let kernels = KnotKernels::new();
    for (ndx, nu) in SHAPES {
        let k = uniform(&mut rng, nu, ndx);
        let kff: DVector<f64> = uniform(&mut rng, nu, 1).column(0).into();
        let us: DVector<f64> = uniform(&mut rng, nu, 1).column(0).into();
        let dx: DVector<f64> = uniform(&mut rng, ndx, 1).column(0).into();
        let mut u = DVector::zeros(nu);
        kernels.control(u.as_mut_slice(), us.as_slice(), kff.as_slice(), k.as_slice(), dx.as_slice(), 0.25);
        let r = reference::control(&us, &kff, &k, &dx, 0.25);
        assert!(relative(u.as_slice(), r.as_slice()) <= 1e-14, "control ({ndx}, {nu})");
        let vxx = spd(&mut rng, ndx);
        let gap: DVector<f64> = uniform(&mut rng, ndx, 1).column(0).into();
        let mut vx: DVector<f64> = uniform(&mut rng, ndx, 1).column(0).into();
        let want = &vx + &vxx * &gap;
        let mut scratch = DVector::zeros(ndx);
        let (vf, fvf) = kernels.gap_terms(&mut vx, &vxx, &gap, &mut scratch);
        assert!(relative(vx.as_slice(), want.as_slice()) <= 1e-14);
        assert!((vf - want.dot(&gap)).abs() <= 1e-12 * (1.0 + vf.abs()));
        assert!((fvf - gap.dot(&(&vxx * &gap))).abs() <= 1e-12 * (1.0 + fvf.abs()));
    }
}

/// `finite2` on scalars (up to 16 entries) and on registers (beyond): true on finite entries
/// (±0 included), false with one NaN, +∞ or −∞ at any position of either slice.
#[test]
fn finite2_finds_every_non_finite_entry_at_every_length() {
    for (na, nb) in [(0, 0), (1, 0), (0, 3), (3, 9), (7, 9), (9, 8), (16, 0), (0, 17), (20, 13), (36, 40)] {
        let a: Vec<f64> = (0..na).map(|i| if i == 0 { -0.0 } else { i as f64 * -1.5e300 }).collect();
        let b: Vec<f64> = (0..nb).map(|i| i as f64 * 0.25).collect();
        assert!(super::finite2(&a, &b), "{na} {nb}");
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            for k in 0..na + nb {
                let (mut a, mut b) = (a.clone(), b.clone());
                if k < na {
                    a[k] = bad;
                } else {
                    b[k - na] = bad;
                }
                assert!(!super::finite2(&a, &b), "{na} {nb} {k} {bad}");
            }
        }
    }
}
