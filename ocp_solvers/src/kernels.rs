//! Small dense kernels of the Riccati pass, written in column (axpy) form so LLVM vectorises them,
//! and compiled twice: with AVX2 + FMA (selected at run time when the CPU has them) and for the
//! baseline target. At the block sizes of optimal control (6–40) they beat general-purpose GEMM
//! dispatch (faer: ~8 µs per 12×12 node here, these kernels ~1 µs; see `docs/solvers.md`).
//!
//! All matrices are column-major slices: entry `(i, j)` of an `r × c` matrix is `m[j·r + i]`.

use std::sync::OnceLock;

/// Arithmetic of the kernels on 4-lane registers: AVX2 + FMA intrinsics, or plain arrays.
pub(crate) trait Arith {
    /// A 4-lane register.
    type R: Copy;
    /// `a·b + c` on scalars.
    fn madd(a: f64, b: f64, c: f64) -> f64;
    /// Loads 4 lanes from `x[0..4]`.
    fn load(x: &[f64]) -> Self::R;
    /// Stores 4 lanes into `y[0..4]`.
    fn store(y: &mut [f64], r: Self::R);
    /// Broadcasts a scalar.
    fn splat(a: f64) -> Self::R;
    /// `a·b + c` lane-wise.
    fn fmadd(a: Self::R, b: Self::R, c: Self::R) -> Self::R;
    /// `a + b` lane-wise.
    fn add(a: Self::R, b: Self::R) -> Self::R;
}

/// AVX2 + FMA (only inside `#[target_feature(enable = "avx2,fma")]` code).
pub(crate) struct Fused;
/// Separate multiply and add on arrays (baseline target).
pub(crate) struct Plain;

#[cfg(target_arch = "x86_64")]
impl Arith for Fused {
    type R = std::arch::x86_64::__m256d;
    #[inline(always)]
    fn madd(a: f64, b: f64, c: f64) -> f64 {
        a.mul_add(b, c)
    }
    #[inline(always)]
    fn load(x: &[f64]) -> Self::R {
        assert!(x.len() >= 4);
        // SAFETY: 4 readable lanes (checked above); AVX2 is enabled in every caller.
        unsafe { std::arch::x86_64::_mm256_loadu_pd(x.as_ptr()) }
    }
    #[inline(always)]
    fn store(y: &mut [f64], r: Self::R) {
        assert!(y.len() >= 4);
        // SAFETY: 4 writable lanes (checked above).
        unsafe { std::arch::x86_64::_mm256_storeu_pd(y.as_mut_ptr(), r) }
    }
    #[inline(always)]
    fn splat(a: f64) -> Self::R {
        // SAFETY: AVX is enabled in every caller.
        unsafe { std::arch::x86_64::_mm256_set1_pd(a) }
    }
    #[inline(always)]
    fn fmadd(a: Self::R, b: Self::R, c: Self::R) -> Self::R {
        // SAFETY: FMA is enabled in every caller.
        unsafe { std::arch::x86_64::_mm256_fmadd_pd(a, b, c) }
    }
    #[inline(always)]
    fn add(a: Self::R, b: Self::R) -> Self::R {
        // SAFETY: AVX is enabled in every caller.
        unsafe { std::arch::x86_64::_mm256_add_pd(a, b) }
    }
}

impl Arith for Plain {
    type R = [f64; 4];
    #[inline(always)]
    fn madd(a: f64, b: f64, c: f64) -> f64 {
        a * b + c
    }
    #[inline(always)]
    fn load(x: &[f64]) -> Self::R {
        [x[0], x[1], x[2], x[3]]
    }
    #[inline(always)]
    fn store(y: &mut [f64], r: Self::R) {
        y[..4].copy_from_slice(&r);
    }
    #[inline(always)]
    fn splat(a: f64) -> Self::R {
        [a; 4]
    }
    #[inline(always)]
    fn fmadd(a: Self::R, b: Self::R, c: Self::R) -> Self::R {
        [a[0] * b[0] + c[0], a[1] * b[1] + c[1], a[2] * b[2] + c[2], a[3] * b[3] + c[3]]
    }
    #[inline(always)]
    fn add(a: Self::R, b: Self::R) -> Self::R {
        [a[0] + b[0], a[1] + b[1], a[2] + b[2], a[3] + b[3]]
    }
}

/// True when the AVX2 + FMA instantiation can run on this CPU.
pub(crate) fn fma_available() -> bool {
    static FMA: OnceLock<bool> = OnceLock::new();
    *FMA.get_or_init(|| {
        #[cfg(target_arch = "x86_64")]
        {
            std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma")
        }
        #[cfg(not(target_arch = "x86_64"))]
        {
            false
        }
    })
}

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

/// `y += a·x`, 4 lanes at a time.
#[inline(always)]
pub(crate) fn axpy<A: Arith>(y: &mut [f64], a: f64, x: &[f64]) {
    let n = y.len().min(x.len());
    let s = A::splat(a);
    let mut i = 0;
    while i + 4 <= n {
        let r = A::fmadd(s, A::load(&x[i..]), A::load(&y[i..]));
        A::store(&mut y[i..], r);
        i += 4;
    }
    while i < n {
        y[i] = A::madd(a, x[i], y[i]);
        i += 1;
    }
}

/// Four output columns at once over rows `r0..m` (multiple-of-4 blocks, scalar tail):
/// `C[i, j+q] += α·Σ_p A[i, p]·B[p, j+q]`, `q < 4`. Eight independent accumulators hide the FMA
/// latency (one column at a time is latency-bound: a chain of `k` dependent FMAs).
#[inline(always)]
fn gemm_4cols<A: Arith>(c: &mut [f64], a: &[f64], b: &[f64], m: usize, k: usize, j: usize, r0: usize, alpha: f64) {
    let mut i = r0;
    while i + 8 <= m {
        let mut acc = [[A::splat(0.0); 2]; 4];
        for p in 0..k {
            let a0 = A::load(&a[p * m + i..]);
            let a1 = A::load(&a[p * m + i + 4..]);
            for q in 0..4 {
                let s = A::splat(alpha * b[(j + q) * k + p]);
                acc[q][0] = A::fmadd(s, a0, acc[q][0]);
                acc[q][1] = A::fmadd(s, a1, acc[q][1]);
            }
        }
        for q in 0..4 {
            let o = (j + q) * m + i;
            let c0 = A::add(A::load(&c[o..]), acc[q][0]);
            let c1 = A::add(A::load(&c[o + 4..]), acc[q][1]);
            A::store(&mut c[o..], c0);
            A::store(&mut c[o + 4..], c1);
        }
        i += 8;
    }
    if i + 4 <= m {
        let mut acc = [A::splat(0.0); 4];
        for p in 0..k {
            let a0 = A::load(&a[p * m + i..]);
            for q in 0..4 {
                acc[q] = A::fmadd(A::splat(alpha * b[(j + q) * k + p]), a0, acc[q]);
            }
        }
        for q in 0..4 {
            let o = (j + q) * m + i;
            let c0 = A::add(A::load(&c[o..]), acc[q]);
            A::store(&mut c[o..], c0);
        }
        i += 4;
    }
    while i < m {
        for q in 0..4 {
            let mut acc = 0.0;
            for p in 0..k {
                acc = A::madd(b[(j + q) * k + p], a[p * m + i], acc);
            }
            c[(j + q) * m + i] += alpha * acc;
        }
        i += 1;
    }
}

/// One output column over rows `r0..m`.
#[inline(always)]
fn gemm_1col<A: Arith>(c: &mut [f64], a: &[f64], b: &[f64], m: usize, k: usize, j: usize, r0: usize, alpha: f64) {
    let mut i = r0;
    while i + 4 <= m {
        let (mut e, mut o) = (A::splat(0.0), A::splat(0.0));
        let mut p = 0;
        while p + 2 <= k {
            e = A::fmadd(A::splat(b[j * k + p]), A::load(&a[p * m + i..]), e);
            o = A::fmadd(A::splat(b[j * k + p + 1]), A::load(&a[(p + 1) * m + i..]), o);
            p += 2;
        }
        if p < k {
            e = A::fmadd(A::splat(b[j * k + p]), A::load(&a[p * m + i..]), e);
        }
        let sum = A::add(e, o);
        let cur = A::load(&c[j * m + i..]);
        A::store(&mut c[j * m + i..], A::fmadd(A::splat(alpha), sum, cur));
        i += 4;
    }
    while i < m {
        let mut acc = 0.0;
        for p in 0..k {
            acc = A::madd(b[j * k + p], a[p * m + i], acc);
        }
        c[j * m + i] += alpha * acc;
        i += 1;
    }
}

/// `C += α·A·B` for an `m × k` matrix `A`, `k × n` `B` and `m × n` `C` (all column-major);
/// with `lower`, a column group starting at column `j` only computes rows `4⌊j/4⌋..m` (the lower
/// triangle and a few entries above it, so blocks start on 4-row boundaries).
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub(crate) fn gemm_nn<A: Arith>(
    c: &mut [f64],
    a: &[f64],
    b: &[f64],
    m: usize,
    k: usize,
    n: usize,
    alpha: f64,
    lower: bool,
) {
    let (c, a, b) = (&mut c[..m * n], &a[..m * k], &b[..k * n]);
    let mut j = 0;
    while j + 4 <= n {
        let r0 = if lower { (j.min(m) / 4) * 4 } else { 0 };
        gemm_4cols::<A>(c, a, b, m, k, j, r0, alpha);
        j += 4;
    }
    while j < n {
        let r0 = if lower { (j.min(m) / 4) * 4 } else { 0 };
        gemm_1col::<A>(c, a, b, m, k, j, r0, alpha);
        j += 1;
    }
}

/// In-place Cholesky `A = LLᵀ` of the lower triangle of an `n × n` matrix (right-looking,
/// column axpys). Returns false on a non-positive or non-finite pivot.
#[inline(always)]
pub(crate) fn cholesky<A: Arith>(l: &mut [f64], n: usize) -> bool {
    for k in 0..n {
        let d = l[k * n + k];
        if d <= 0.0 || !d.is_finite() {
            return false;
        }
        let d = d.sqrt();
        l[k * n + k] = d;
        let inv = 1.0 / d;
        for i in k + 1..n {
            l[k * n + i] *= inv;
        }
        for j in k + 1..n {
            let ljk = l[k * n + j];
            let (head, tail) = l.split_at_mut(j * n);
            axpy::<A>(&mut tail[j..n], -ljk, &head[k * n + j..k * n + n]);
        }
    }
    true
}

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
/// when available, the baseline one otherwise.
macro_rules! dispatch {
    ($name:ident, fn($($arg:ident: $ty:ty),*) -> $ret:ty, $generic:ident) => {
        pub(crate) fn $name($($arg: $ty),*) -> $ret {
            #[cfg(target_arch = "x86_64")]
            {
                #[target_feature(enable = "avx2,fma")]
                unsafe fn fused($($arg: $ty),*) -> $ret {
                    $generic::<$crate::kernels::Fused>($($arg),*)
                }
                if $crate::kernels::fma_available() {
                    // SAFETY: the CPU supports AVX2 and FMA (checked at run time).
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
        assert!(cholesky::<Fused>(l.as_mut_slice(), 4));
        let l = l.lower_triangle();
        assert!((&l * l.transpose() - &spd).amax() < 1e-13);
        let bm = DMatrix::from_fn(3, 4, |i, j| (i + j) as f64);
        let mut r = bm.clone();
        solve_right_llt::<Plain>(r.as_mut_slice(), l.as_slice(), 3, 4);
        assert!((r * &spd - bm).amax() < 1e-12);
        let mut not_pd = -DMatrix::<f64>::identity(2, 2);
        assert!(!cholesky::<Plain>(not_pd.as_mut_slice(), 2));
    }
}
