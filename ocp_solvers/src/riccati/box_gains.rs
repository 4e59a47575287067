//! Box gains: the knot's control step under bounds, by the projected-Newton box QP.

use super::factor::StageFactor;
use crate::box_qp::BoxQp;
use crate::kernels::symmetrize_from_lower;
use ocp_core::{ControlBounds, DMatrix, DVector};

/// Box gains: `δu* = argmin ½δuᵀH δu + Quᵀδu` over `lb − ū ≤ δu ≤ ub − ū` with
/// `H = Quu + shift·I` (into `f.quu`), `k = −δu*`, `K_f = H_ff⁻¹ Qux_f` on the free rows and 0 on
/// the clamped ones. Returns false when the QP fails (`H` not positive definite).
#[allow(clippy::too_many_arguments)]
pub(crate) fn box_gains(
    f: &mut StageFactor,
    qp: &mut BoxQp,
    shift: f64,
    u: &DVector<f64>,
    bounds: &ControlBounds,
    kfb: &mut DMatrix<f64>,
    kff: &mut DVector<f64>,
    (max_iter, th_grad): (usize, f64),
) -> bool {
    let (nu, ndx) = (f.nu, f.q.nrows() - f.nu);
    for j in 0..nu {
        for i in j..nu {
            f.quu[(i, j)] = f.q[(ndx + i, ndx + j)];
        }
        f.quu[(j, j)] += shift;
    }
    symmetrize_from_lower(&mut f.quu);
    for i in 0..nu {
        f.lb[i] = bounds.lb()[i] - u[i];
        f.ub[i] = bounds.ub()[i] - u[i];
        f.du[i] = -kff[i];
    }
    let qu = f.qv.rows(ndx, nu);
    let res = qp.solve(&f.quu, qu.as_slice(), f.lb.as_slice(), f.ub.as_slice(), f.du.as_mut_slice(), max_iter, th_grad);
    if res.is_err() {
        return false;
    }
    for i in 0..nu {
        kff[i] = -f.du[i];
    }
    kfb.fill(0.0);
    let free = qp.free();
    let nf = free.len();
    for j in 0..ndx {
        for (a, &i) in free.iter().enumerate() {
            f.free_column[a] = f.q[(j, ndx + i)];
        }
        qp.solve_free(&mut f.free_column.as_mut_slice()[..nf]);
        for (a, &i) in free.iter().enumerate() {
            kfb[(i, j)] = f.free_column[a];
        }
    }
    true
}
