//! Point-contact impulse solver: projected Gauss–Seidel on the Delassus operator.
//!
//! Unknowns: impulses `λ_c = (λ_x, λ_y, λ_n)` of `n_c` active point contacts on the flat ground (world
//! axes, `z` normal). Post-step contact velocities are affine, `u = w + G λ`, with `G = J M̃⁻¹ Jᵀ` the
//! Delassus matrix and `w = J v_free`. Conditions per contact (Moreau/Signorini–Coulomb):
//! - normal: `0 ≤ λ_n ⊥ u_n − b_n ≥ 0`, with `b_n` the allowed approach velocity (gap closing);
//! - friction: `‖λ_t‖ ≤ μ λ_n`; if `u_t ≠ 0` then `λ_t = −μ λ_n u_t/‖u_t‖` (maximal dissipation).
//!
//! Each sweep visits the contacts in index order (deterministic): normal step
//! `λ_n ← max(0, λ_n − (u_n − b_n)/G_nn)`; tangential step with the exact 2×2 block inverse
//! `λ_t ← λ_t − G_tt⁻¹ u_t`, accepted if inside the cone (sticking), otherwise a scalar step
//! `λ_t − u_t/ρ(G_tt)` projected radially on the disc (its fixed point is maximal dissipation).
//! `u` is updated incrementally after every change.
//!
//! [`solve_pgs_with_limits`] appends `n_l` scalar unilateral rows after the contacts (joint position
//! limits: `0 ≤ λ ⊥ u − b ≥ 0`, no friction), visited after the contacts in each sweep; with `n_l = 0`
//! it performs exactly the operations of [`solve_pgs`].

use nalgebra::DMatrix;

/// Outcome of [`solve_pgs`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PgsReport {
    /// Sweeps performed.
    pub iterations: usize,
    /// Largest impulse change in the last sweep (N·s).
    pub last_change: f64,
}

/// Solves the contact problem for the first `nc` contacts stored in `g` (3nc × 3nc used block),
/// `w` and `bias_n` (per contact); `lambda` holds the warm start and receives the solution; `u` is
/// scratch (length ≥ 3nc) receiving the final contact velocities.
#[allow(clippy::too_many_arguments)]
pub fn solve_pgs(
    nc: usize,
    g: &DMatrix<f64>,
    w: &[f64],
    bias_n: &[f64],
    mu: f64,
    lambda: &mut [f64],
    u: &mut [f64],
    max_iterations: usize,
    tolerance: f64,
) -> PgsReport {
    solve_pgs_with_limits(nc, 0, g, w, bias_n, mu, lambda, u, max_iterations, tolerance)
}

/// [`solve_pgs`] with `nl` frictionless unilateral rows after the `nc` contacts: rows `3nc..3nc+nl`
/// of `g`, `w`, `lambda` and `u`, with allowed velocities `bias_n[nc..nc+nl]`.
#[allow(clippy::too_many_arguments)]
pub fn solve_pgs_with_limits(
    nc: usize,
    nl: usize,
    g: &DMatrix<f64>,
    w: &[f64],
    bias_n: &[f64],
    mu: f64,
    lambda: &mut [f64],
    u: &mut [f64],
    max_iterations: usize,
    tolerance: f64,
) -> PgsReport {
    let n = 3 * nc + nl;
    for l in 0..nl {
        lambda[3 * nc + l] = lambda[3 * nc + l].max(0.0);
    }
    // Clamp the warm start into the cone, then u = w + Gλ.
    for c in 0..nc {
        let r = 3 * c;
        lambda[r + 2] = lambda[r + 2].max(0.0);
        let lim = mu * lambda[r + 2];
        let t = (lambda[r] * lambda[r] + lambda[r + 1] * lambda[r + 1]).sqrt();
        if t > lim {
            let s = if t > 0.0 { lim / t } else { 0.0 };
            lambda[r] *= s;
            lambda[r + 1] *= s;
        }
    }
    for i in 0..n {
        let mut s = w[i];
        for j in 0..n {
            s += g[(i, j)] * lambda[j];
        }
        u[i] = s;
    }
    let apply = |u: &mut [f64], col: usize, d: f64| {
        if d != 0.0 {
            for i in 0..n {
                u[i] += g[(i, col)] * d;
            }
        }
    };
    let mut report = PgsReport { iterations: 0, last_change: 0.0 };
    for it in 0..max_iterations {
        let mut change: f64 = 0.0;
        for c in 0..nc {
            let r = 3 * c;
            // Normal.
            let gnn = g[(r + 2, r + 2)];
            if gnn <= 0.0 {
                continue;
            }
            let ln = (lambda[r + 2] - (u[r + 2] - bias_n[c]) / gnn).max(0.0);
            let dn = ln - lambda[r + 2];
            lambda[r + 2] = ln;
            apply(u, r + 2, dn);
            change = change.max(dn.abs());
            // Tangential.
            let (a, b, d) = (g[(r, r)], g[(r, r + 1)], g[(r + 1, r + 1)]);
            let det = a * d - b * b;
            let lim = mu * ln;
            let (ux, uy) = (u[r], u[r + 1]);
            let (mut tx, mut ty) = if det > 1e-300 {
                (lambda[r] - (d * ux - b * uy) / det, lambda[r + 1] - (-b * ux + a * uy) / det)
            } else {
                (f64::INFINITY, f64::INFINITY)
            };
            if (tx * tx + ty * ty).sqrt() > lim {
                let rho = 0.5 * (a + d) + (0.25 * (a - d) * (a - d) + b * b).sqrt();
                tx = lambda[r] - ux / rho;
                ty = lambda[r + 1] - uy / rho;
                let t = (tx * tx + ty * ty).sqrt();
                if t > lim {
                    let s = if t > 0.0 { lim / t } else { 0.0 };
                    tx *= s;
                    ty *= s;
                }
            }
            let (dx, dy) = (tx - lambda[r], ty - lambda[r + 1]);
            lambda[r] = tx;
            lambda[r + 1] = ty;
            apply(u, r, dx);
            apply(u, r + 1, dy);
            change = change.max(dx.abs()).max(dy.abs());
        }
        for l in 0..nl {
            let r = 3 * nc + l;
            let grr = g[(r, r)];
            if grr <= 0.0 {
                continue;
            }
            let ln = (lambda[r] - (u[r] - bias_n[nc + l]) / grr).max(0.0);
            let d = ln - lambda[r];
            lambda[r] = ln;
            apply(u, r, d);
            change = change.max(d.abs());
        }
        report = PgsReport { iterations: it + 1, last_change: change };
        if change <= tolerance {
            break;
        }
    }
    report
}
