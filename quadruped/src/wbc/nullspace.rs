//! Elimination of linear equality constraints by a null-space basis (Householder QR), allocation-free.
//!
//! For `C x = e` with `C` (`m × n`, full row rank `m ≤ n`): factor `Cᵀ = Q [R; 0]` (Householder,
//! `Q = H₀H₁⋯H_{m−1}` orthogonal, `R` upper triangular `m × m`). Every solution is
//!
//! `x = x_p + N z`,  `x_p = Q [R⁻ᵀe; 0]` (the minimum-norm solution),  `N = Q [0; I_{n−m}]`,
//!
//! with `N` orthonormal (`NᵀN = I`) and `C N = 0`. A QP in `x` with these equalities becomes an
//! inequality-only QP in `z ∈ ℝⁿ⁻ᵐ`.
//!
//! Storage is row-major in the long dimension (`Cᵀ` as `n` rows of `m`, `N` as `n` rows of
//! `n − m`), so that the independent dot products of a Householder step — one per remaining column
//! of `Cᵀ`, one per basis column — run four at a time along contiguous rows. Each of them still
//! sums its terms in index order, so the results are those of the column-by-column algorithm.

use super::error::WbcError;

/// Householder QR workspace for up to `m_max` equalities on `n_max` unknowns.
#[derive(Clone, Debug)]
pub struct NullSpace {
    n_max: usize,
    m_max: usize,
    n: usize,
    m: usize,
    /// `Cᵀ` row-major (`n × m`, entry `(i, j) = C[j][i]` at `i·m + j`); after [`Self::factor`] the
    /// Householder vectors on and below the diagonal and `R` above it.
    a: Vec<f64>,
    rdiag: Vec<f64>,
    beta: Vec<f64>,
    /// The Householder vector of the current step (rows `k..n` of column `k`).
    v: Vec<f64>,
    /// `N` row-major (`n × (n − m)`): entry `(i, c)` at `i·(n − m) + c`.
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
            v: vec![0.0; n_max],
            basis: vec![0.0; n_max * n_max],
            particular: vec![0.0; n_max],
        }
    }

    /// Sets the sizes (`m ≤ n`) and zeroes `C`; entries are then set with [`Self::set`] or
    /// [`Self::set_row`].
    pub fn reset(&mut self, n: usize, m: usize) -> Result<(), WbcError> {
        if n > self.n_max || m > self.m_max || m > n {
            return Err(WbcError::WrongSize { what: "equality system (n, m)", expected: self.n_max, got: n.max(m) });
        }
        self.n = n;
        self.m = m;
        self.a[..n * m].fill(0.0);
        Ok(())
    }

    /// `C[row][col] = value` (`row < m`, `col < n`).
    pub fn set(&mut self, row: usize, col: usize, value: f64) {
        debug_assert!(row < self.m && col < self.n);
        self.a[col * self.m + row] = value;
    }

    /// Row `row` of `C` from `values` (length `n`).
    pub fn set_row(&mut self, row: usize, values: &[f64]) {
        for (col, &v) in values.iter().enumerate().take(self.n) {
            self.set(row, col, v);
        }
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
            let norm = (k..n).map(|i| self.a[i * m + k] * self.a[i * m + k]).sum::<f64>().sqrt();
            let alpha = if self.a[k * m + k] > 0.0 { -norm } else { norm };
            self.rdiag[k] = alpha;
            if norm == 0.0 || norm <= 1e-10 * rmax {
                return Err(WbcError::RankDeficient { column: k, pivot: norm });
            }
            rmax = rmax.max(norm);
            self.a[k * m + k] -= alpha;
            let vtv: f64 = (k..n).map(|i| self.a[i * m + k] * self.a[i * m + k]).sum();
            let beta = 2.0 / vtv;
            self.beta[k] = beta;
            // columns j > k: a_j ← a_j − β (v·a_j) v, with v the column k from row k down
            let v = &mut self.v[..n - k];
            for (vi, i) in v.iter_mut().zip(k..n) {
                *vi = self.a[i * m + k];
            }
            reflect(v, beta, &mut self.a[k * m..n * m], m, k + 1..m);
        }
        // R[k][j] (j > k) is stored at a[k·m + j]; forward substitution Rᵀ y = e.
        let mut xp = std::mem::take(&mut self.particular);
        xp[..n].fill(0.0);
        for k in 0..m {
            let mut s = e[k];
            for i in 0..k {
                s -= self.a[i * m + k] * xp[i];
            }
            xp[k] = s / self.rdiag[k];
        }
        self.apply_q(&mut xp[..n]);
        self.particular = xp;
        self.compute_basis();
        Ok(())
    }

    /// `N = Q [0; I]`: the reflections `H_{m−1}, …, H₀` applied to all basis columns at once.
    fn compute_basis(&mut self) {
        let (n, m) = (self.n, self.m);
        let nz = n - m;
        let basis = &mut self.basis[..n * nz];
        basis.fill(0.0);
        for c in 0..nz {
            basis[(m + c) * nz + c] = 1.0;
        }
        for k in (0..m).rev() {
            let v = &mut self.v[..n - k];
            for (vi, i) in v.iter_mut().zip(k..n) {
                *vi = self.a[i * m + k];
            }
            reflect(v, self.beta[k], &mut basis[k * nz..], nz, 0..nz);
        }
    }

    /// `w ← Q w = H₀(H₁(⋯H_{m−1} w))`.
    fn apply_q(&self, w: &mut [f64]) {
        let (n, m) = (self.n, self.m);
        for k in (0..m).rev() {
            let mut s = 0.0;
            for i in k..n {
                s += self.a[i * m + k] * w[i];
            }
            s *= self.beta[k];
            for i in k..n {
                w[i] -= s * self.a[i * m + k];
            }
        }
    }

    /// The particular solution `x_p` (length `n`).
    pub fn particular(&self) -> &[f64] {
        &self.particular[..self.n]
    }

    /// Row `i` of `N` (length `n − m`).
    pub fn basis_row(&self, i: usize) -> &[f64] {
        let nz = self.dim();
        &self.basis[i * nz..(i + 1) * nz]
    }

    /// Entry `(i, c)` of `N`.
    pub fn basis(&self, i: usize, c: usize) -> f64 {
        self.basis[i * self.dim() + c]
    }

    /// `x = x_p + N z` into `out` (length `n`; `z` of length `n − m`).
    pub fn expand(&self, z: &[f64], out: &mut [f64]) {
        let n = self.n;
        out[..n].copy_from_slice(&self.particular[..n]);
        for (i, o) in out[..n].iter_mut().enumerate() {
            for (zc, b) in z.iter().zip(self.basis_row(i)) {
                *o += zc * b;
            }
        }
    }
}

/// One Householder reflection `y_c ← y_c − β (v·y_c) v` of the columns `cols` of the row-major
/// block `y` (row `i` of the block at `i·stride`, one row per entry of `v`). The columns go four
/// at a time with their dot products in registers; each dot product is summed in row order from
/// `0`, as a column-by-column loop would.
fn reflect(v: &[f64], beta: f64, y: &mut [f64], stride: usize, cols: std::ops::Range<usize>) {
    let mut c = cols.start;
    while c < cols.end {
        match cols.end - c {
            1 => reflect_tile::<1>(v, beta, y, stride, c),
            2 => reflect_tile::<2>(v, beta, y, stride, c),
            3 => reflect_tile::<3>(v, beta, y, stride, c),
            _ => reflect_tile::<4>(v, beta, y, stride, c),
        }
        c += 4;
    }
}

/// [`reflect`] on the `W` columns from `c`.
#[inline(always)]
fn reflect_tile<const W: usize>(v: &[f64], beta: f64, y: &mut [f64], stride: usize, c: usize) {
    let mut s = [0.0f64; W];
    for (i, &vi) in v.iter().enumerate() {
        let row = &y[i * stride + c..i * stride + c + W];
        for w in 0..W {
            s[w] += vi * row[w];
        }
    }
    for sw in s.iter_mut() {
        *sw *= beta;
    }
    for (i, &vi) in v.iter().enumerate() {
        let row = &mut y[i * stride + c..i * stride + c + W];
        for w in 0..W {
            row[w] -= s[w] * vi;
        }
    }
}
