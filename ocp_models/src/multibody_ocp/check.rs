//! Finite-difference check of a multibody residual's Jacobians, through the model that computes
//! its [`MultibodyPoint`] (the residual's value depends on that model's dynamics: forces, CoM).

use super::point::MultibodyPoint;
use super::residual::MultibodyResidual;
use ocp_core::{BlockReport, CheckOptions, CheckReport, Location, OcpError, Result};

fn inf_norm(v: &[f64]) -> f64 {
    v.iter().fold(0.0, |m, a| m.max(a.abs()))
}

/// Evaluates the model at `(x, u)` (with its derivatives when the flag is set) and hands the
/// resulting point to the continuation.
pub(crate) type PointAt<'a> = dyn FnMut(&[f64], &[f64], bool, &mut dyn FnMut(&MultibodyPoint)) + 'a;

/// Checks `Rx`, `Ru` of `residual` (named `name`) at `(x, u)` against central differences on the
/// state manifold with the checker's step and tolerance ([`ocp_core::check`]'s rule): columns of
/// `Rx` are `[r(x ⊕ h eⱼ) − r(x ⊕ −h eⱼ)] / 2h`.
pub(crate) fn check_residual(
    name: &str,
    residual: &dyn MultibodyResidual,
    x: &[f64],
    u: &[f64],
    options: &CheckOptions,
    point_at: &mut PointAt<'_>,
) -> Result<CheckReport> {
    options.validate()?;
    let state = residual.state().clone();
    let (nx, ndx, nu, nr) = (state.nx(), state.ndx(), residual.nu(), residual.nr());
    let location = Location::Item("the residual check");
    if x.len() != nx || u.len() != nu {
        let (what, expected, found) = if x.len() != nx { ("x", nx, x.len()) } else { ("u", nu, u.len()) };
        return Err(OcpError::Dimension { what, location, expected, found });
    }
    if let Some(i) = x.iter().chain(u).position(|v| !v.is_finite()) {
        let value = x.iter().chain(u).nth(i).copied().unwrap_or(f64::NAN);
        return Err(OcpError::NonFinite { what: "(x, u)", location, index: i, value });
    }
    let mut d0 = residual.create_data();
    point_at(x, u, true, &mut |p| {
        residual.calc(&mut d0, p, x, u);
        residual.calc_diff(&mut d0, p, x, u);
    });
    let mut dp = residual.create_data();
    let (mut rx_fd, mut ru_fd) = (vec![0.0; nr * ndx], vec![0.0; nr * nu]);
    let mut r_scale = inf_norm(d0.r.as_slice());
    let hx = options.step * inf_norm(x).max(1.0);
    let (mut xs, mut dx) = (vec![0.0; nx], vec![0.0; ndx]);
    let mut rp = vec![0.0; nr];
    for j in 0..ndx {
        for (sign, slot) in [(1.0, 0), (-1.0, 1)] {
            dx.iter_mut().for_each(|a| *a = 0.0);
            dx[j] = sign * hx;
            state.integrate(x, &dx, &mut xs);
            point_at(&xs, u, false, &mut |p| residual.calc(&mut dp, p, &xs, u));
            r_scale = r_scale.max(inf_norm(dp.r.as_slice()));
            if slot == 0 {
                rp.copy_from_slice(dp.r.as_slice());
            } else {
                for i in 0..nr {
                    rx_fd[j * nr + i] = (rp[i] - dp.r[i]) / (2.0 * hx);
                }
            }
        }
    }
    let hu = options.step * inf_norm(u).max(1.0);
    let mut us = u.to_vec();
    for j in 0..nu {
        for (sign, slot) in [(1.0, 0), (-1.0, 1)] {
            us.copy_from_slice(u);
            us[j] += sign * hu;
            point_at(x, &us, false, &mut |p| residual.calc(&mut dp, p, x, &us));
            if slot == 0 {
                rp.copy_from_slice(dp.r.as_slice());
            } else {
                for i in 0..nr {
                    ru_fd[j * nr + i] = (rp[i] - dp.r[i]) / (2.0 * hu);
                }
            }
        }
    }
    let tol = |h: f64, block: &[f64]| options.tolerance(h, inf_norm(block), r_scale);
    let blocks = vec![
        BlockReport::compare("Rx", nr, ndx, d0.rx.as_slice(), &rx_fd, tol(hx, d0.rx.as_slice())),
        BlockReport::compare("Ru", nr, nu, d0.ru.as_slice(), &ru_fd, tol(hu, d0.ru.as_slice())),
    ];
    Ok(CheckReport { subject: format!("residual '{name}'"), blocks })
}
