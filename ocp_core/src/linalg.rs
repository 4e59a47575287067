//! Linear-algebra vocabulary shared by every crate: nalgebra dynamic vectors and matrices,
//! column-major and contiguous (so the solvers' kernels work on their slices without copying).

pub use nalgebra::{DMatrix, DMatrixView, DMatrixViewMut, DVector, DVectorView, DVectorViewMut};

/// How a Jacobian routine writes into its output block.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AssignOp {
    /// `out = J`.
    Set,
    /// `out += J`.
    Add,
    /// `out -= J`.
    Sub,
}

/// Which argument of a two-argument manifold function a Jacobian is taken against.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Argument {
    /// The first argument (`x0` of `diff`, `x` of `integrate`).
    First,
    /// The second argument (`x1` of `diff`, `dx` of `integrate`).
    Second,
}

/// A read-only column view of a slice.
pub fn vview(x: &[f64]) -> DVectorView<'_, f64> {
    DVectorView::from_slice(x, x.len())
}

/// A mutable column view of a slice.
pub fn vview_mut(x: &mut [f64]) -> DVectorViewMut<'_, f64> {
    let n = x.len();
    DVectorViewMut::from_slice(x, n)
}

/// A mutable view of a whole matrix (the form the manifold Jacobian routines write into).
pub fn mview_mut(m: &mut DMatrix<f64>) -> DMatrixViewMut<'_, f64> {
    let shape = m.shape();
    m.view_mut((0, 0), shape)
}

/// Writes `s·I` into a square block with the given assignment.
pub fn assign_scaled_identity(out: &mut DMatrixViewMut<'_, f64>, s: f64, op: AssignOp) {
    let n = out.nrows().min(out.ncols());
    if op == AssignOp::Set {
        out.fill(0.0);
    }
    let s = if op == AssignOp::Sub { -s } else { s };
    for i in 0..n {
        out[(i, i)] += s;
    }
}

/// Writes `src` into `out` with the given assignment.
pub fn assign_block(out: &mut DMatrixViewMut<'_, f64>, src: &DMatrixView<'_, f64>, op: AssignOp) {
    match op {
        AssignOp::Set => out.copy_from(src),
        AssignOp::Add => *out += src,
        AssignOp::Sub => *out -= src,
    }
}

/// `dst = src` for short slices (a block column): for up to 32 entries, moves of constant
/// length instead of a `memcpy` call, whose overhead exceeds the copy of a dozen entries.
/// Panics when the lengths differ.
#[inline]
pub fn copy_short(dst: &mut [f64], src: &[f64]) {
    assert_eq!(dst.len(), src.len(), "copy_short: lengths differ");
    let n = src.len();
    if n > 32 {
        dst.copy_from_slice(src);
        return;
    }
    // two overlapping constant-length copies cover any n in [k, 2k]
    macro_rules! two {
        ($k:literal) => {{
            let (a, b): ([f64; $k], [f64; $k]) =
                (src[..$k].try_into().expect("length checked"), src[n - $k..].try_into().expect("length checked"));
            dst[..$k].copy_from_slice(&a);
            dst[n - $k..].copy_from_slice(&b);
        }};
    }
    match n {
        0 => {}
        1 => dst[0] = src[0],
        2..=3 => two!(2),
        4..=7 => two!(4),
        8..=15 => two!(8),
        _ => two!(16),
    }
}

/// `dst[r0.., c0..] = src` (whole `src`): column by column, with constant-length moves for
/// columns of up to 24 rows (the length is dispatched once per block, not once per column).
/// Panics when `src` does not fit at `(r0, c0)`.
#[inline]
pub fn copy_block(dst: &mut DMatrix<f64>, r0: usize, c0: usize, src: &DMatrix<f64>) {
    let (ld, (nr, nc)) = (dst.nrows(), src.shape());
    assert!(r0 + nr <= ld && c0 + nc <= dst.ncols(), "copy_block: the block does not fit");
    let (d, s) = (dst.as_mut_slice(), src.as_slice());
    macro_rules! columns {
        ($($k:literal)*) => {
            match nr {
                0 => {}
                $($k => {
                    let (dp, sp) = (d.as_mut_ptr(), s.as_ptr());
                    for j in 0..nc {
                        // SAFETY: rows r0..r0 + nr ≤ ld of column c0 + j < ncols of `dst` and
                        // column j < nc of `src` (asserted above); distinct matrices
                        unsafe { std::ptr::copy_nonoverlapping(sp.add(j * $k), dp.add((c0 + j) * ld + r0), $k) };
                    }
                })*
                _ => {
                    for j in 0..nc {
                        d[(c0 + j) * ld + r0..][..nr].copy_from_slice(&s[j * nr..][..nr]);
                    }
                }
            }
        };
    }
    columns!(1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24);
}

/// `dst[r0.., c0..] = srcᵀ`. Panics when `srcᵀ` does not fit at `(r0, c0)`.
#[inline]
pub fn copy_block_transposed(dst: &mut DMatrix<f64>, r0: usize, c0: usize, src: &DMatrix<f64>) {
    let (ld, (nr, nc)) = (dst.nrows(), src.shape());
    assert!(r0 + nc <= ld && c0 + nr <= dst.ncols(), "copy_block_transposed: the block does not fit");
    if nr == 0 || nc == 0 {
        return;
    }
    let (d, s) = (dst.as_mut_slice(), src.as_slice());
    // row i of `src` (stride nr) into column c0 + i of `dst`
    for (i, col) in d[c0 * ld..(c0 + nr) * ld].chunks_exact_mut(ld).enumerate() {
        for (dj, sj) in col[r0..r0 + nc].iter_mut().zip(s[i..].iter().step_by(nr)) {
            *dj = *sj;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn copy_short_copies_every_length() {
        for n in 0..40 {
            let src: Vec<f64> = (0..n).map(|i| i as f64 + 0.5).collect();
            let mut dst = vec![-1.0; n];
            copy_short(&mut dst, &src);
            assert_eq!(dst, src, "n = {n}");
        }
    }

    #[test]
    fn blocks_are_copied_whole_and_in_place() {
        // every dispatched column length and the generic one
        for nr in [1, 3, 8, 12, 13, 24, 25, 30] {
            for nc in [0, 1, 2, 7] {
                let src = DMatrix::from_fn(nr, nc, |i, j| (100 * i + j) as f64 + 0.5);
                let mut dst = DMatrix::zeros(nr + 3, nc + 2);
                copy_block(&mut dst, 1, 2, &src);
                assert_eq!(dst.view((1, 2), (nr, nc)), src);
                assert_eq!(dst.sum(), src.sum());
                let mut dst = DMatrix::zeros(nc + 3, nr + 2);
                copy_block_transposed(&mut dst, 2, 1, &src);
                assert_eq!(dst.view((2, 1), (nc, nr)), src.transpose());
                assert_eq!(dst.sum(), src.sum());
            }
        }
    }
}
