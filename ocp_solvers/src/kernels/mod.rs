//! Small dense kernels of the Riccati pass, written in column (axpy) form so LLVM vectorises them,
//! and compiled twice: with AVX2 + FMA (selected at run time when the CPU has them) and for the
//! baseline target. At the block sizes of optimal control (6–40) they beat general-purpose GEMM
//! dispatch, whose per-call cost dominates there (see `docs/solvers.md`, Performance).
//!
//! All matrices are column-major slices: entry `(i, j)` of an `r × c` matrix is `m[j·r + i]`.

pub(crate) use ocp_core::simd::{axpy, fma_available, Arith, Fused, Plain};

mod gemm;
mod gemm_avx512;
use gemm::extent;
#[cfg(test)]
pub(crate) use gemm::gemm_nn;
pub(crate) use gemm::{gemm, Init};

mod ldl;
pub(crate) use ldl::{ldl4, solve_panels, solve_scalar};

mod sparse;
pub(crate) use sparse::{column_masks, gemm_runs, gemm_sparse, gemv_t_sparse, MAX_SPARSE_ROWS};

/// Copies the strict lower triangle of a square matrix into its upper triangle.
#[inline]
pub(crate) fn symmetrize_from_lower(m: &mut nalgebra::DMatrix<f64>) {
    let n = m.nrows();
    for j in 0..n {
        for i in j + 1..n {
            m[(j, i)] = m[(i, j)];
        }
    }
}

/// Four columns `x[o + q·ld..][..4]`, `q < 4` (no closures: they would not inherit the target
/// features of the caller).
#[inline(always)]
fn load4<A: Arith>(x: &[f64], o: usize, ld: usize) -> [A::R; 4] {
    [A::load(&x[o..]), A::load(&x[o + ld..]), A::load(&x[o + 2 * ld..]), A::load(&x[o + 3 * ld..])]
}

/// `dst = srcᵀ` for an `r × c` source (leading dimension `lds`) into a `c × r` destination
/// (leading dimension `ldd`): 4×4 register transposes, scalar edges.
#[inline(always)]
pub(crate) fn transpose<A: Arith>(dst: &mut [f64], ldd: usize, src: &[f64], lds: usize, r: usize, c: usize) {
    assert!(src.len() >= extent(r, c, lds) && dst.len() >= extent(c, r, ldd));
    let (r4, c4) = (r / 4 * 4, c / 4 * 4);
    let (sp, dp) = (src.as_ptr(), dst.as_mut_ptr());
    for j in (0..c4).step_by(4) {
        for i in (0..r4).step_by(4) {
            // SAFETY: source rows i..i + 4 ≤ r of columns j..j + 4 ≤ c and destination rows
            // j..j + 4 ≤ c of columns i..i + 4 ≤ r lie within the extents checked above.
            unsafe {
                let t = A::transpose4([
                    A::loadp(sp.add(j * lds + i)),
                    A::loadp(sp.add((j + 1) * lds + i)),
                    A::loadp(sp.add((j + 2) * lds + i)),
                    A::loadp(sp.add((j + 3) * lds + i)),
                ]);
                for (q, tq) in t.into_iter().enumerate() {
                    A::storep(dp.add((i + q) * ldd + j), tq);
                }
            }
        }
    }
    for j in 0..c {
        let i0 = if j < c4 { r4 } else { 0 };
        for i in i0..r {
            dst[i * ldd + j] = src[j * lds + i];
        }
    }
}

/// Mirrors the lower triangle of an `n × n` column-major matrix into its upper triangle
/// (off-diagonal 4×4 blocks through register transposes).
#[inline(always)]
pub(crate) fn symmetrize_lower<A: Arith>(m: &mut [f64], n: usize) {
    let n4 = n / 4 * 4;
    for j in (0..n4).step_by(4) {
        for i in (j + 4..n4).step_by(4) {
            let t = A::transpose4(load4::<A>(m, j * n + i, n));
            for (q, tq) in t.into_iter().enumerate() {
                A::store(&mut m[(i + q) * n + j..], tq);
            }
        }
    }
    for j in 0..n {
        // diagonal blocks and the edge rows below the last full block
        let i_end = if j < n4 { j / 4 * 4 + 4 } else { n };
        for i in j + 1..i_end {
            m[i * n + j] = m[j * n + i];
        }
        if j < n4 {
            for i in n4..n {
                m[i * n + j] = m[j * n + i];
            }
        }
    }
}

/// Runs `$body` with the constant `$i` bound to each of the listed indices, in order: nested
/// loops whose trip counts depend on an outer index are not fully unrolled by LLVM, so arrays of
/// registers indexed by both would live on the stack; with `$i` constant they stay in registers.
macro_rules! for_each_const {
    ($i:ident in [$($n:literal)*] $body:block) => {
        $({
            const $i: usize = $n;
            $body
        })*
    };
}

pub(crate) use for_each_const;

/// Solves `R·(L·Lᵀ) = B` in place (`R` is `m × n` holding `B`; `L` is the `n × n` Cholesky factor),
/// i.e. `R = B·Quu⁻¹`: the transposed gains `[K k]ᵀ` when `B = [Qux | Qu]ᵀ`.
#[inline(always)]
pub(crate) fn solve_right_llt<A: Arith>(r: &mut [f64], l: &[f64], m: usize, n: usize) {
    // Y·Lᵀ = B: Y[:, i] = (B[:, i] − Σ_{j<i} L[i, j]·Y[:, j]) / L[i, i]
    for i in 0..n {
        let (done, rest) = r.split_at_mut(i * m);
        let ri = &mut rest[..m];
        for j in 0..i {
            axpy::<A>(ri, -l[j * n + i], &done[j * m..(j + 1) * m]);
        }
        let inv = 1.0 / l[i * n + i];
        ri.iter_mut().for_each(|a| *a *= inv);
    }
    // R·L = Y: R[:, j] = (Y[:, j] − Σ_{i>j} L[i, j]·R[:, i]) / L[j, j]
    for j in (0..n).rev() {
        let (head, done) = r.split_at_mut((j + 1) * m);
        let rj = &mut head[j * m..];
        for i in j + 1..n {
            axpy::<A>(rj, -l[j * n + i], &done[(i - j - 1) * m..(i - j) * m]);
        }
        let inv = 1.0 / l[j * n + j];
        rj.iter_mut().for_each(|a| *a *= inv);
    }
}

/// Runs `$body` (a generic function call with `$A: Arith`) through the AVX2 + FMA instantiation
/// (also compiled with POPCNT and BMI1/2 for the sparsity masks' bit counts and scans)
/// when available, the baseline one otherwise.
macro_rules! dispatch {
    ($name:ident, fn($($arg:ident: $ty:ty),* $(,)?) -> $ret:ty, $generic:ident) => {
        pub(crate) fn $name($($arg: $ty),*) -> $ret {
            #[cfg(target_arch = "x86_64")]
            {
                #[target_feature(enable = "avx2,fma,popcnt,bmi1,bmi2")]
                unsafe fn fused($($arg: $ty),*) -> $ret {
                    $generic::<$crate::kernels::Fused>($($arg),*)
                }
                if $crate::kernels::fma_available() {
                    // SAFETY: the CPU supports AVX2, FMA, POPCNT and BMI1/2 (checked at run time).
                    return unsafe { fused($($arg),*) };
                }
            }
            $generic::<$crate::kernels::Plain>($($arg),*)
        }
    };
}
pub(crate) use dispatch;

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::DMatrix;
    use ocp_core::cholesky::factor_in_place;

    #[test]
    fn gemm_cholesky_and_solve_match_nalgebra() {
        let a = DMatrix::from_fn(5, 3, |i, j| (i as f64 * 0.7 - j as f64 * 1.3).sin());
        let b = DMatrix::from_fn(3, 4, |i, j| (i as f64 + 2.0 * j as f64).cos());
        let mut c = DMatrix::from_element(5, 4, 1.0);
        gemm_nn::<Plain>(c.as_mut_slice(), a.as_slice(), b.as_slice(), 5, 3, 4, 2.0, false);
        let expected = DMatrix::from_element(5, 4, 1.0) + (&a * &b) * 2.0;
        assert!((c - expected).amax() < 1e-14);

        let g = DMatrix::from_fn(4, 4, |i, j| ((i * 4 + j) as f64 * 0.37).sin());
        let spd = &g * g.transpose() + DMatrix::identity(4, 4);
        let mut l = spd.clone();
        assert!(factor_in_place::<Fused>(l.as_mut_slice(), 4).is_ok());
        let l = l.lower_triangle();
        assert!((&l * l.transpose() - &spd).amax() < 1e-13);
        let bm = DMatrix::from_fn(3, 4, |i, j| (i + j) as f64);
        let mut r = bm.clone();
        solve_right_llt::<Plain>(r.as_mut_slice(), l.as_slice(), 3, 4);
        assert!((r * &spd - bm).amax() < 1e-12);
        let mut not_pd = -DMatrix::<f64>::identity(2, 2);
        assert!(factor_in_place::<Plain>(not_pd.as_mut_slice(), 2).is_err());
    }

    fn check_register_kernels<A: Arith>() {
        // gemm with leading dimensions, an initial matrix, the lower flag and every column remainder
        for (m, k, n) in [(5, 3, 4), (12, 12, 12), (13, 7, 6), (24, 12, 1), (9, 4, 11)] {
            let a = DMatrix::from_fn(m + 2, k, |i, j| (i as f64 * 0.7 - j as f64 * 1.3).sin());
            let b = DMatrix::from_fn(k + 1, n, |i, j| (i as f64 + 2.0 * j as f64).cos());
            let c0 = DMatrix::from_fn(m + 3, n, |i, j| (i * 3 + j) as f64 * 0.1);
            let mut c = DMatrix::from_element(m + 1, n, f64::NAN);
            let (ldc, lda, ldb, ld0) = (m + 1, m + 2, k + 1, m + 3);
            gemm::<A>(
                c.as_mut_slice(),
                ldc,
                Init::From(&c0.as_slice()[1..], ld0),
                &a.as_slice()[2..],
                lda,
                b.as_slice(),
                ldb,
                m - 1,
                k,
                n,
                -2.0,
                false,
            );
            let expected = c0.view((1, 0), (m - 1, n)) - a.view((2, 0), (m - 1, k)) * b.view((0, 0), (k, n)) * 2.0;
            assert!((c.view((0, 0), (m - 1, n)) - &expected).amax() < 1e-13, "{m} {k} {n}");
            let mut cl = DMatrix::from_element(m, n, 0.5);
            gemm::<A>(cl.as_mut_slice(), m, Init::Acc, a.as_slice(), lda, b.as_slice(), ldb, m, k, n, 1.0, true);
            let full = DMatrix::from_element(m, n, 0.5) + a.view((0, 0), (m, k)) * b.view((0, 0), (k, n));
            for j in 0..n {
                for i in j..m {
                    assert!((cl[(i, j)] - full[(i, j)]).abs() < 1e-13);
                }
            }
            let mut z = DMatrix::from_element(m, n, 7.0);
            gemm::<A>(z.as_mut_slice(), m, Init::Zero, a.as_slice(), lda, b.as_slice(), ldb, m, k, n, 1.0, false);
            assert!((z - full.add_scalar(-0.5)).amax() < 1e-13);
        }
        // transpose and symmetrisation, sizes with and without remainders
        for (r, c) in [(4, 4), (12, 12), (7, 5), (3, 9)] {
            let s = DMatrix::from_fn(r + 1, c, |i, j| (i * 10 + j) as f64);
            let mut d = DMatrix::zeros(c + 2, r);
            transpose::<A>(&mut d.as_mut_slice()[1..], c + 2, s.as_slice(), r + 1, r, c);
            assert_eq!(d.view((1, 0), (c, r)), s.view((0, 0), (r, c)).transpose());
        }
        for n in [1, 4, 7, 12, 13] {
            let lower = DMatrix::from_fn(n, n, |i, j| if i >= j { (i * 31 + j) as f64 } else { -1.0 });
            let mut m = lower.clone();
            symmetrize_lower::<A>(m.as_mut_slice(), n);
            assert_eq!(m, m.transpose());
            assert_eq!(m.lower_triangle(), lower.lower_triangle());
        }
        let t = A::transpose4([
            A::load(&[0.0, 1.0, 2.0, 3.0]),
            A::load(&[4.0, 5.0, 6.0, 7.0]),
            A::load(&[8.0, 9.0, 10.0, 11.0]),
            A::load(&[12.0, 13.0, 14.0, 15.0]),
        ]);
        let mut row = [0.0; 4];
        A::store(&mut row, t[1]);
        assert_eq!(row, [1.0, 5.0, 9.0, 13.0]);
    }

    #[test]
    fn register_kernels_match_nalgebra() {
        check_register_kernels::<Plain>();
        if fma_available() {
            check_register_kernels::<Fused>();
        }
    }
}
