//! Zero-copy faer views of nalgebra's column-major buffers, for the Riccati kernels.

use faer::{MatMut, MatRef};
use ocp_core::DMatrix;

/// Read-only faer view of a whole nalgebra matrix.
#[inline]
pub(crate) fn fr(m: &DMatrix<f64>) -> MatRef<'_, f64> {
    MatRef::from_column_major_slice(m.as_slice(), m.nrows(), m.ncols())
}

/// Mutable faer view of a whole nalgebra matrix.
#[inline]
pub(crate) fn fm(m: &mut DMatrix<f64>) -> MatMut<'_, f64> {
    let (r, c) = m.shape();
    MatMut::from_column_major_slice_mut(m.as_mut_slice(), r, c)
}

/// Copies the strict lower triangle of a square matrix into its upper triangle.
#[inline]
pub(crate) fn symmetrize_from_lower(m: &mut DMatrix<f64>) {
    let n = m.nrows();
    for j in 0..n {
        for i in j + 1..n {
            m[(j, i)] = m[(i, j)];
        }
    }
}
