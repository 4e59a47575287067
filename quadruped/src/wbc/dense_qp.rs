//! A small dense QP solver: the dual active-set method of Goldfarb and Idnani (1983), as in
//! QuadProg/QuadProg++ (and TSID's eiquadprog), with preallocated buffers (no heap allocation per solve).
//!
//! Problem: `min ½ xᵀHx + gᵀx  s.t.  C x ≥ d` with `H` symmetric positive definite (`n × n`) and
//! `C` (`m × n`, row `i` is constraint `i`).
//!
//! Method: start from the unconstrained minimum `x = −H⁻¹g` (dual feasible, active set `A = ∅`). With
//! `H = LLᵀ` keep `J = L⁻ᵀQ` and the upper-triangular `R` such that `Jᵀ N_A = [R; 0]` for the normals
//! `N_A` of the active constraints. Repeatedly pick the most violated constraint `p`
//! (`s_p = c_pᵀx − d_p < 0`), and with `δ = Jᵀc_p`:
//! - primal direction `z = J₂δ₂` (columns `|A|..n`), dual direction `r = R⁻¹δ₁`;
//! - partial step `t₁ = min_{r_k > 0} u_k/r_k` (a constraint leaves), full step `t₂ = −s_p/(zᵀc_p)`;
//! - `x ← x + t z`, `u_A ← u_A − t r`, `u_p ← u_p + t`, with `t = min(t₁, t₂)`; if `t = t₂`, `p` joins
//!   `A` (Givens rotations restore `J`, `R`), otherwise the blocking constraint leaves and the step
//!   repeats.
//!
//! Terminates when no constraint is violated (optimal: primal and dual feasible) or reports
//! [`WbcError::Infeasible`] when no step can reduce the violation.

use super::error::WbcError;

/// Outcome of [`DenseQp::solve`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct QpReport {
    /// Constraints added or removed (active-set changes).
    pub iterations: usize,
    /// Active constraints at the solution.
    pub active: usize,
    /// Objective `½xᵀHx + gᵀx` at the solution.
    pub objective: f64,
}

/// Goldfarb–Idnani solver with buffers for up to `n_max` variables and `m_max` constraints.
#[derive(Clone, Debug)]
pub struct DenseQp {
    n_max: usize,
    m_max: usize,
    /// Maximum number of active-set changes per solve.
    pub max_iterations: usize,
    /// Feasibility tolerance on `c_iᵀx − d_i` (scaled by `1 + |d_i|`).
    pub tolerance: f64,
    l: Vec<f64>,
    j: Vec<f64>,
    r: Vec<f64>,
    x: Vec<f64>,
    z: Vec<f64>,
    dv: Vec<f64>,
    rdir: Vec<f64>,
    u: Vec<f64>,
    active: Vec<usize>,
    is_active: Vec<bool>,
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

impl DenseQp {
    /// Allocates the buffers.
    pub fn new(n_max: usize, m_max: usize) -> Self {
        Self {
            n_max,
            m_max,
            max_iterations: 200,
            tolerance: 1e-9,
            l: vec![0.0; n_max * n_max],
            j: vec![0.0; n_max * n_max],
            r: vec![0.0; n_max * n_max],
            x: vec![0.0; n_max],
            z: vec![0.0; n_max],
            dv: vec![0.0; n_max],
            rdir: vec![0.0; n_max],
            u: vec![0.0; n_max],
            active: vec![0; n_max],
            is_active: vec![false; m_max],
        }
    }

    /// The solution of the last successful [`Self::solve`] (length `n`).
    pub fn solution(&self) -> &[f64] {
        &self.x
    }

    /// Solves `min ½xᵀHx + gᵀx s.t. Cx ≥ d` (`h`: `n × n` row-major, `c`: `m × n` row-major).
    /// The solution is then in [`Self::solution`]`[..n]`.
    ///
    /// Errors: sizes beyond the capacity or inconsistent, non-finite data, `H` not positive definite,
    /// infeasible constraints, iteration limit.
    ///
    /// One function of about 125 lines on purpose: the Goldfarb–Idnani iteration (step direction,
    /// partial and full steps, drops and adds of the active set) shares its working arrays between
    /// the steps, and reads as the published algorithm.
    pub fn solve(
        &mut self,
        n: usize,
        m: usize,
        h: &[f64],
        g: &[f64],
        c: &[f64],
        d: &[f64],
    ) -> Result<QpReport, WbcError> {
        if n == 0 || n > self.n_max {
            return Err(WbcError::WrongSize { what: "QP variables (capacity)", expected: self.n_max, got: n });
        }
        if m > self.m_max {
            return Err(WbcError::WrongSize { what: "QP constraints (capacity)", expected: self.m_max, got: m });
        }
        super::error::check_slice("QP Hessian", h.get(..n * n).unwrap_or(h), n * n)?;
        super::error::check_slice("QP gradient", g.get(..n).unwrap_or(g), n)?;
        super::error::check_slice("QP constraint matrix", c.get(..m * n).unwrap_or(c), m * n)?;
        super::error::check_slice("QP constraint bounds", d.get(..m).unwrap_or(d), m)?;
        self.factor(n, h)?;
        // x = −H⁻¹g = −J Jᵀ g (J = L⁻ᵀ).
        for i in 0..n {
            let mut s = 0.0;
            for k in 0..n {
                s += self.j[k * n + i] * g[k];
            }
            self.dv[i] = s;
        }
        for k in 0..n {
            self.x[k] = -dot(&self.j[k * n..k * n + n], &self.dv[..n]);
        }
        self.is_active[..m].fill(false);
        let mut iq = 0usize;
        let mut r_norm = 1.0f64;
        let mut iterations = 0usize;
        loop {
            // Step 1: the most violated inactive constraint.
            let mut ip = usize::MAX;
            let mut worst = 0.0;
            for i in 0..m {
                if self.is_active[i] {
                    continue;
                }
                let s = dot(&c[i * n..i * n + n], &self.x[..n]) - d[i];
                if s < -self.tolerance * (1.0 + d[i].abs()) && s < worst {
                    worst = s;
                    ip = i;
                }
            }
            if ip == usize::MAX {
                let objective = self.objective(n, h, g);
                return Ok(QpReport { iterations, active: iq, objective });
            }
            let np = &c[ip * n..ip * n + n];
            let mut s_p = worst;
            let mut u_plus = 0.0;
            // Step 2: move along the primal/dual directions until p is satisfied.
            loop {
                iterations += 1;
                if iterations > self.max_iterations {
                    return Err(WbcError::MaxIterations { iterations: iterations - 1 });
                }
                for i in 0..n {
                    let mut s = 0.0;
                    for k in 0..n {
                        s += self.j[k * n + i] * np[k];
                    }
                    self.dv[i] = s;
                }
                for k in 0..n {
                    self.z[k] = dot(&self.j[k * n + iq..k * n + n], &self.dv[iq..n]);
                }
                for i in (0..iq).rev() {
                    let mut s = self.dv[i];
                    for jj in i + 1..iq {
                        s -= self.r[i * n + jj] * self.rdir[jj];
                    }
                    self.rdir[i] = s / self.r[i * n + i];
                }
                let mut t1 = f64::INFINITY;
                let mut l = usize::MAX;
                for k in 0..iq {
                    if self.rdir[k] > 0.0 {
                        let t = self.u[k] / self.rdir[k];
                        if t < t1 {
                            t1 = t;
                            l = k;
                        }
                    }
                }
                let zn = dot(&self.z[..n], np);
                let t2 = if dot(&self.z[..n], &self.z[..n]) > 1e-24 && zn > 0.0 { -s_p / zn } else { f64::INFINITY };
                let t = t1.min(t2);
                if !t.is_finite() {
                    return Err(WbcError::Infeasible { constraint: ip });
                }
                for k in 0..iq {
                    self.u[k] -= t * self.rdir[k];
                }
                u_plus += t;
                if t2.is_finite() {
                    for k in 0..n {
                        self.x[k] += t * self.z[k];
                    }
                }
                if t2 <= t1 {
                    if !self.add_constraint(n, iq, &mut r_norm) {
                        return Err(WbcError::Infeasible { constraint: ip });
                    }
                    self.active[iq] = ip;
                    self.u[iq] = u_plus;
                    self.is_active[ip] = true;
                    iq += 1;
                    break;
                }
                self.is_active[self.active[l]] = false;
                self.delete_constraint(n, iq, l);
                iq -= 1;
                s_p = dot(np, &self.x[..n]) - d[ip];
                if s_p >= 0.0 {
                    // Satisfied by the partial step alone (can happen when a drop frees p): add it
                    // as inactive and restart from step 1.
                    break;
                }
            }
        }
    }

    fn objective(&self, n: usize, h: &[f64], g: &[f64]) -> f64 {
        let mut f = 0.0;
        for i in 0..n {
            f += self.x[i] * (0.5 * dot(&h[i * n..i * n + n], &self.x[..n]) + g[i]);
        }
        f
    }

    /// Cholesky `H = LLᵀ` into `l`, then `J = L⁻ᵀ` (upper triangular) into `j`.
    fn factor(&mut self, n: usize, h: &[f64]) -> Result<(), WbcError> {
        let l = &mut self.l;
        for i in 0..n {
            for jj in 0..=i {
                let mut s = h[i * n + jj];
                for k in 0..jj {
                    s -= l[i * n + k] * l[jj * n + k];
                }
                if i == jj {
                    if s.is_nan() || s <= 0.0 {
                        return Err(WbcError::NotConvex { row: i, pivot: s });
                    }
                    l[i * n + i] = s.sqrt();
                } else {
                    l[i * n + jj] = s / l[jj * n + jj];
                }
            }
        }
        // Columns of J solve Lᵀ J[:, c] = e_c (back substitution; J is upper triangular).
        let j = &mut self.j;
        j[..n * n].fill(0.0);
        for col in 0..n {
            for row in (0..=col).rev() {
                let mut s = if row == col { 1.0 } else { 0.0 };
                for k in row + 1..=col {
                    s -= l[k * n + row] * j[k * n + col];
                }
                j[row * n + col] = s / l[row * n + row];
            }
        }
        Ok(())
    }

    /// Appends `δ = Jᵀc_p` to the active set: Givens rotations zero `δ[iq+1..]` (rotating the columns
    /// of `J`), then `R[:, iq] = δ[..=iq]`. Returns false if `c_p` depends on the active normals.
    fn add_constraint(&mut self, n: usize, iq: usize, r_norm: &mut f64) -> bool {
        let (j, d) = (&mut self.j, &mut self.dv);
        for col in (iq + 1..n).rev() {
            let (mut cc, mut ss) = (d[col - 1], d[col]);
            let h = cc.hypot(ss);
            if h == 0.0 {
                continue;
            }
            d[col] = 0.0;
            ss /= h;
            cc /= h;
            if cc < 0.0 {
                cc = -cc;
                ss = -ss;
                d[col - 1] = -h;
            } else {
                d[col - 1] = h;
            }
            let xny = ss / (1.0 + cc);
            for k in 0..n {
                let t1 = j[k * n + col - 1];
                let t2 = j[k * n + col];
                let a = t1 * cc + t2 * ss;
                j[k * n + col - 1] = a;
                j[k * n + col] = xny * (t1 + a) - t2;
            }
        }
        for i in 0..=iq {
            self.r[i * n + iq] = d[i];
        }
        let piv = d[iq].abs();
        if piv <= f64::EPSILON * *r_norm {
            return false;
        }
        *r_norm = r_norm.max(piv);
        true
    }

    /// Removes the active constraint at position `l` (of `iq`): shifts the columns of `R`, then
    /// Givens rotations restore its triangular form (rotating the columns of `J` alike).
    fn delete_constraint(&mut self, n: usize, iq: usize, l: usize) {
        for k in l..iq - 1 {
            self.active[k] = self.active[k + 1];
            self.u[k] = self.u[k + 1];
            for i in 0..n {
                self.r[i * n + k] = self.r[i * n + k + 1];
            }
        }
        for i in 0..n {
            self.r[i * n + iq - 1] = 0.0;
        }
        let q = iq - 1;
        for col in l..q {
            let (mut cc, mut ss) = (self.r[col * n + col], self.r[(col + 1) * n + col]);
            let h = cc.hypot(ss);
            if h == 0.0 {
                continue;
            }
            cc /= h;
            ss /= h;
            self.r[(col + 1) * n + col] = 0.0;
            if cc < 0.0 {
                self.r[col * n + col] = -h;
                cc = -cc;
                ss = -ss;
            } else {
                self.r[col * n + col] = h;
            }
            let xny = ss / (1.0 + cc);
            for k in col + 1..q {
                let t1 = self.r[col * n + k];
                let t2 = self.r[(col + 1) * n + k];
                let a = t1 * cc + t2 * ss;
                self.r[col * n + k] = a;
                self.r[(col + 1) * n + k] = xny * (t1 + a) - t2;
            }
            for k in 0..n {
                let t1 = self.j[k * n + col];
                let t2 = self.j[k * n + col + 1];
                let a = t1 * cc + t2 * ss;
                self.j[k * n + col] = a;
                self.j[k * n + col + 1] = xny * (a + t1) - t2;
            }
        }
    }
}
