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
    let data = a.as_mut_slice();
    for j in 0..n {
        // Left-looking: column j −= Σ_{k<j} L[j,k]·L[j.., k] (contiguous columns).
        let (done, rest) = data.split_at_mut(j * n);
        let colj = &mut rest[..n];
        for k in 0..j {
            let colk = &done[k * n..(k + 1) * n];
            let ljk = colk[j];
            if ljk != 0.0 {
                for (x, l) in colj[j..].iter_mut().zip(&colk[j..]) {
                    *x -= ljk * l;
                }
            }
        }
        let d = colj[j];
        if d.is_nan() || d <= 0.0 || !d.is_finite() {
            return Err(RobotError::NotPositiveDefinite { row: j, pivot: d });
        }
        let d = d.sqrt();
        colj[j] = d;
        let inv = 1.0 / d;
        for x in colj[j + 1..].iter_mut() {
            *x *= inv;
        }
    }
    Ok(())
}

/// Forward substitution `L·y = b` in place (column-oriented, contiguous column access).
pub fn cholesky_forward_in_place(l: &DMatrix<f64>, b: &mut [f64]) {
    let n = l.nrows();
    let data = l.as_slice();
    let b = &mut b[..n];
    for k in 0..n {
        let col = &data[k * n..(k + 1) * n];
        let x = b[k] / col[k];
        b[k] = x;
        for (bi, li) in b[k + 1..].iter_mut().zip(&col[k + 1..]) {
            *bi -= li * x;
        }
    }
}

/// Backward substitution `Lᵀ·x = y` in place (dot products with contiguous columns of `L`).
pub fn cholesky_backward_in_place(l: &DMatrix<f64>, y: &mut [f64]) {
    let n = l.nrows();
    let data = l.as_slice();
    let y = &mut y[..n];
    for i in (0..n).rev() {
        let col = &data[i * n..(i + 1) * n];
        let s: f64 = col[i + 1..].iter().zip(&y[i + 1..]).map(|(a, b)| a * b).sum();
        y[i] = (y[i] - s) / col[i];
    }
}

/// Solves `L·Lᵀ·x = b` in place (`b` has length ≥ n), with `l` from [`cholesky_in_place`].
pub fn cholesky_solve_in_place(l: &DMatrix<f64>, b: &mut [f64]) {
    cholesky_forward_in_place(l, b);
    cholesky_backward_in_place(l, b);
}
