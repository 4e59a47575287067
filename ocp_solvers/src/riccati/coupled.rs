//! Controls that drop out of a node's Riccati step: a control `u_j` that enters neither the
//! dynamics (`Fu[:, j] = 0`) nor any cross term of the cost (`Lxu[:, j] = 0`, `Luu[i, j] = 0` for
//! `i ≠ j`) has `Qux[j, :] = 0` and a `Quu` row of its own, so
//!
//! `K[j, :] = 0`, `k_j = Qu_j / (Luu_jj + shift)` with `Qu_j = Lu_j`,
//!
//! and the gains of the other (coupled) controls are those of the smaller problem with `u_j`
//! removed (e.g. the force of a contact that is open at this node). The step forms `Q`, the gains and `Vxx` over the coupled controls only, gathered
//! here into contiguous blocks, and scatters the gains back. Every product then sums the same
//! nonzero terms in the same order as over the whole node (the dropped terms are exact zeros),
//! so the result is the same to the last bit (up to the sign of zero gains).

use super::knot::LqKnot;
use crate::kernels::{column_masks, Arith};
use ocp_core::{ActionData, DMatrix, DVector};

/// The coupled controls of one knot and their derivative blocks, gathered (buffers sized for
/// the largest node of the problem, reused node after node).
pub(crate) struct CoupledBlocks {
    /// State directions of the knots.
    ndx: usize,
    /// Bit `j` set for a decoupled control `j`.
    alone: u64,
    /// Number of coupled controls.
    nc: usize,
    /// `Fu`, `Lu`, `Lxu`, `Luu` restricted to the coupled controls (column-major, contiguous).
    fu: Vec<f64>,
    lu: Vec<f64>,
    lxu: Vec<f64>,
    luu: Vec<f64>,
    /// Nonzero rows of each column of `Luu`.
    luu_masks: Vec<u64>,
    /// The gains of the coupled controls: `K` (`nc × ndx`) and `k`.
    pub kfb: Vec<f64>,
    pub kff: Vec<f64>,
}

impl CoupledBlocks {
    /// Buffers for nodes of `ndx` state directions and at most `max_nu` controls.
    pub fn new(ndx: usize, max_nu: usize) -> Self {
        Self {
            ndx,
            alone: 0,
            nc: 0,
            fu: vec![0.0; ndx * max_nu],
            lu: vec![0.0; max_nu],
            lxu: vec![0.0; ndx * max_nu],
            luu: vec![0.0; max_nu * max_nu],
            luu_masks: vec![0; max_nu],
            kfb: vec![0.0; max_nu * ndx],
            kff: vec![0.0; max_nu],
        }
    }

    /// State directions of the knots these buffers hold.
    pub fn ndx(&self) -> usize {
        self.ndx
    }

    /// Largest control count these buffers hold.
    pub fn capacity(&self) -> usize {
        self.lu.len()
    }

    /// The blocks of the reduced node: `d`'s state blocks and the gathered control blocks.
    pub fn blocks<'a>(&'a self, d: &'a ActionData) -> LqKnot<'a> {
        let (ndx, nc) = (d.l.ndx(), self.nc);
        LqKnot {
            fx: d.fx.as_slice(),
            fu: &self.fu[..ndx * nc],
            lx: d.l.lx.as_slice(),
            lu: &self.lu[..nc],
            lxx: d.l.lxx.as_slice(),
            lxu: &self.lxu[..ndx * nc],
            luu: &self.luu[..nc * nc],
        }
    }

    /// True when every decoupled pivot `Luu_jj + shift` is positive and normal (the test
    /// [`crate::kernels::ldl4`] applies to the pivots of the whole node).
    pub fn pivots_positive(&self, d: &ActionData, shift: f64) -> bool {
        let (nu, luu) = (d.l.nu(), d.l.luu.as_slice());
        bits(self.alone).all(|j| luu[j * nu + j] + shift >= f64::MIN_POSITIVE)
    }
}

/// The indices of the set bits of `m`, increasing.
fn bits(mut m: u64) -> impl Iterator<Item = usize> {
    std::iter::from_fn(move || {
        (m != 0).then(|| {
            let j = m.trailing_zeros() as usize;
            m &= m - 1;
            j
        })
    })
}

/// Writes the nonzero rows of each column of `Fu` into `masks[ndx..ndx + nu]` and sorts the
/// controls into coupled and decoupled ones. When some are decoupled, gathers the coupled blocks
/// (and their masks, into `masks[ndx..ndx + nc]`) and returns true. A decoupled candidate with a
/// non-finite `Lu_j` or `Luu_jj` stays coupled, so the full pass reports it as before.
///
/// Requires `ndx ≤ MAX_SPARSE_ROWS` and `nu ≤` the capacity of `red`.
#[inline(always)]
fn split_controls_sized<A: Arith>(
    red: &mut CoupledBlocks,
    masks: &mut [u64],
    d: &ActionData,
    ndx: usize,
    nu: usize,
) -> bool {
    assert!(ndx == d.l.ndx() && nu == d.l.nu() && nu <= 64);
    assert!(nu <= red.capacity() && masks.len() >= ndx + nu);
    let (fu, lxu, luu, lu) = (d.fu.as_slice(), d.l.lxu.as_slice(), d.l.luu.as_slice(), d.l.lu.as_slice());
    column_masks::<A>(fu, ndx, nu, &mut masks[ndx..]);
    // candidates: a zero column of Fu; then a nonzero (NaN included) in the column of Lxu, a
    // non-finite Lu_j or Luu_jj, or a nonzero below the diagonal of Luu (the triangle the pass
    // reads: entry (i, j), i > j, couples i and j) couples
    let mut alone = 0u64;
    for j in 0..nu {
        alone |= ((masks[ndx + j] == 0) as u64) << j;
    }
    if alone == 0 {
        return false;
    }
    column_masks::<A>(luu, nu, nu, &mut red.luu_masks);
    let mut coupled = 0u64;
    for j in 0..nu {
        let below = red.luu_masks[j] & !(u64::MAX >> (63 - j));
        coupled |= below | (((below != 0) as u64) << j);
    }
    alone &= !coupled;
    let mut one = [0u64];
    let mut m = alone;
    while m != 0 {
        let j = m.trailing_zeros() as usize;
        m &= m - 1;
        column_masks::<A>(&lxu[j * ndx..(j + 1) * ndx], ndx, 1, &mut one);
        let c = one[0] != 0 || !lu[j].is_finite() || !luu[j * nu + j].is_finite();
        alone &= !((c as u64) << j);
    }
    if alone == 0 {
        return false;
    }
    red.alone = alone;
    let valid = if nu == 64 { u64::MAX } else { (1u64 << nu) - 1 };
    let (mut idx, mut nc, mut m) = ([0usize; 64], 0, valid & !alone);
    while m != 0 {
        idx[nc] = m.trailing_zeros() as usize;
        nc += 1;
        m &= m - 1;
    }
    red.nc = nc;
    let idx = &idx[..nc];
    for (a, &j) in idx.iter().enumerate() {
        copy::<A>(&mut red.fu[a * ndx..(a + 1) * ndx], &fu[j * ndx..(j + 1) * ndx]);
        copy::<A>(&mut red.lxu[a * ndx..(a + 1) * ndx], &lxu[j * ndx..(j + 1) * ndx]);
        red.lu[a] = lu[j];
        // a ≤ j: compacting in increasing order never overwrites a mask still to be read
        masks[ndx + a] = masks[ndx + j];
        let col = &luu[j * nu..(j + 1) * nu];
        for (dst, &i) in red.luu[a * nc..(a + 1) * nc].iter_mut().zip(idx) {
            // SAFETY: i < nu (a bit of the nu-bit mask `valid`)
            *dst = unsafe { *col.get_unchecked(i) };
        }
    }
    true
}

/// `dst = src` (same lengths) on registers: the columns are short (a `memcpy` call costs more
/// than the copy).
#[inline(always)]
fn copy<A: Arith>(dst: &mut [f64], src: &[f64]) {
    assert_eq!(dst.len(), src.len());
    let n4 = src.len() / 4 * 4;
    for i in (0..n4).step_by(4) {
        A::store(&mut dst[i..], A::load(&src[i..]));
    }
    for (d, s) in dst[n4..].iter_mut().zip(&src[n4..]) {
        *d = *s;
    }
}

step_kernel!(
    split_controls,
    split_controls_fixed,
    fn(red: &mut CoupledBlocks, masks: &mut [u64], d: &ActionData; ndx, nu) -> bool,
    split_controls_sized
);

/// Scatters the gains of the coupled controls (in `red.kfb`, `red.kff`) into the node's `K`, `k`,
/// sets `K[j, :] = 0`, `k_j = Qu_j·(Luu_jj + shift)⁻¹` for the decoupled ones, and returns
/// `Σ_j Qu_j·k_j` over the whole node in index order (`qu_coupled`: `Qu` of the coupled controls).
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn scatter_gains_sized<A: Arith>(
    red: &CoupledBlocks,
    d: &ActionData,
    qu_coupled: &[f64],
    shift: f64,
    kfb: &mut DMatrix<f64>,
    kff: &mut DVector<f64>,
    ndx: usize,
    nu: usize,
) -> f64 {
    assert!(ndx == d.l.ndx() && nu == d.l.nu() && kfb.len() == nu * ndx && kff.len() == nu);
    let nc = red.nc;
    let (k, kk) = (kfb.as_mut_slice(), kff.as_mut_slice());
    let (luu, lu) = (d.l.luu.as_slice(), d.l.lu.as_slice());
    let (kc, kfc) = (&red.kfb[..nc * ndx], &red.kff[..nc]);
    let mut row = [0usize; 64];
    let mut qu_k = 0.0;
    let mut a = 0;
    for j in 0..nu {
        let kj = if red.alone >> j & 1 == 1 {
            // Qu_j = Lu_j + Fu[:, j]ᵀV'x with no terms; the pivot's inverse as the LDLᵀ stores it
            let qu = lu[j] + 0.0;
            let kj = qu * (1.0 / (luu[j * nu + j] + shift));
            qu_k = A::madd(qu, kj, qu_k);
            kj
        } else {
            row[a] = j;
            qu_k = A::madd(qu_coupled[a], kfc[a], qu_k);
            a += 1;
            kfc[a - 1]
        };
        kk[j] = kj;
    }
    assert_eq!(a, nc);
    for j in 0..ndx {
        let (kcol, ccol) = (&mut k[j * nu..(j + 1) * nu], &kc[j * nc..(j + 1) * nc]);
        kcol.fill(0.0);
        for (b, &v) in ccol.iter().enumerate() {
            // SAFETY: b < nc and row[b] < nu (the coupled indices j < nu recorded above)
            unsafe { *kcol.get_unchecked_mut(*row.get_unchecked(b)) = v };
        }
    }
    qu_k
}
step_kernel!(
    scatter_gains,
    scatter_gains_fixed,
    fn(
        red: &CoupledBlocks,
        d: &ActionData,
        qu_coupled: &[f64],
        shift: f64,
        kfb: &mut DMatrix<f64>,
        kff: &mut DVector<f64>;
        ndx,
        nu
    ) -> f64,
    scatter_gains_sized
);
