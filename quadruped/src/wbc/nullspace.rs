//! Elimination of linear equality constraints by a null-space basis (Householder QR), allocation-free.
//!
//! For `C x = e` with `C` (`m × n`, full row rank `m ≤ n`): factor `Cᵀ = Q [R; 0]` (Householder,
//! `Q = H₀H₁⋯H_{m−1}` orthogonal, `R` upper triangular `m × m`). Every solution is
//!
//! `x = x_p + N z`,  `x_p = Q [R⁻ᵀe; 0]` (the minimum-norm solution),  `N = Q [0; I_{n−m}]`,
//!
//! with `N` orthonormal (`NᵀN = I`) and `C N = 0`. A QP in `x` with these equalities becomes an
//! inequality-only QP in `z ∈ ℝⁿ⁻ᵐ`.

use super::error::WbcError;

/// Householder QR workspace for up to `m_max` equalities on `n_max` unknowns.
#[derive(Clone, Debug)]
pub struct NullSpace {
    n_max: usize,
    m_max: usize,
    n: usize,
    m: usize,
    /// `Cᵀ` column-major (`= C` row-major); after [`Self::factor`] the Householder vectors below the
    /// diagonal and `R` above it.
    a: Vec<f64>,
    rdiag: Vec<f64>,
    beta: Vec<f64>,
    /// `N` column-major (`n × (n − m)`), column `c` at `c·n ..`.
    basis: Vec<f64>,
    particular: Vec<f64>,
}

impl NullSpace {
    /// Allocates the buffers.
    pub fn new(n_max: usize, m_max: usize) -> Self {
        Self {
            n_max,
            m_max,
            n: 0,
            m: 0,
            a: vec![0.0; n_max * m_max],
            rdiag: vec![0.0; m_max],
            beta: vec![0.0; m_max],
            basis: vec![0.0; n_max * n_max],
            particular: vec![0.0; n_max],
        }
    }

    /// Sets the sizes (`m ≤ n`) and zeroes `C`; rows are then filled with [`Self::row_mut`].
    pub fn reset(&mut self, n: usize, m: usize) -> Result<(), WbcError> {
        if n > self.n_max || m > self.m_max || m > n {
            return Err(WbcError::WrongSize { what: "equality system (n, m)", expected: self.n_max, got: n.max(m) });
        }
        self.n = n;
        self.m = m;
        self.a[..n * m].fill(0.0);
        Ok(())
    }

    /// Row `i` of `C` (length `n`).
    pub fn row_mut(&mut self, i: usize) -> &mut [f64] {
        let n = self.n;
        &mut self.a[i * n..(i + 1) * n]
    }

    /// Unknowns `n`.
    pub fn n(&self) -> usize {
        self.n
    }

    /// Dimension `n − m` of the null space.
    pub fn dim(&self) -> usize {
        self.n - self.m
    }

    /// Factors `Cᵀ`, then computes `x_p` for the right-hand side `e` (length `m`) and the basis `N`.
    ///
    /// Error [`WbcError::RankDeficient`] when a pivot `|R_kk|` falls below `1e-10·max|R_jj|`.
    pub fn factor(&mut self, e: &[f64]) -> Result<(), WbcError> {
        let (n, m) = (self.n, self.m);
        if e.len() < m {
            return Err(WbcError::WrongSize { what: "equality rhs", expected: m, got: e.len() });
        }
        let mut rmax = 0.0f64;
        for k in 0..m {
            let col = k * n;
            let norm = self.a[col + k..col + n].iter().map(|x| x * x).sum::<f64>().sqrt();
            let alpha = if self.a[col + k] > 0.0 { -norm } else { norm };
            self.rdiag[k] = alpha;
            if norm == 0.0 || norm <= 1e-10 * rmax {
                return Err(WbcError::RankDeficient { column: k, pivot: norm });
            }
            rmax = rmax.max(norm);
            self.a[col + k] -= alpha;
            let vtv: f64 = self.a[col + k..col + n].iter().map(|x| x * x).sum();
            let beta = 2.0 / vtv;
            self.beta[k] = beta;
            for j in k + 1..m {
                let cj = j * n;
                let mut s = 0.0;
                for i in k..n {
                    s += self.a[col + i] * self.a[cj + i];
                }
                s *= beta;
                for i in k..n {
                    self.a[cj + i] -= s * self.a[col + i];
                }
            }
        }
        // R[k][j] (j > k) is stored at a[j·n + k]; forward substitution Rᵀ y = e.
        let mut xp = std::mem::take(&mut self.particular);
        xp[..n].fill(0.0);
        for k in 0..m {
            let mut s = e[k];
            for i in 0..k {
                s -= self.a[k * n + i] * xp[i];
            }
            xp[k] = s / self.rdiag[k];
        }
        self.apply_q(&mut xp[..n]);
        self.particular = xp;
        let mut basis = std::mem::take(&mut self.basis);
        for c in 0..n - m {
            let col = &mut basis[c * n..(c + 1) * n];
            col.fill(0.0);
            col[m + c] = 1.0;
            self.apply_q(col);
        }
        self.basis = basis;
        Ok(())
    }

    /// `w ← Q w = H₀(H₁(⋯H_{m−1} w))`.
    fn apply_q(&self, w: &mut [f64]) {
        let n = self.n;
        for k in (0..self.m).rev() {
            let v = &self.a[k * n..(k + 1) * n];
            let mut s = 0.0;
            for i in k..n {
                s += v[i] * w[i];
            }
            s *= self.beta[k];
            for i in k..n {
                w[i] -= s * v[i];
            }
        }
    }

    /// The particular solution `x_p` (length `n`).
    pub fn particular(&self) -> &[f64] {
        &self.particular[..self.n]
    }

    /// Column `c` of `N` (length `n`).
    pub fn column(&self, c: usize) -> &[f64] {
        &self.basis[c * self.n..(c + 1) * self.n]
    }

    /// `x = x_p + N z` into `out` (length `n`; `z` of length `n − m`).
    pub fn expand(&self, z: &[f64], out: &mut [f64]) {
        let n = self.n;
        out[..n].copy_from_slice(&self.particular[..n]);
        for (c, &zc) in z.iter().enumerate().take(self.dim()) {
            let col = &self.basis[c * n..(c + 1) * n];
            for i in 0..n {
                out[i] += zc * col[i];
            }
        }
    }
}
