//! Run-time CPU feature selection and the 4-lane arithmetic shared by the crates' vectorised
//! kernels.

use std::sync::OnceLock;

/// True when the CPU has AVX2 and FMA (and POPCNT, BMI1, BMI2), so kernels compiled with
/// `#[target_feature(enable = "avx2,fma")]` (plus those three) may run (tested once, then
/// cached). Binaries stay portable: no `-C target-cpu=native` is needed.
pub fn fma_available() -> bool {
    static FMA: OnceLock<bool> = OnceLock::new();
    *FMA.get_or_init(|| {
        #[cfg(target_arch = "x86_64")]
        {
            // every AVX2 CPU has POPCNT and BMI1/2 too; the kernels use them for their bit masks
            std::arch::is_x86_feature_detected!("avx2")
                && std::arch::is_x86_feature_detected!("fma")
                && std::arch::is_x86_feature_detected!("popcnt")
                && std::arch::is_x86_feature_detected!("bmi1")
                && std::arch::is_x86_feature_detected!("bmi2")
        }
        #[cfg(not(target_arch = "x86_64"))]
        {
            false
        }
    })
}

/// Arithmetic on 4-lane registers for small dense kernels (the solver's Riccati kernels, the LQR
/// model's sweeps): AVX2 + FMA intrinsics ([`Fused`], only inside code compiled with
/// `#[target_feature(enable = "avx2,fma")]` after [`fma_available`]) or plain arrays ([`Plain`]).
pub trait Arith {
    /// True for the hardware-register implementation ([`Fused`]): the one worth extra
    /// size-specialised copies of a kernel (the baseline build keeps only the general one).
    const HARDWARE: bool;
    /// A 4-lane register.
    type R: Copy;
    /// `a·b + c` on scalars.
    fn madd(a: f64, b: f64, c: f64) -> f64;
    /// Loads 4 lanes from `x[0..4]`.
    fn load(x: &[f64]) -> Self::R;
    /// Stores 4 lanes into `y[0..4]`.
    fn store(y: &mut [f64], r: Self::R);
    /// Loads 4 lanes from `x[0..4]`.
    ///
    /// # Safety
    /// `x[0..4]` must be readable.
    unsafe fn loadp(x: *const f64) -> Self::R;
    /// Stores 4 lanes into `y[0..4]`.
    ///
    /// # Safety
    /// `y[0..4]` must be writable.
    unsafe fn storep(y: *mut f64, r: Self::R);
    /// Broadcasts a scalar.
    fn splat(a: f64) -> Self::R;
    /// `a·b + c` lane-wise.
    fn fmadd(a: Self::R, b: Self::R, c: Self::R) -> Self::R;
    /// `c − a·b` lane-wise.
    fn fnmadd(a: Self::R, b: Self::R, c: Self::R) -> Self::R;
    /// `a·b` lane-wise.
    fn mul(a: Self::R, b: Self::R) -> Self::R;
    /// `a + b` lane-wise.
    fn add(a: Self::R, b: Self::R) -> Self::R;
    /// `a − b` lane-wise.
    fn sub(a: Self::R, b: Self::R) -> Self::R;
    /// Transpose of the 4×4 block whose columns are `r[0..4]`.
    fn transpose4(r: [Self::R; 4]) -> [Self::R; 4];
    /// A mask of the first `n ≤ 4` lanes.
    type M: Copy;
    /// The mask of the first `n ≤ 4` lanes.
    fn mask(n: usize) -> Self::M;
    /// Loads the lanes of `m` from `x` (zero elsewhere).
    ///
    /// # Safety
    /// The masked lanes of `x[0..4]` must be readable (the others are not accessed).
    unsafe fn loadm(x: *const f64, m: Self::M) -> Self::R;
    /// Stores the lanes of `m` into `y`.
    ///
    /// # Safety
    /// The masked lanes of `y[0..4]` must be writable (the others are not accessed).
    unsafe fn storem(y: *mut f64, m: Self::M, r: Self::R);
    /// Lane `i < 4` (a constant after inlining).
    fn lane(r: Self::R, i: usize) -> f64;
    /// Lane `i < 4` broadcast to all lanes (`i` a constant after inlining).
    fn splat_lane(r: Self::R, i: usize) -> Self::R;
    /// Lane `t` from `b` where bit `t` of `mask` is set, from `a` otherwise (`mask < 16` a
    /// constant after inlining).
    fn blend(a: Self::R, b: Self::R, mask: usize) -> Self::R;
    /// Bit `t` set where lane `t` is not `0.0` (NaN included).
    fn nonzero_bits(r: Self::R) -> u64;
}

/// AVX2 + FMA (only inside `#[target_feature(enable = "avx2,fma")]` code).
pub struct Fused;
/// Separate multiply and add on arrays (baseline target).
pub struct Plain;

#[cfg(target_arch = "x86_64")]
impl Arith for Fused {
    const HARDWARE: bool = true;
    type R = std::arch::x86_64::__m256d;
    type M = usize;
    #[inline(always)]
    fn mask(n: usize) -> Self::M {
        n.min(4)
    }
    #[inline(always)]
    unsafe fn loadm(x: *const f64, m: Self::M) -> Self::R {
        use std::arch::x86_64::{_mm256_insertf128_pd, _mm256_zextpd128_pd256, _mm_load_sd, _mm_loadu_pd};
        // not `vmaskmovpd` (slow on AMD): the lanes from 64- and 128-bit loads (a predictable
        // branch: the mask is the same for a whole tile)
        // SAFETY: the first m lanes are readable (the caller's contract); AVX is enabled in
        // every caller.
        unsafe {
            match m {
                0 => _mm256_zextpd128_pd256(std::arch::x86_64::_mm_setzero_pd()),
                1 => _mm256_zextpd128_pd256(_mm_load_sd(x)),
                2 => _mm256_zextpd128_pd256(_mm_loadu_pd(x)),
                3 => _mm256_insertf128_pd::<1>(_mm256_zextpd128_pd256(_mm_loadu_pd(x)), _mm_load_sd(x.add(2))),
                _ => std::arch::x86_64::_mm256_loadu_pd(x),
            }
        }
    }
    #[inline(always)]
    unsafe fn storem(y: *mut f64, m: Self::M, r: Self::R) {
        // not `vmaskmovpd` (microcoded stores on AMD): the lanes through the stack
        let mut lanes = [0.0; 4];
        // SAFETY: 4 writable lanes; AVX is enabled in every caller.
        unsafe { std::arch::x86_64::_mm256_storeu_pd(lanes.as_mut_ptr(), r) };
        for (t, lt) in lanes.iter().enumerate().take(m) {
            // SAFETY: lane t < m is writable (the caller's contract).
            unsafe { *y.add(t) = *lt };
        }
    }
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
    unsafe fn loadp(x: *const f64) -> Self::R {
        // SAFETY: 4 readable lanes (the caller's contract); AVX2 is enabled in every caller.
        unsafe { std::arch::x86_64::_mm256_loadu_pd(x) }
    }
    #[inline(always)]
    unsafe fn storep(y: *mut f64, r: Self::R) {
        // SAFETY: 4 writable lanes (the caller's contract).
        unsafe { std::arch::x86_64::_mm256_storeu_pd(y, r) }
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
    fn fnmadd(a: Self::R, b: Self::R, c: Self::R) -> Self::R {
        // SAFETY: FMA is enabled in every caller.
        unsafe { std::arch::x86_64::_mm256_fnmadd_pd(a, b, c) }
    }
    #[inline(always)]
    fn mul(a: Self::R, b: Self::R) -> Self::R {
        // SAFETY: AVX is enabled in every caller.
        unsafe { std::arch::x86_64::_mm256_mul_pd(a, b) }
    }
    #[inline(always)]
    fn add(a: Self::R, b: Self::R) -> Self::R {
        // SAFETY: AVX is enabled in every caller.
        unsafe { std::arch::x86_64::_mm256_add_pd(a, b) }
    }
    #[inline(always)]
    fn sub(a: Self::R, b: Self::R) -> Self::R {
        // SAFETY: AVX is enabled in every caller.
        unsafe { std::arch::x86_64::_mm256_sub_pd(a, b) }
    }
    #[inline(always)]
    fn transpose4(r: [Self::R; 4]) -> [Self::R; 4] {
        use std::arch::x86_64::{_mm256_permute2f128_pd, _mm256_unpackhi_pd, _mm256_unpacklo_pd};
        // SAFETY: AVX is enabled in every caller (register-only shuffles).
        unsafe {
            // t0 = [r0₀ r1₀ r0₂ r1₂], t1 = [r0₁ r1₁ r0₃ r1₃], t2, t3 likewise from r2, r3
            let t0 = _mm256_unpacklo_pd(r[0], r[1]);
            let t1 = _mm256_unpackhi_pd(r[0], r[1]);
            let t2 = _mm256_unpacklo_pd(r[2], r[3]);
            let t3 = _mm256_unpackhi_pd(r[2], r[3]);
            [
                _mm256_permute2f128_pd::<0x20>(t0, t2),
                _mm256_permute2f128_pd::<0x20>(t1, t3),
                _mm256_permute2f128_pd::<0x31>(t0, t2),
                _mm256_permute2f128_pd::<0x31>(t1, t3),
            ]
        }
    }
    #[inline(always)]
    fn lane(r: Self::R, i: usize) -> f64 {
        use std::arch::x86_64::_mm_unpackhi_pd;
        use std::arch::x86_64::{_mm256_castpd256_pd128, _mm256_cvtsd_f64, _mm256_extractf128_pd, _mm_cvtsd_f64};
        // SAFETY: AVX is enabled in every caller (register-only shuffles).
        unsafe {
            match i {
                0 => _mm256_cvtsd_f64(r),
                1 => {
                    let lo = _mm256_castpd256_pd128(r);
                    _mm_cvtsd_f64(_mm_unpackhi_pd(lo, lo))
                }
                2 => _mm_cvtsd_f64(_mm256_extractf128_pd::<1>(r)),
                _ => {
                    let hi = _mm256_extractf128_pd::<1>(r);
                    _mm_cvtsd_f64(_mm_unpackhi_pd(hi, hi))
                }
            }
        }
    }
    #[inline(always)]
    fn splat_lane(r: Self::R, i: usize) -> Self::R {
        use std::arch::x86_64::_mm256_permute4x64_pd;
        // SAFETY: AVX2 is enabled in every caller (register-only shuffles).
        unsafe {
            match i {
                0 => _mm256_permute4x64_pd::<0x00>(r),
                1 => _mm256_permute4x64_pd::<0x55>(r),
                2 => _mm256_permute4x64_pd::<0xAA>(r),
                _ => _mm256_permute4x64_pd::<0xFF>(r),
            }
        }
    }
    #[inline(always)]
    fn blend(a: Self::R, b: Self::R, mask: usize) -> Self::R {
        use std::arch::x86_64::{_mm256_blendv_pd, _mm256_castsi256_pd, _mm256_setr_epi64x};
        let m = |t: usize| if mask >> t & 1 == 1 { -1i64 } else { 0 };
        // SAFETY: AVX is enabled in every caller (register-only blend; the constant mask folds
        // into an immediate blend).
        unsafe { _mm256_blendv_pd(a, b, _mm256_castsi256_pd(_mm256_setr_epi64x(m(0), m(1), m(2), m(3)))) }
    }
    #[inline(always)]
    fn nonzero_bits(r: Self::R) -> u64 {
        use std::arch::x86_64::{_mm256_cmp_pd, _mm256_movemask_pd, _mm256_setzero_pd, _CMP_NEQ_UQ};
        // SAFETY: AVX is enabled in every caller (register-only compare).
        unsafe { _mm256_movemask_pd(_mm256_cmp_pd::<_CMP_NEQ_UQ>(r, _mm256_setzero_pd())) as u64 }
    }
}

impl Arith for Plain {
    const HARDWARE: bool = false;
    type R = [f64; 4];
    type M = usize;
    #[inline(always)]
    fn mask(n: usize) -> Self::M {
        n.min(4)
    }
    #[inline(always)]
    unsafe fn loadm(x: *const f64, m: Self::M) -> Self::R {
        let mut r = [0.0; 4];
        for (t, rt) in r.iter_mut().enumerate().take(m) {
            // SAFETY: lane t < m is readable (the caller's contract).
            *rt = unsafe { *x.add(t) };
        }
        r
    }
    #[inline(always)]
    unsafe fn storem(y: *mut f64, m: Self::M, r: Self::R) {
        for (t, rt) in r.iter().enumerate().take(m) {
            // SAFETY: lane t < m is writable (the caller's contract).
            unsafe { *y.add(t) = *rt };
        }
    }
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
    unsafe fn loadp(x: *const f64) -> Self::R {
        // SAFETY: 4 readable lanes (the caller's contract).
        unsafe { x.cast::<[f64; 4]>().read_unaligned() }
    }
    #[inline(always)]
    unsafe fn storep(y: *mut f64, r: Self::R) {
        // SAFETY: 4 writable lanes (the caller's contract).
        unsafe { y.cast::<[f64; 4]>().write_unaligned(r) }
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
    fn fnmadd(a: Self::R, b: Self::R, c: Self::R) -> Self::R {
        [c[0] - a[0] * b[0], c[1] - a[1] * b[1], c[2] - a[2] * b[2], c[3] - a[3] * b[3]]
    }
    #[inline(always)]
    fn mul(a: Self::R, b: Self::R) -> Self::R {
        [a[0] * b[0], a[1] * b[1], a[2] * b[2], a[3] * b[3]]
    }
    #[inline(always)]
    fn add(a: Self::R, b: Self::R) -> Self::R {
        [a[0] + b[0], a[1] + b[1], a[2] + b[2], a[3] + b[3]]
    }
    #[inline(always)]
    fn sub(a: Self::R, b: Self::R) -> Self::R {
        [a[0] - b[0], a[1] - b[1], a[2] - b[2], a[3] - b[3]]
    }
    #[inline(always)]
    fn transpose4(r: [Self::R; 4]) -> [Self::R; 4] {
        std::array::from_fn(|i| std::array::from_fn(|j| r[j][i]))
    }
    #[inline(always)]
    fn lane(r: Self::R, i: usize) -> f64 {
        r[i]
    }
    #[inline(always)]
    fn splat_lane(r: Self::R, i: usize) -> Self::R {
        [r[i]; 4]
    }
    #[inline(always)]
    fn blend(a: Self::R, b: Self::R, mask: usize) -> Self::R {
        std::array::from_fn(|t| if mask >> t & 1 == 1 { b[t] } else { a[t] })
    }
    #[inline(always)]
    fn nonzero_bits(r: Self::R) -> u64 {
        r.iter().enumerate().fold(0, |bits, (t, x)| bits | (((*x != 0.0) as u64) << t))
    }
}

/// `y += a·x` over `min(len)` entries, 4 lanes at a time (the kernels' and the Cholesky's
/// column update).
#[inline(always)]
pub fn axpy<A: Arith>(y: &mut [f64], a: f64, x: &[f64]) {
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
