//! The forward step of a knot: the control law `u = ū − α·k − K·δx`.

use crate::kernels::{gemm, Arith, Init};

/// `u = ū − α·k − K·dx` for `nu = u.len()` controls and `ndx = dx.len()` state directions
/// (`K`: `nu × ndx`, column-major).
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn control_sized<A: Arith>(
    u: &mut [f64],
    us: &[f64],
    kff: &[f64],
    kfb: &[f64],
    dx: &[f64],
    alpha: f64,
    ndx: usize,
    nu: usize,
) {
    for ((ui, &ui0), &ki) in u.iter_mut().zip(us).zip(kff) {
        *ui = A::madd(-alpha, ki, ui0);
    }
    gemm::<A>(u, nu, Init::Acc, kfb, nu, dx, ndx, nu, ndx, 1, -1.0, false);
}
step_kernel!(
    control,
    control_fixed,
    fn(u: &mut [f64], us: &[f64], kff: &[f64], kfb: &[f64], dx: &[f64], alpha: f64; ndx, nu) -> (),
    control_sized
);
