//! State tracking cost shared by force, step and time nodes.

use ocp_core::ParametricData;

/// `ℓ = s·½‖w ⊙ (x − x*)‖²` (returned), accumulating `Lx += s·w²⊙(x − x*)`, `Lxx += s·diag(w²)` and,
/// when the scale is the Δt parameter at index `dt`, `L_Δt += ½‖w ⊙ (x − x*)‖²` and
/// `L_xΔt += w²⊙(x − x*)` (paper eq. 16).
pub(crate) fn state_tracking(
    w: &[f64; 12],
    x_ref: &[f64; 12],
    x: &[f64],
    scale: f64,
    dt: Option<usize>,
    mut d: Option<&mut ParametricData>,
) -> f64 {
    let mut v = 0.0;
    for j in 0..12 {
        let (w2, e) = (w[j] * w[j], x[j] - x_ref[j]);
        v += 0.5 * w2 * e * e;
        if let Some(d) = d.as_deref_mut() {
            d.l.lx[j] += scale * w2 * e;
            d.l.lxx[(j, j)] += scale * w2;
            if let Some(i) = dt {
                d.lxp[(j, i)] += w2 * e;
            }
        }
    }
    if let (Some(d), Some(i)) = (d, dt) {
        d.lp[i] += v;
    }
    scale * v
}
