//! Run-time CPU feature selection shared by the crates' vectorised kernels.

use std::sync::OnceLock;

/// True when the CPU has AVX2 and FMA, so kernels compiled with
/// `#[target_feature(enable = "avx2,fma")]` may run (tested once, then cached). Binaries stay
/// portable: no `-C target-cpu=native` is needed.
pub fn fma_available() -> bool {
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
