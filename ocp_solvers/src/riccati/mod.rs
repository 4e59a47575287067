//! The linear-quadratic layer: one node's Riccati step on its own, used by every solver of the
//! DDP family (book: `docs/solvers.md`, "The Riccati layer").
//!
//! A **knot** is one node's linear-quadratic model: the derivative blocks of its
//! [`ocp_core::ActionData`] (`Fx, Fu, Lx, Lu, Lxx, Lxu, Luu`, seen as [`LqKnot`]) and, for the box
//! solvers, its control bounds. Its **backward step** maps the next node's value function
//! `(V'x, V'xx)` to the gains `(K, k)` (kept with the factorisation of `Quu` in a
//! [`StageFactor`]) and the node's own value function; its **forward step** is the control law
//! `u = ū − α·k − K·δx`.
//!
//! | item | what it is | file |
//! |---|---|---|
//! | [`LqKnot`] | the blocks one step reads | `knot.rs` |
//! | [`StageFactor`] | one node's `Q`, `Quu` factor and scratch | `factor.rs` |
//! | [`KnotKernels`], [`KnotOutput`], [`NextValue`], [`StepImprovement`], [`StepFailure`] | the tuned backward step | `step.rs` |
//! | [`FixedShape`] | a node shape compiled with constant sizes, registered by a client | `shapes.rs` |
//! | [`reference`](mod@reference) | the plain nalgebra step: the specification and the tests' oracle | `reference.rs` |
//! | `Q` products, gains, value function, box gains | the tuned step's kernels | `products.rs`, `gains.rs`, `value.rs`, `box_gains.rs` |
//! | controls that drop out of a step | run-time decoupling | `coupled.rs` |
//! | `u = ū − α·k − K·δx` | the forward step | `control.rs` |

/// A kernel of the tuned step, written once as `$sized::<A: Arith>(args…, ndx, nu)` (inlined)
/// and compiled twice:
/// - `$name(args…, ndx, nu)`: the run-time sizes, through the AVX2 + FMA instantiation when the
///   CPU has them ([`crate::kernels::dispatch`]);
/// - `$fixed::<N, M>(args…, ndx, nu)`: the constant sizes `N`, `M` (short loops unroll), compiled
///   with AVX2 + FMA and `#[inline(never)]` (inlined into one dispatcher, many large copies took
///   the optimiser minutes each). Unsafe: only for `(ndx, nu) = (N, M)` on a CPU with AVX2, FMA,
///   POPCNT and BMI1/2 ([`FixedShape::new`] checks both once).
macro_rules! step_kernel {
    ($name:ident, $fixed:ident, fn($($arg:ident: $ty:ty),*; $n:ident, $m:ident) -> $ret:ty, $sized:ident) => {
        crate::kernels::dispatch!($name, fn($($arg: $ty),*, $n: usize, $m: usize) -> $ret, $sized);

        #[cfg(target_arch = "x86_64")]
        #[target_feature(enable = "avx2,fma,popcnt,bmi1,bmi2")]
        #[inline(never)]
        pub(crate) unsafe fn $fixed<const N: usize, const M: usize>($($arg: $ty),*, $n: usize, $m: usize) -> $ret {
            debug_assert!(($n, $m) == (N, M));
            let _ = ($n, $m);
            $sized::<crate::kernels::Fused>($($arg),*, N, M)
        }
    };
}

mod box_gains;
mod control;
mod coupled;
mod factor;
mod gains;
mod knot;
mod products;
pub mod reference;
mod shapes;
mod step;
#[cfg(test)]
mod tests;
mod value;

pub use factor::StageFactor;
pub use knot::LqKnot;
pub use shapes::FixedShape;
pub use step::{KnotKernels, KnotOutput, NextValue, StepFailure, StepImprovement};
pub(crate) use value::finite2;
