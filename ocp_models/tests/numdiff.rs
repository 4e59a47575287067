//! The finite-difference wrapper: agreement with analytic derivatives, checker, terminal use.

mod common;

use common::*;
use ocp_core::{ActionData, ActionModel, CheckOptions};
use ocp_models::{LqrModel, NumDiffActionModel, Pendulum, PendulumParams, Rk4, Unicycle};
use std::sync::Arc;

/// Max error of every block, relative to `1 + |analytic|∞`.
fn compare(a: &ActionData, n: &ActionData, running: bool) -> f64 {
    let rel = |x: &[f64], y: &[f64]| max_diff(x, y) / (1.0 + x.iter().fold(0.0f64, |m, v| m.max(v.abs())));
    let mut e = rel(a.l.lx.as_slice(), n.l.lx.as_slice()).max(rel(a.l.lxx.as_slice(), n.l.lxx.as_slice()));
    if running {
        for (x, y) in [
            (a.fx.as_slice(), n.fx.as_slice()),
            (a.fu.as_slice(), n.fu.as_slice()),
            (a.l.lu.as_slice(), n.l.lu.as_slice()),
            (a.l.lxu.as_slice(), n.l.lxu.as_slice()),
            (a.l.luu.as_slice(), n.l.luu.as_slice()),
        ] {
            e = e.max(rel(x, y));
        }
    }
    e
}

fn agree(inner: Arc<dyn ActionModel>, seed: u64, tol: f64) {
    let nd = NumDiffActionModel::new(inner.clone());
    let mut r = rng(seed);
    for _ in 0..POINTS {
        let x = inner.state().random(&mut r);
        let u = random_vec(&mut r, inner.nu(), 1.0);
        let (a, n) = (eval(inner.as_ref(), x.as_slice(), u.as_slice()), eval(&nd, x.as_slice(), u.as_slice()));
        assert_eq!(a.cost, n.cost);
        assert_eq!(a.xnext, n.xnext);
        let e = compare(&a, &n, true);
        assert!(e < tol, "{}: relative error {e:e}", nd.name());
        let (mut at, mut nt) = (inner.create_data(), nd.create_data());
        inner.calc_terminal(&mut at, x.as_slice());
        inner.calc_diff_terminal(&mut at, x.as_slice());
        nd.calc_terminal(&mut nt, x.as_slice());
        nd.calc_diff_terminal(&mut nt, x.as_slice());
        assert_eq!(at.cost, nt.cost);
        let e = compare(&at, &nt, false);
        assert!(e < tol, "{} (terminal): relative error {e:e}", nd.name());
    }
    // The checker agrees on first derivatives (the numdiff Hessians are themselves
    // differences, too noisy to difference again).
    let opts = CheckOptions { check_hessians: false, ..Default::default() };
    check_running(&nd, seed + 1, 1.0, 1.0, &opts);
    check_terminal(&nd, seed + 2, 1.0, &opts);
}

#[test]
fn numdiff_matches_analytic_lqr() {
    agree(Arc::new(LqrModel::random(6, 3, 1)), 10, 1e-6);
}

#[test]
fn numdiff_matches_analytic_unicycle() {
    agree(Arc::new(Unicycle::new()), 20, 1e-6);
}

#[test]
fn numdiff_matches_analytic_rk4_pendulum() {
    let m = Rk4::new(Arc::new(Pendulum::new(PendulumParams::default()).unwrap()), 0.05).unwrap();
    agree(Arc::new(m), 30, 1e-6);
}

#[test]
fn numdiff_without_hessians_leaves_them_zero_and_names_itself() {
    let nd = NumDiffActionModel::new(Arc::new(Unicycle::new())).without_hessians();
    assert_eq!(nd.name(), "numdiff(unicycle)");
    let d = eval(&nd, &[0.1, 0.2, 0.3], &[0.4, 0.5]);
    assert!(d.l.lxx.iter().chain(d.l.luu.iter()).all(|&v| v == 0.0));
    assert!((d.l.lu[0] - 0.4).abs() < 1e-8);
}
