//! Projected-Newton box QP (Bertsekas 1982), the per-node subproblem of the box solvers.
//!
//! `min_x ½xᵀHx + qᵀx  s.t.  lb ≤ x ≤ ub`, with `H` symmetric positive definite on the free set.

use ocp_core::cholesky::{factor_in_place, solve_in_place, NotPositiveDefinite};
use ocp_core::simd::Plain;
use ocp_core::DMatrix;

/// Outcome of one box-QP solve.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct BoxQpInfo {
    /// Projected-Newton iterations used.
    pub iterations: usize,
    /// Whether the free-gradient test was met (otherwise the iteration limit or no progress).
    pub converged: bool,
    /// Number of free variables at the solution.
    pub nfree: usize,
}

/// Preallocated projected-Newton solver for problems of up to `capacity` variables.
///
/// Each iteration: `g = q + Hx`; the clamped set is `{i : (xᵢ = lbᵢ ∧ gᵢ > 0) ∨ (xᵢ = ubᵢ ∧ gᵢ < 0)}`;
/// Newton step on the free set `δx_f = −H_ff⁻¹ g_f`; projected backtracking
/// `x⁺ = P(x + α δx)` accepted when `f(x) − f(x⁺) ≥ σ·gᵀ(x − x⁺)` (σ = 0.1, α halved up to 30
/// times); stop when `‖g_f‖∞ ≤ th_grad·(1 + ‖q‖∞)`. After the solve, [`Self::free`] and
/// [`Self::solve_free`] expose the free set and `H_ff⁻¹` (used for the feedback gains).
#[derive(Debug, Clone)]
pub struct BoxQp {
    capacity: usize,
    g: Vec<f64>,
    dx: Vec<f64>,
    xnew: Vec<f64>,
    free: Vec<usize>,
    chol: Vec<f64>,
    tmp: Vec<f64>,
}

impl BoxQp {
    /// Buffers for up to `capacity` variables.
    pub fn new(capacity: usize) -> Self {
        Self {
            capacity,
            g: vec![0.0; capacity],
            dx: vec![0.0; capacity],
            xnew: vec![0.0; capacity],
            free: Vec::with_capacity(capacity),
            chol: vec![0.0; capacity * capacity],
            tmp: vec![0.0; capacity],
        }
    }
    /// Largest supported size.
    pub fn capacity(&self) -> usize {
        self.capacity
    }
    /// Indices of the free variables at the last solution.
    pub fn free(&self) -> &[usize] {
        &self.free
    }

    fn objective(h: &DMatrix<f64>, q: &[f64], x: &[f64]) -> f64 {
        let n = q.len();
        let mut f = 0.0;
        for j in 0..n {
            let mut hx = 0.0;
            for i in 0..n {
                hx += h[(i, j)] * x[i];
            }
            f += x[j] * (0.5 * hx + q[j]);
        }
        f
    }

    /// Cholesky of `H_ff` into `chol` (column-major `nf × nf`, `L` in the lower triangle).
    fn factor_free(&mut self, h: &DMatrix<f64>) -> Result<(), NotPositiveDefinite> {
        let nf = self.free.len();
        for (b, &fb) in self.free.iter().enumerate() {
            for (a, &fa) in self.free.iter().enumerate().skip(b) {
                self.chol[b * nf + a] = h[(fa, fb)];
            }
        }
        factor_in_place::<Plain>(&mut self.chol[..nf * nf], nf)
    }

    /// In place `r ← H_ff⁻¹ r` for a vector over the free set (size `free().len()`).
    pub fn solve_free(&self, r: &mut [f64]) {
        let nf = self.free.len();
        solve_in_place(&self.chol[..nf * nf], nf, r);
    }

    /// Solves the box QP from the warm start `x` (clamped into the box first). `h` must be
    /// symmetric and at least `n × n` with `n = q.len() ≤ capacity`.
    pub fn solve(
        &mut self,
        h: &DMatrix<f64>,
        q: &[f64],
        lb: &[f64],
        ub: &[f64],
        x: &mut [f64],
        max_iter: usize,
        th_grad: f64,
    ) -> Result<BoxQpInfo, NotPositiveDefinite> {
        let n = q.len();
        debug_assert!(n <= self.capacity);
        for i in 0..n {
            x[i] = x[i].clamp(lb[i], ub[i]);
        }
        // NaN-aware norms: a NaN in q or the gradient never counts as converged
        let qscale = 1.0 + crate::finite::max_abs(q);
        let mut info = BoxQpInfo { iterations: 0, converged: false, nfree: 0 };
        let mut f = Self::objective(h, q, x);
        for it in 0..=max_iter {
            for j in 0..n {
                let mut s = q[j];
                for i in 0..n {
                    s += h[(j, i)] * x[i];
                }
                self.g[j] = s;
            }
            self.free.clear();
            for i in 0..n {
                let clamped = (x[i] <= lb[i] && self.g[i] > 0.0) || (x[i] >= ub[i] && self.g[i] < 0.0);
                if !clamped {
                    self.free.push(i);
                }
            }
            let gnorm = crate::finite::max_abs_all(self.free.iter().map(|&i| std::slice::from_ref(&self.g[i])));
            self.factor_free(h)?;
            info.iterations = it;
            info.nfree = self.free.len();
            if gnorm <= th_grad * qscale || it == max_iter {
                info.converged = gnorm <= th_grad * qscale;
                return Ok(info);
            }
            // Newton step on the free set.
            let nf = self.free.len();
            for a in 0..nf {
                self.tmp[a] = -self.g[self.free[a]];
            }
            let mut tmp = std::mem::take(&mut self.tmp);
            self.solve_free(&mut tmp[..nf]);
            self.dx[..n].iter_mut().for_each(|d| *d = 0.0);
            for a in 0..nf {
                self.dx[self.free[a]] = tmp[a];
            }
            self.tmp = tmp;
            // Projected backtracking.
            let mut alpha = 1.0;
            let mut accepted = false;
            for _ in 0..30 {
                for i in 0..n {
                    self.xnew[i] = (x[i] + alpha * self.dx[i]).clamp(lb[i], ub[i]);
                }
                let fnew = Self::objective(h, q, &self.xnew[..n]);
                let decrease: f64 = (0..n).map(|i| self.g[i] * (x[i] - self.xnew[i])).sum();
                if f - fnew >= 0.1 * decrease && fnew <= f {
                    accepted = true;
                    f = fnew;
                    x[..n].copy_from_slice(&self.xnew[..n]);
                    break;
                }
                alpha *= 0.5;
            }
            if !accepted {
                // No progress possible at machine precision: the current point is optimal, unless
                // the gradient is not a number (then nothing was decided)
                info.converged = gnorm.is_finite();
                return Ok(info);
            }
        }
        Ok(info)
    }
}
