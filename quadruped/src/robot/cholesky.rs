//! Dense in-place Cholesky factorisation `A = L·Lᵀ` and triangular solves, without allocation.

use nalgebra::DMatrix;

use super::error::{Result, RobotError};

/// Factors the symmetric positive-definite `a` in place: on success its lower triangle holds `L`
/// (the strict upper triangle is left untouched). Column-oriented Cholesky–Crout, `O(n³/3)`.
pub fn cholesky_in_place(a: &mut DMatrix<f64>) -> Result<()> {
    let n = a.nrows();
    if a.ncols() != n {
        return Err(RobotError::WrongSize { what: "cholesky matrix (square)", expected: n * n, got: a.len() });
    }
    for j in 0..n {
        let mut d = a[(j, j)];
        for k in 0..j {
            d -= a[(j, k)] * a[(j, k)];
        }
        if d.is_nan() || d <= 0.0 || !d.is_finite() {
            return Err(RobotError::NotPositiveDefinite { row: j, pivot: d });
        }
        let d = d.sqrt();
        a[(j, j)] = d;
        let inv = 1.0 / d;
        for i in j + 1..n {
            let mut s = a[(i, j)];
            for k in 0..j {
                s -= a[(i, k)] * a[(j, k)];
            }
            a[(i, j)] = s * inv;
        }
    }
    Ok(())
}

/// Solves `L·Lᵀ·x = b` in place (`b` has length n), with `l` from [`cholesky_in_place`].
pub fn cholesky_solve_in_place(l: &DMatrix<f64>, b: &mut [f64]) {
    let n = l.nrows();
    for i in 0..n {
        let mut s = b[i];
        for k in 0..i {
            s -= l[(i, k)] * b[k];
        }
        b[i] = s / l[(i, i)];
    }
    for i in (0..n).rev() {
        let mut s = b[i];
        for k in i + 1..n {
            s -= l[(k, i)] * b[k];
        }
        b[i] = s / l[(i, i)];
    }
}
