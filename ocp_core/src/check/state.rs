//! Finite-difference and identity checks of a state manifold.

use super::{BlockReport, CheckOptions, CheckReport};
use crate::error::{check_len, Location, Result};
use crate::linalg::{mview_mut, Argument, AssignOp, DMatrix};
use crate::state::StateManifold;

fn inf_norm(v: &[f64]) -> f64 {
    v.iter().fold(0.0, |m, a| m.max(a.abs()))
}

/// Round-off tolerance of the exact identities (no finite differences involved).
const IDENTITY_TOL: f64 = 1e6 * f64::EPSILON;

/// Checks a manifold at points `x0`, `x1` and tangent vector `dx`:
/// - `Jdiff/x0`, `Jdiff/x1`, `Jintegrate/x`, `Jintegrate/dx` against central differences;
/// - `Jdiff` and `Jintegrate` asked for both Jacobians at once equal the single ones;
/// - `Jintegrate_transport` equals the product with the explicit Jacobian, for both arguments;
/// - `integrate(x0, diff(x0, x1)) = x1` (measured as `x1 ⊖ ·`), `diff(x0, integrate(x0, dx)) = dx`;
/// - `J_int,dx(x0, dx) · J_diff,x1(x0, x0 ⊕ dx) = I` (the two are inverses).
pub fn check_state(
    state: &dyn StateManifold,
    x0: &[f64],
    x1: &[f64],
    dx: &[f64],
    opt: &CheckOptions,
) -> Result<CheckReport> {
    let (nx, n) = (state.nx(), state.ndx());
    let loc = Location::Item("the state check");
    check_len("x0", loc.clone(), x0, nx)?;
    check_len("x1", loc.clone(), x1, nx)?;
    check_len("dx", loc, dx, n)?;
    let mut blocks = Vec::new();
    let h = opt.step * inf_norm(x0).max(inf_norm(x1)).max(1.0);
    let (jd0, jd1) = state.jdiff_mats(x0, x1);
    let (ji0, ji1) = state.jintegrate_mats(x0, dx);
    let y = state.integrate_vec(x0, dx);

    let mut e = vec![0.0; n];
    let (mut xp, mut xm, mut yp, mut ym) = (vec![0.0; nx], vec![0.0; nx], vec![0.0; nx], vec![0.0; nx]);
    let (mut tp, mut tm) = (vec![0.0; n], vec![0.0; n]);
    let mut fd = [DMatrix::zeros(n, n), DMatrix::zeros(n, n), DMatrix::zeros(n, n), DMatrix::zeros(n, n)];
    for j in 0..n {
        for (sign, xs, ys, ts) in [(1.0, &mut xp, &mut yp, &mut tp), (-1.0, &mut xm, &mut ym, &mut tm)] {
            e.iter_mut().for_each(|a| *a = 0.0);
            e[j] = sign * h;
            state.integrate(x0, &e, xs);
            state.diff(xs, x1, ts);
            let _ = ys;
        }
        for i in 0..n {
            fd[0][(i, j)] = (tp[i] - tm[i]) / (2.0 * h);
        }
        for (sign, xs, ts) in [(1.0, &mut xp, &mut tp), (-1.0, &mut xm, &mut tm)] {
            e.iter_mut().for_each(|a| *a = 0.0);
            e[j] = sign * h;
            state.integrate(x1, &e, xs);
            state.diff(x0, xs, ts);
        }
        for i in 0..n {
            fd[1][(i, j)] = (tp[i] - tm[i]) / (2.0 * h);
        }
        for (sign, xs, ys, ts) in [(1.0, &mut xp, &mut yp, &mut tp), (-1.0, &mut xm, &mut ym, &mut tm)] {
            e.iter_mut().for_each(|a| *a = 0.0);
            e[j] = sign * h;
            state.integrate(x0, &e, xs);
            state.integrate(xs, dx, ys);
            state.diff(y.as_slice(), ys, ts);
        }
        for i in 0..n {
            fd[2][(i, j)] = (tp[i] - tm[i]) / (2.0 * h);
        }
        for (sign, ys, ts) in [(1.0, &mut yp, &mut tp), (-1.0, &mut ym, &mut tm)] {
            e.copy_from_slice(dx);
            e[j] += sign * h;
            state.integrate(x0, &e, ys);
            state.diff(y.as_slice(), ys, ts);
        }
        for i in 0..n {
            fd[3][(i, j)] = (tp[i] - tm[i]) / (2.0 * h);
        }
    }
    let f_scale = inf_norm(x0).max(inf_norm(x1)).max(inf_norm(y.as_slice()));
    for (name, a, num) in [
        ("Jdiff/x0", &jd0, &fd[0]),
        ("Jdiff/x1", &jd1, &fd[1]),
        ("Jintegrate/x", &ji0, &fd[2]),
        ("Jintegrate/dx", &ji1, &fd[3]),
    ] {
        let tol = opt.tolerance(h, inf_norm(a.as_slice()), f_scale);
        blocks.push(BlockReport::compare(name, n, n, a.as_slice(), num.as_slice(), tol));
    }

    // Single-Jacobian requests agree with the "both" request.
    let mut single = DMatrix::zeros(n, n);
    state.jdiff(x0, x1, Some(mview_mut(&mut single)), None, AssignOp::Set);
    blocks.push(BlockReport::compare("Jdiff first-only", n, n, single.as_slice(), jd0.as_slice(), IDENTITY_TOL));
    state.jdiff(x0, x1, None, Some(mview_mut(&mut single)), AssignOp::Set);
    blocks.push(BlockReport::compare("Jdiff second-only", n, n, single.as_slice(), jd1.as_slice(), IDENTITY_TOL));
    state.jintegrate(x0, dx, Some(mview_mut(&mut single)), None, AssignOp::Set);
    blocks.push(BlockReport::compare("Jint first-only", n, n, single.as_slice(), ji0.as_slice(), IDENTITY_TOL));
    state.jintegrate(x0, dx, None, Some(mview_mut(&mut single)), AssignOp::Set);
    blocks.push(BlockReport::compare("Jint second-only", n, n, single.as_slice(), ji1.as_slice(), IDENTITY_TOL));
    // Add mode adds.
    let mut acc = ji1.clone();
    state.jintegrate(x0, dx, None, Some(mview_mut(&mut acc)), AssignOp::Add);
    let twice = &ji1 * 2.0;
    blocks.push(BlockReport::compare("Jint add-mode", n, n, acc.as_slice(), twice.as_slice(), IDENTITY_TOL));

    // The declared structure of Jdiff,x1: the identity outside a leading block that
    // `jdiff_leading_block` reproduces.
    if let Some(k) = state.diff_identity_but() {
        let mut structured = DMatrix::<f64>::identity(n, n);
        if k > 0 && k <= n {
            state.jdiff_leading_block(x0, x1, structured.view_mut((0, 0), (k, k)));
        }
        let name = "Jdiff,x1 structure (diff_identity_but)";
        blocks.push(BlockReport::compare(name, n, n, structured.as_slice(), jd1.as_slice(), IDENTITY_TOL));
    }

    // Transport equals the explicit product.
    let probe = DMatrix::from_fn(n, n + 1, |i, j| ((i * 7 + j * 3) % 5) as f64 - 2.0);
    for (name, arg, jac) in [("transport/x", Argument::First, &ji0), ("transport/dx", Argument::Second, &ji1)] {
        let mut t = probe.clone();
        state.jintegrate_transport(x0, dx, mview_mut(&mut t), arg);
        let reference = jac * &probe;
        let tol = IDENTITY_TOL * (1.0 + inf_norm(reference.as_slice()));
        blocks.push(BlockReport::compare(name, n, n + 1, t.as_slice(), reference.as_slice(), tol));
    }

    // Identities.
    let d = state.diff_vec(x0, x1);
    let back = state.integrate_vec(x0, d.as_slice());
    let err = state.diff_vec(x1, back.as_slice());
    let zeros = vec![0.0; n];
    let tol = IDENTITY_TOL * (1.0 + f_scale);
    blocks.push(BlockReport::compare("x1 ⊖ (x0 ⊕ (x1 ⊖ x0))", n, 1, err.as_slice(), &zeros, tol));
    let d2 = state.diff_vec(x0, y.as_slice());
    blocks.push(BlockReport::compare("x0 ⊕ dx ⊖ x0 = dx", n, 1, d2.as_slice(), dx, tol));
    let (_, jd1y) = state.jdiff_mats(x0, y.as_slice());
    let prod = &ji1 * &jd1y;
    let eye = DMatrix::<f64>::identity(n, n);
    blocks.push(BlockReport::compare("Jint,dx·Jdiff,x1 = I", n, n, prod.as_slice(), eye.as_slice(), tol));
    Ok(CheckReport { subject: format!("{state:?}"), blocks })
}
