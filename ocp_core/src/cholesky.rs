//! The dense Cholesky factorisation `A = L·Lᵀ` in place and its triangular solves, without
//! allocation, on column-major slices: the one every crate uses (the solvers' `Quu` and box-QP
//! Hessians, a client's mass matrices). Generic over the lane arithmetic ([`Arith`]) so the
//! solvers' kernels run it with AVX2 + FMA; [`Plain`](crate::simd::Plain) gives separate
//! multiplies and adds.

use crate::simd::{axpy, Arith};
use std::fmt;

/// A pivot `d_j = A_jj − Σ_{k<j} L_jk²` that is not positive (or not finite): the matrix is not
/// positive definite, first seen at row `row`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NotPositiveDefinite {
    /// The row (and column) of the failed pivot.
    pub row: usize,
    /// Its value.
    pub pivot: f64,
}

impl fmt::Display for NotPositiveDefinite {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "not positive definite: pivot {} at row {}", self.pivot, self.row)
    }
}

impl std::error::Error for NotPositiveDefinite {}

/// Factors the symmetric positive-definite `n × n` matrix in `l` (column-major; only its lower
/// triangle is read) in place: on success the lower triangle holds `L` with `A = L·Lᵀ`, the strict
/// upper triangle is untouched. Right-looking: for each `k`, `L_kk = √d_k`, `L_ik = A_ik / L_kk`,
/// then `A_ij −= L_ik·L_jk` for `i ≥ j > k` (zero `L_jk` skipped, so sparse blocks cost less).
/// The error names the first pivot that is not positive or not finite.
#[inline(always)]
pub fn factor_in_place<A: Arith>(l: &mut [f64], n: usize) -> Result<(), NotPositiveDefinite> {
    debug_assert!(l.len() >= n * n);
    for k in 0..n {
        let d = l[k * n + k];
        if d <= 0.0 || !d.is_finite() {
            return Err(NotPositiveDefinite { row: k, pivot: d });
        }
        let d = d.sqrt();
        l[k * n + k] = d;
        let inv = 1.0 / d;
        for x in &mut l[k * n + k + 1..k * n + n] {
            *x *= inv;
        }
        for j in k + 1..n {
            let ljk = l[k * n + j];
            if ljk != 0.0 {
                let (head, tail) = l.split_at_mut(j * n);
                axpy::<A>(&mut tail[j..n], -ljk, &head[k * n + j..k * n + n]);
            }
        }
    }
    Ok(())
}

/// Forward substitution `L·y = b` in place (`b` of length ≥ `n`), `L` from [`factor_in_place`].
pub fn solve_lower_in_place(l: &[f64], n: usize, b: &mut [f64]) {
    let b = &mut b[..n];
    for k in 0..n {
        let col = &l[k * n..(k + 1) * n];
        let x = b[k] / col[k];
        b[k] = x;
        for (bi, li) in b[k + 1..].iter_mut().zip(&col[k + 1..]) {
            *bi -= li * x;
        }
    }
}

/// Backward substitution `Lᵀ·x = y` in place (`y` of length ≥ `n`): dot products with the
/// contiguous columns of `L`.
pub fn solve_upper_in_place(l: &[f64], n: usize, y: &mut [f64]) {
    let y = &mut y[..n];
    for i in (0..n).rev() {
        let col = &l[i * n..(i + 1) * n];
        let s: f64 = col[i + 1..].iter().zip(&y[i + 1..]).map(|(a, b)| a * b).sum();
        y[i] = (y[i] - s) / col[i];
    }
}

/// Solves `L·Lᵀ·x = b` in place (`b` of length ≥ `n`).
pub fn solve_in_place(l: &[f64], n: usize, b: &mut [f64]) {
    solve_lower_in_place(l, n, b);
    solve_upper_in_place(l, n, b);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::simd::Plain;
    use nalgebra::DMatrix;

    fn spd(n: usize) -> DMatrix<f64> {
        let g = DMatrix::from_fn(n, n, |i, j| ((i * 7 + j * 3) % 11) as f64 / 11.0 - 0.4);
        &g * g.transpose() + DMatrix::identity(n, n) * 0.5
    }

    #[test]
    fn the_factor_reproduces_the_matrix_and_the_solve_inverts_it() {
        for n in [1, 3, 4, 5, 9, 18] {
            let a = spd(n);
            let mut l = a.clone();
            factor_in_place::<Plain>(l.as_mut_slice(), n).unwrap();
            let lower = l.lower_triangle();
            assert!((&lower * lower.transpose() - &a).amax() < 1e-12 * a.amax(), "n = {n}");
            let x: Vec<f64> = (0..n).map(|i| i as f64 - 1.5).collect();
            let mut b = (&a * nalgebra::DVector::from_column_slice(&x)).as_slice().to_vec();
            solve_in_place(l.as_slice(), n, &mut b);
            for (bi, xi) in b.iter().zip(&x) {
                assert!((bi - xi).abs() < 1e-10, "n = {n}");
            }
        }
    }

    #[test]
    fn a_matrix_that_is_not_positive_definite_names_its_pivot() {
        let mut a = DMatrix::from_row_slice(3, 3, &[4.0, 2.0, 0.0, 2.0, 1.0, 0.0, 0.0, 0.0, 1.0]);
        let e = factor_in_place::<Plain>(a.as_mut_slice(), 3).unwrap_err();
        assert_eq!(e.row, 1);
        assert!(e.pivot.abs() < 1e-15);
        let mut nan = DMatrix::from_element(2, 2, f64::NAN);
        assert_eq!(factor_in_place::<Plain>(nan.as_mut_slice(), 2).unwrap_err().row, 0);
    }
}
