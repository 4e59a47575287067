//! Input validation shared by the constructors of this crate (never used on the hot path).

use ocp_core::error::check_finite;
use ocp_core::{ControlBounds, DMatrix, DVector, Location, OcpError, Result};

/// Checks that `m` is `rows × cols` and finite; `rows_what` / `cols_what` name the dimension in
/// the error (`"rows of A"`, `"columns of A"`), `what` names the matrix for non-finite entries.
pub(crate) fn check_matrix(
    what: &'static str,
    rows_what: &'static str,
    cols_what: &'static str,
    location: &Location,
    m: &DMatrix<f64>,
    rows: usize,
    cols: usize,
) -> Result<()> {
    if m.nrows() != rows {
        return Err(OcpError::Dimension {
            what: rows_what,
            location: location.clone(),
            expected: rows,
            found: m.nrows(),
        });
    }
    if m.ncols() != cols {
        return Err(OcpError::Dimension {
            what: cols_what,
            location: location.clone(),
            expected: cols,
            found: m.ncols(),
        });
    }
    check_finite(what, location.clone(), m.as_slice())
}

/// Checks that `v` has `n` finite entries.
pub(crate) fn check_dvector(what: &'static str, location: &Location, v: &DVector<f64>, n: usize) -> Result<()> {
    ocp_core::error::check_vector(what, location.clone(), v.as_slice(), n)
}

/// Checks that a square matrix is symmetric up to round-off (`|M − Mᵀ| ≤ 1e-10·(1 + |M|∞)`).
pub(crate) fn check_symmetric(what: &str, location: &Location, m: &DMatrix<f64>) -> Result<()> {
    let scale = 1.0 + m.iter().fold(0.0f64, |a, b| a.max(b.abs()));
    for j in 0..m.ncols() {
        for i in 0..j {
            if (m[(i, j)] - m[(j, i)]).abs() > 1e-10 * scale {
                return Err(OcpError::InvalidArgument(format!(
                    "{what} of {location} must be symmetric: {what}[({i},{j})] = {} but {what}[({j},{i})] = {}",
                    m[(i, j)],
                    m[(j, i)]
                )));
            }
        }
    }
    Ok(())
}

/// Checks that control bounds have `nu` entries.
pub(crate) fn check_bounds(bounds: &ControlBounds, location: &Location, nu: usize) -> Result<()> {
    if bounds.len() != nu {
        return Err(OcpError::Dimension {
            what: "control bounds",
            location: location.clone(),
            expected: nu,
            found: bounds.len(),
        });
    }
    Ok(())
}

/// Checks that a scalar parameter is finite and strictly positive.
pub(crate) fn check_positive(what: &str, location: &Location, v: f64) -> Result<()> {
    if !(v.is_finite() && v > 0.0) {
        return Err(OcpError::InvalidArgument(format!("{what} of {location} must be finite and > 0, got {v}")));
    }
    Ok(())
}

/// Checks that a scalar parameter is finite and non-negative.
pub(crate) fn check_non_negative(what: &str, location: &Location, v: f64) -> Result<()> {
    if !(v.is_finite() && v >= 0.0) {
        return Err(OcpError::InvalidArgument(format!("{what} of {location} must be finite and ≥ 0, got {v}")));
    }
    Ok(())
}
