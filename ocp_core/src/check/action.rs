//! Finite-difference check of an action model's derivatives.

use super::{BlockReport, CheckOptions, CheckReport};
use crate::action::{check_point, ActionData, ActionModel};
use crate::cost_derivatives::CostDerivatives;
use crate::error::{Location, Result};
use crate::linalg::{mview_mut, AssignOp, DMatrix, DVector};

fn inf_norm(v: &[f64]) -> f64 {
    v.iter().fold(0.0, |m, a| m.max(a.abs()))
}

/// Numeric estimates accumulated column by column.
struct Estimates {
    fx: DMatrix<f64>,
    fu: DMatrix<f64>,
    l: CostDerivatives,
}

/// Checks `Fx, Fu, Lx, Lu` (and `Lxx, Lxu, Luu` when `options.check_hessians`) of a running
/// model at `(x, u)` against central finite differences on the state manifold.
///
/// Columns of `Fx` are `[f(x ⊕ h eⱼ) ⊖ f(x ⊕ −h eⱼ)] / 2h` measured from `f(x)`; Hessian columns
/// difference the analytic gradient pulled back to the tangent space at `x`
/// (`J_int,dx(x, ±h eⱼ)ᵀ · Lx(x ⊕ ±h eⱼ)`), which is exact on manifolds. The report also holds
/// a block `"calc_and_diff"`: [`ActionModel::calc_and_diff`] must reproduce `calc` + `calc_diff`
/// to round-off. Sizes and finiteness of `x` and `u` are validated first.
pub fn check_action_model(
    model: &dyn ActionModel,
    x: &[f64],
    u: &[f64],
    options: &CheckOptions,
) -> Result<CheckReport> {
    options.validate()?;
    check_point(model, Location::Item("the checked point"), x, Some(u))?;
    check(model, x, Some(u), options)
}

/// Checks `Lx` (and `Lxx`) of a model used as a terminal node (`calc_terminal`,
/// `calc_diff_terminal`) at `x`.
pub fn check_terminal_model(model: &dyn ActionModel, x: &[f64], options: &CheckOptions) -> Result<CheckReport> {
    options.validate()?;
    check_point(model, Location::Item("the checked point"), x, None)?;
    check(model, x, None, options)
}

fn eval(model: &dyn ActionModel, d: &mut ActionData, x: &[f64], u: Option<&[f64]>, diff: bool) {
    match u {
        Some(u) => {
            model.calc(d, x, u);
            if diff {
                model.calc_diff(d, x, u);
            }
        }
        None => {
            model.calc_terminal(d, x);
            if diff {
                model.calc_diff_terminal(d, x);
            }
        }
    }
}

/// Every value and derivative of `calc` + `calc_diff` (in `d0`) against one `calc_and_diff` on a
/// fresh data, as one block `"calc_and_diff"` (cost, `x⁺`, `Fx`, `Fu`, `Lx`, `Lu`, `Lxx`, `Lxu`,
/// `Luu` in this order): the two must agree to round-off, `1000·ε·(1 + max |entry|)`.
fn combined_evaluation(model: &dyn ActionModel, d0: &ActionData, x: &[f64], u: &[f64]) -> BlockReport {
    let mut dc = model.create_data();
    model.calc_and_diff(&mut dc, x, u);
    let all = |d: &ActionData| -> Vec<f64> {
        let mut v = vec![d.cost];
        for b in [d.xnext.as_slice(), d.fx.as_slice(), d.fu.as_slice(), d.l.lx.as_slice(), d.l.lu.as_slice()] {
            v.extend_from_slice(b);
        }
        for b in [d.l.lxx.as_slice(), d.l.lxu.as_slice(), d.l.luu.as_slice()] {
            v.extend_from_slice(b);
        }
        v
    };
    let (want, got) = (all(d0), all(&dc));
    let tol = 1e3 * f64::EPSILON * (1.0 + inf_norm(&want));
    BlockReport::compare("calc_and_diff", want.len(), 1, &got, &want, tol)
}

/// The parts of a block split at the parameters: rows `[..n_x | n_x..]`, columns likewise, each
/// part with its name (`None` for a dimension that is not split).
struct Split {
    /// Tangent coordinates of `x` (the rest are parameters).
    n_x: usize,
    /// Number of parameters.
    np: usize,
}

impl Split {
    /// Compares `analytic` with `numeric` (`rows × cols`), as one block `names[0]` without
    /// parameters, else as the parts named in `names` (`[xx, xp, px, pp]` for a split of rows and
    /// columns, `[x, p]` for one split); each part's tolerance from its own scale.
    fn compare(
        &self,
        names: &[&str],
        (rows, cols): (usize, usize),
        (split_rows, split_cols): (bool, bool),
        analytic: &[f64],
        numeric: &[f64],
        tol: impl Fn(&[f64]) -> f64,
    ) -> Vec<BlockReport> {
        if self.np == 0 || !(split_rows || split_cols) {
            return vec![BlockReport::compare(names[0], rows, cols, analytic, numeric, tol(analytic))];
        }
        let ranges = |split: bool, n: usize| {
            if split {
                vec![0..self.n_x, self.n_x..n]
            } else {
                std::iter::once(0..n).collect()
            }
        };
        let (row_parts, col_parts) = (ranges(split_rows, rows), ranges(split_cols, cols));
        let mut out = Vec::new();
        let mut name = names.iter();
        for rr in &row_parts {
            for cr in &col_parts {
                let take = |m: &[f64]| -> Vec<f64> {
                    cr.clone().flat_map(|j| rr.clone().map(move |i| m[j * rows + i])).collect()
                };
                let (a, n) = (take(analytic), take(numeric));
                let label = name.next().expect("a name for every part");
                out.push(BlockReport::compare(label, rr.len(), cr.len(), &a, &n, tol(&a)));
            }
        }
        out
    }
}

fn check(model: &dyn ActionModel, x: &[f64], u: Option<&[f64]>, opt: &CheckOptions) -> Result<CheckReport> {
    let state = model.state().clone();
    let (nx, ndx) = (state.nx(), state.ndx());
    let nu = if u.is_some() { model.nu() } else { 0 };
    let np = model.parameter_count();
    if np > ndx {
        return Err(crate::error::OcpError::InvalidArgument(format!(
            "model `{}` reports {np} parameters but its state has only {ndx} tangent coordinates",
            model.name()
        )));
    }
    let split = Split { n_x: ndx - np, np };
    let mut d0 = model.create_data();
    let mut dp = model.create_data();
    let mut dm = model.create_data();
    let here = Location::Item("the derivative check");
    for d in [&d0, &dp, &dm] {
        model.validate_data(d, here.clone())?;
    }
    eval(model, &mut d0, x, u, true);

    let hx = opt.step * inf_norm(x).max(1.0);
    let mut est =
        Estimates { fx: DMatrix::zeros(ndx, ndx), fu: DMatrix::zeros(ndx, nu), l: CostDerivatives::zeros(ndx, nu) };
    let (mut xp, mut xm) = (vec![0.0; nx], vec![0.0; nx]);
    let mut dx = vec![0.0; ndx];
    let (mut tp, mut tm) = (vec![0.0; ndx], vec![0.0; ndx]);
    let mut jint = DMatrix::zeros(ndx, ndx);
    let (mut gp, mut gm) = (DVector::zeros(ndx), DVector::zeros(ndx));
    let mut f_scale_x = 0.0f64;
    for j in 0..ndx {
        dx.iter_mut().for_each(|a| *a = 0.0);
        dx[j] = hx;
        state.integrate(x, &dx, &mut xp);
        // pull-back of the gradient at x ⊕ h eⱼ: J_int,dx(x, h eⱼ)ᵀ Lx(x ⊕ h eⱼ)
        eval(model, &mut dp, &xp, u, opt.check_hessians);
        if opt.check_hessians {
            state.jintegrate(x, &dx, None, Some(mview_mut(&mut jint)), AssignOp::Set);
            gp.gemv_tr(1.0, &jint, &dp.l.lx, 0.0);
        }
        dx[j] = -hx;
        state.integrate(x, &dx, &mut xm);
        eval(model, &mut dm, &xm, u, opt.check_hessians);
        if opt.check_hessians {
            state.jintegrate(x, &dx, None, Some(mview_mut(&mut jint)), AssignOp::Set);
            gm.gemv_tr(1.0, &jint, &dm.l.lx, 0.0);
        }
        if u.is_some() {
            state.diff(d0.xnext.as_slice(), dp.xnext.as_slice(), &mut tp);
            state.diff(d0.xnext.as_slice(), dm.xnext.as_slice(), &mut tm);
            for i in 0..ndx {
                est.fx[(i, j)] = (tp[i] - tm[i]) / (2.0 * hx);
            }
            f_scale_x = f_scale_x.max(inf_norm(dp.xnext.as_slice()));
        }
        est.l.lx[j] = (dp.cost - dm.cost) / (2.0 * hx);
        if opt.check_hessians {
            for i in 0..ndx {
                est.l.lxx[(i, j)] = (gp[i] - gm[i]) / (2.0 * hx);
            }
        }
    }
    let mut blocks = Vec::new();
    let tol = |h: f64, block: &[f64], f: f64| opt.tolerance(h, inf_norm(block), f);
    let cost_scale = d0.cost.abs();
    if let Some(u) = u {
        let hu = opt.step * inf_norm(u).max(1.0);
        let (mut up, mut um) = (u.to_vec(), u.to_vec());
        let mut f_scale_u = 0.0f64;
        for j in 0..nu {
            up.copy_from_slice(u);
            um.copy_from_slice(u);
            up[j] += hu;
            um[j] -= hu;
            eval(model, &mut dp, x, Some(&up), opt.check_hessians);
            eval(model, &mut dm, x, Some(&um), opt.check_hessians);
            state.diff(d0.xnext.as_slice(), dp.xnext.as_slice(), &mut tp);
            state.diff(d0.xnext.as_slice(), dm.xnext.as_slice(), &mut tm);
            for i in 0..ndx {
                est.fu[(i, j)] = (tp[i] - tm[i]) / (2.0 * hu);
            }
            f_scale_u = f_scale_u.max(inf_norm(dp.xnext.as_slice()));
            est.l.lu[j] = (dp.cost - dm.cost) / (2.0 * hu);
            if opt.check_hessians {
                for i in 0..nu {
                    est.l.luu[(i, j)] = (dp.l.lu[i] - dm.l.lu[i]) / (2.0 * hu);
                }
                for i in 0..ndx {
                    est.l.lxu[(i, j)] = (dp.l.lx[i] - dm.l.lx[i]) / (2.0 * hu);
                }
            }
        }
        let t = |b: &[f64]| tol(hx, b, f_scale_x);
        blocks.extend(split.compare(&["Fx", "Fp"], (ndx, ndx), (false, true), d0.fx.as_slice(), est.fx.as_slice(), t));
        let t = tol(hu, d0.fu.as_slice(), f_scale_u);
        blocks.push(BlockReport::compare("Fu", ndx, nu, d0.fu.as_slice(), est.fu.as_slice(), t));
    }
    let t = |b: &[f64]| tol(hx, b, cost_scale);
    blocks.extend(split.compare(&["Lx", "Lp"], (ndx, 1), (true, false), d0.l.lx.as_slice(), est.l.lx.as_slice(), t));
    if let Some(u) = u {
        let hu = opt.step * inf_norm(u).max(1.0);
        let t = tol(hu, d0.l.lu.as_slice(), cost_scale);
        blocks.push(BlockReport::compare("Lu", nu, 1, d0.l.lu.as_slice(), est.l.lu.as_slice(), t));
    }
    if opt.check_hessians {
        let g_scale = inf_norm(d0.l.lx.as_slice());
        let t = |b: &[f64]| tol(hx, b, g_scale);
        let names = ["Lxx", "Lxp", "Lpx", "Lpp"];
        blocks.extend(split.compare(&names, (ndx, ndx), (true, true), d0.l.lxx.as_slice(), est.l.lxx.as_slice(), t));
        if let Some(u) = u {
            let hu = opt.step * inf_norm(u).max(1.0);
            let t = |b: &[f64]| tol(hu, b, g_scale);
            let (a, n) = (d0.l.lxu.as_slice(), est.l.lxu.as_slice());
            blocks.extend(split.compare(&["Lxu", "Lpu"], (ndx, nu), (true, false), a, n, t));
            let t = tol(hu, d0.l.luu.as_slice(), inf_norm(d0.l.lu.as_slice()));
            blocks.push(BlockReport::compare("Luu", nu, nu, d0.l.luu.as_slice(), est.l.luu.as_slice(), t));
        }
    }
    if let Some(u) = u {
        blocks.push(combined_evaluation(model, &d0, x, u));
    }
    let subject = if u.is_some() { model.name().to_string() } else { format!("{} (terminal)", model.name()) };
    Ok(CheckReport { subject, blocks })
}
