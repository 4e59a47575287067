//! The linear-quadratic regulator node.

use crate::util::{check_bounds, check_dvector, check_matrix, check_symmetric};
use ocp_core::{
    ActionData, ActionModel, ControlBounds, DMatrix, DVector, Location, Result, StateManifold, VectorState,
};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::sync::Arc;

/// Linear dynamics and quadratic cost on `x ∈ ℝ^nx`, `u ∈ ℝ^nu`:
///
/// ```text
/// x⁺ = A x + B u + f
/// ℓ(x, u) = ½ xᵀQx + ½ uᵀRu + xᵀN u + qᵀx + rᵀu
/// ```
///
/// Derivatives: `Fx = A`, `Fu = B`, `Lx = Q x + N u + q`, `Lu = R u + Nᵀx + r`, `Lxx = Q`,
/// `Lxu = N`, `Luu = R` (`Q`, `R` symmetric). Used as a terminal node, the cost is
/// `ℓ_T(x) = ½ xᵀQx + qᵀx` (`Lx = Q x + q`, `Lxx = Q`).
///
/// Performance: the constant blocks `Fx, Fu, Lxx, Lxu, Luu` are written once by
/// [`ActionModel::create_data`] and never touched again (solvers must not modify data blocks in
/// place). `calc` needs `Q x + N u` and `R u + Nᵀx` for the cost anyway, so it leaves the
/// gradient `Lx, Lu` in the data, using
/// `ℓ = ½ (xᵀLx + uᵀLu + qᵀx + rᵀu)`; `calc_diff`, which the [`ActionModel`] contract calls at
/// the point of the last `calc`, then has nothing left to compute. The matrix–vector products are
/// register-blocked column sweeps on the stacked `[A B]` and `[[Q N]; [Nᵀ R]]` straight into the
/// data buffers (no allocation; compiled with AVX2 + FMA when the CPU has them, chosen at run
/// time); products with `N` are skipped when `N = 0`.
#[derive(Debug, Clone)]
pub struct LqrModel {
    state: Arc<dyn StateManifold>,
    a: DMatrix<f64>,
    b: DMatrix<f64>,
    q: DMatrix<f64>,
    r: DMatrix<f64>,
    n: DMatrix<f64>,
    f: DVector<f64>,
    qvec: DVector<f64>,
    rvec: DVector<f64>,
    /// `[A B]`, `nx × (nx + nu)`, column-major.
    ab: DMatrix<f64>,
    /// `[[Q N]; [Nᵀ R]]`, `(nx + nu)²`, column-major.
    h: DMatrix<f64>,
    has_n: bool,
    bounds: Option<ControlBounds>,
}

/// Columns of `M` times `x` at `4V` rows from `m`, which points at the entry `(r0, c0)` of a
/// column-major matrix with `ld` rows, into two accumulator chains (even and odd columns).
///
/// # Safety
/// `m[j·ld + t]` must be readable for `j < x.len()`, `t < 4V`.
#[inline(always)]
unsafe fn sweep<L: Arith, const V: usize>(m: *const f64, ld: usize, x: &[f64], e: &mut [L::R; V], o: &mut [L::R; V]) {
    let mut p = m;
    let mut quads = x.chunks_exact(4);
    for xq in &mut quads {
        let s = [L::splat(xq[0]), L::splat(xq[1]), L::splat(xq[2]), L::splat(xq[3])];
        for v in 0..V {
            // SAFETY: the four columns of this chunk are < x.len(), rows 4v..4v + 4 ≤ 4V (the
            // caller's contract).
            unsafe {
                e[v] = L::fmadd(L::loadp(p.add(4 * v)), s[0], e[v]);
                o[v] = L::fmadd(L::loadp(p.add(ld + 4 * v)), s[1], o[v]);
                e[v] = L::fmadd(L::loadp(p.add(2 * ld + 4 * v)), s[2], e[v]);
                o[v] = L::fmadd(L::loadp(p.add(3 * ld + 4 * v)), s[3], o[v]);
            }
        }
        p = p.wrapping_add(4 * ld);
    }
    for (c, &xj) in quads.remainder().iter().enumerate() {
        let s = L::splat(xj);
        for v in 0..V {
            // SAFETY: column x.len() − remainder + c < x.len(), rows 4v..4v + 4 ≤ 4V.
            let mv = unsafe { L::loadp(p.add(c * ld + 4 * v)) };
            if c % 2 == 0 {
                e[v] = L::fmadd(mv, s, e[v]);
            } else {
                o[v] = L::fmadd(mv, s, o[v]);
            }
        }
    }
}

/// Rows `i..i + 4V` of `y = y0 + M[r0 .., c0 ..]·x (+ M[r0 .., c1 ..]·x1)`.
///
/// # Safety
/// As [`sweep`] for rows `r .. r + 4V` of both segments.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
unsafe fn mv_block<L: Arith, const V: usize>(
    m: &[f64],
    ld: usize,
    r: usize,
    (c0, x): (usize, &[f64]),
    second: Option<(usize, &[f64])>,
    y0: &[f64],
    y: &mut [f64],
    i: usize,
) {
    let (mut e, mut o) = ([L::splat(0.0); V], [L::splat(0.0); V]);
    let mp = m.as_ptr();
    // SAFETY: the caller's contract.
    unsafe {
        sweep::<L, V>(mp.add(c0 * ld + r), ld, x, &mut e, &mut o);
        if let Some((c1, x1)) = second {
            sweep::<L, V>(mp.add(c1 * ld + r), ld, x1, &mut e, &mut o);
        }
    }
    assert!(y0.len() >= i + 4 * V && y.len() >= i + 4 * V);
    for v in 0..V {
        // SAFETY: rows i + 4v..i + 4v + 4 ≤ i + 4V of `y0` and `y` (checked above)
        unsafe {
            let s = L::add(L::loadp(y0.as_ptr().add(i + 4 * v)), L::add(e[v], o[v]));
            L::storep(y.as_mut_ptr().add(i + 4 * v), s);
        }
    }
}

/// `y = y0 + M[r0 .. r0 + y.len(), c0 ..]·x (+ M[r0 .., c1 ..]·x1)` for a column-major `m` with
/// `ld` rows: blocks of 12, 8 and 4 rows accumulated in registers over all columns of both
/// segments (one pass over `M`, `y` written once), scalar rows last. Panics when `m` is too
/// short (one check; the sweeps then read without checks).
#[inline(always)]
fn mat_vec<L: Arith>(
    m: &[f64],
    ld: usize,
    r0: usize,
    (c0, x): (usize, &[f64]),
    second: Option<(usize, &[f64])>,
    y0: &[f64],
    y: &mut [f64],
) {
    let rows = y.len();
    assert!(y0.len() >= rows && r0 + rows <= ld);
    let fits = |c: usize, n: usize| n == 0 || rows == 0 || m.len() >= (c + n - 1) * ld + r0 + rows;
    assert!(fits(c0, x.len()) && second.is_none_or(|(c1, x1)| fits(c1, x1.len())));
    let mut i = 0;
    // SAFETY (all blocks): rows r0 + i .. r0 + i + 4V ≤ r0 + rows of columns c..c + len of each
    // segment lie within `m` (checked above).
    while i + 12 <= rows {
        unsafe { mv_block::<L, 3>(m, ld, r0 + i, (c0, x), second, y0, y, i) };
        i += 12;
    }
    if i + 8 <= rows {
        unsafe { mv_block::<L, 2>(m, ld, r0 + i, (c0, x), second, y0, y, i) };
        i += 8;
    }
    if i + 4 <= rows {
        unsafe { mv_block::<L, 1>(m, ld, r0 + i, (c0, x), second, y0, y, i) };
        i += 4;
    }
    for k in i..rows {
        let mut s = x.iter().enumerate().fold(0.0, |s, (j, &xj)| L::madd(m[(c0 + j) * ld + r0 + k], xj, s));
        if let Some((c1, x1)) = second {
            s = x1.iter().enumerate().fold(s, |s, (j, &xj)| L::madd(m[(c1 + j) * ld + r0 + k], xj, s));
        }
        y[k] = y0[k] + s;
    }
}

/// `a·b`, four interleaved chains (the lanes of one register).
#[inline(always)]
fn dot<L: Arith>(a: &[f64], b: &[f64]) -> f64 {
    // lane t accumulates the entries 4i + t (on a register)
    let mut acc = L::splat(0.0);
    let (ca, cb) = (a.chunks_exact(4), b.chunks_exact(4));
    let tail = ca.remainder().iter().zip(cb.remainder()).fold(0.0, |s, (x, y)| L::madd(*x, *y, s));
    for (x, y) in ca.zip(cb) {
        // SAFETY: chunks of exactly 4 entries
        acc = unsafe { L::fmadd(L::loadp(x.as_ptr()), L::loadp(y.as_ptr()), acc) };
    }
    let mut lanes = [0.0; 4];
    L::store(&mut lanes, acc);
    let acc = lanes;
    (acc[0] + acc[1]) + (acc[2] + acc[3]) + tail
}

use ocp_core::simd::{fma_available, Arith, Fused, Plain};

const LOCATION: Location = Location::Item("the LQR model");

impl LqrModel {
    /// Validated LQR node: `nx = A.nrows()`, `nu = B.ncols()`; every other size must match
    /// (`A: nx×nx`, `B: nx×nu`, `Q: nx×nx`, `R: nu×nu`, `N: nx×nu`, `f, q: nx`, `r: nu`; a
    /// mismatch is an [`ocp_core::OcpError::Dimension`] naming the matrix), every entry finite
    /// ([`ocp_core::OcpError::NonFinite`]) and `Q`, `R` symmetric.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        a: DMatrix<f64>,
        b: DMatrix<f64>,
        q: DMatrix<f64>,
        r: DMatrix<f64>,
        n: DMatrix<f64>,
        f: DVector<f64>,
        qvec: DVector<f64>,
        rvec: DVector<f64>,
    ) -> Result<Self> {
        let (nx, nu) = (a.nrows(), b.ncols());
        let loc = &LOCATION;
        check_matrix("A", "rows of A", "columns of A", loc, &a, nx, nx)?;
        check_matrix("B", "rows of B", "columns of B", loc, &b, nx, nu)?;
        check_matrix("Q", "rows of Q", "columns of Q", loc, &q, nx, nx)?;
        check_matrix("R", "rows of R", "columns of R", loc, &r, nu, nu)?;
        check_matrix("N", "rows of N", "columns of N", loc, &n, nx, nu)?;
        check_dvector("f", loc, &f, nx)?;
        check_dvector("q", loc, &qvec, nx)?;
        check_dvector("r", loc, &rvec, nu)?;
        check_symmetric("Q", loc, &q)?;
        check_symmetric("R", loc, &r)?;
        let has_n = n.iter().any(|&v| v != 0.0);
        let nz = nx + nu;
        let mut ab = DMatrix::zeros(nx, nz);
        ab.view_mut((0, 0), (nx, nx)).copy_from(&a);
        ab.view_mut((0, nx), (nx, nu)).copy_from(&b);
        let mut h = DMatrix::zeros(nz, nz);
        h.view_mut((0, 0), (nx, nx)).copy_from(&q);
        h.view_mut((0, nx), (nx, nu)).copy_from(&n);
        h.view_mut((nx, 0), (nu, nx)).tr_copy_from(&n);
        h.view_mut((nx, nx), (nu, nu)).copy_from(&r);
        Ok(Self { state: Arc::new(VectorState::new(nx)), a, b, q, r, n, f, qvec, rvec, ab, h, has_n, bounds: None })
    }

    /// `x⁺ = A x + B u`, `ℓ = ½‖x‖² + ½‖u‖²` (`Q = I`, `R = I`, `N = 0`, `f = q = r = 0`);
    /// checks that `A` is square and `B` has as many rows.
    pub fn from_ab(a: DMatrix<f64>, b: DMatrix<f64>) -> Result<Self> {
        let (nx, nu) = (a.nrows(), b.ncols());
        Self::new(
            a,
            b,
            DMatrix::identity(nx, nx),
            DMatrix::identity(nu, nu),
            DMatrix::zeros(nx, nu),
            DVector::zeros(nx),
            DVector::zeros(nx),
            DVector::zeros(nu),
        )
    }

    /// A reproducible random instance (ChaCha8 seeded with `seed`) for tests and benchmarks, with
    /// `G` matrices of entries uniform in `[−1, 1]`:
    /// `A = 0.95 I + 0.1/√nx · G` (spectral radius ≈ 1), `B = G`, `Q = I + GᵀG/nx`,
    /// `R = I + GᵀG/nu` (SPD), `N = 0.1/√(nx·nu) · G` (small, so the full Hessian stays SPD),
    /// `f = 0.1·g`, `q = g`, `r = g`.
    pub fn random(nx: usize, nu: usize, seed: u64) -> Self {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let mut g = |r: usize, c: usize| DMatrix::from_fn(r, c, |_, _| rng.random_range(-1.0..1.0));
        let a = DMatrix::identity(nx, nx) * 0.95 + g(nx, nx) * (0.1 / (nx.max(1) as f64).sqrt());
        let b = g(nx, nu);
        let gq = g(nx, nx);
        let q = DMatrix::identity(nx, nx) + gq.tr_mul(&gq) / nx.max(1) as f64;
        let gr = g(nu, nu);
        let r = DMatrix::identity(nu, nu) + gr.tr_mul(&gr) / nu.max(1) as f64;
        let n = g(nx, nu) * (0.1 / ((nx * nu).max(1) as f64).sqrt());
        let f = g(nx, 1).column(0) * 0.1;
        let qv = g(nx, 1).column(0).into_owned();
        let rv = g(nu, 1).column(0).into_owned();
        // Symmetrise exactly (GᵀG is symmetric up to round-off only).
        let q = (&q + q.transpose()) * 0.5;
        let r = (&r + r.transpose()) * 0.5;
        Self::new(a, b, q, r, n, f, qv, rv).expect("random LQR data is finite and consistent")
    }

    /// Adds control bounds (size `nu` checked).
    pub fn with_bounds(mut self, bounds: ControlBounds) -> Result<Self> {
        check_bounds(&bounds, &LOCATION, self.nu())?;
        self.bounds = Some(bounds);
        Ok(self)
    }

    /// Number of states.
    pub fn nx(&self) -> usize {
        self.a.nrows()
    }
    /// `A`.
    pub fn a(&self) -> &DMatrix<f64> {
        &self.a
    }
    /// `B`.
    pub fn b(&self) -> &DMatrix<f64> {
        &self.b
    }
    /// `Q`.
    pub fn q(&self) -> &DMatrix<f64> {
        &self.q
    }
    /// `R`.
    pub fn r(&self) -> &DMatrix<f64> {
        &self.r
    }
    /// `N`.
    pub fn n(&self) -> &DMatrix<f64> {
        &self.n
    }
    /// `f`.
    pub fn f(&self) -> &DVector<f64> {
        &self.f
    }
    /// `q`.
    pub fn q_vec(&self) -> &DVector<f64> {
        &self.qvec
    }
    /// `r`.
    pub fn r_vec(&self) -> &DVector<f64> {
        &self.rvec
    }

    /// `Lx = Q x + N u + q` and `Lu = R u + Nᵀx + r` into the data (only `Lx = Q x + q` without
    /// `u`); returns `ℓ = ½(xᵀLx + uᵀLu + qᵀx + rᵀu)` (the terminal `½xᵀQx + qᵀx` without `u`).
    #[inline(always)]
    fn cost_and_gradient<L: Arith>(&self, data: &mut ActionData, x: &[f64], u: Option<&[f64]>) -> f64 {
        let (nx, nz) = (self.nx(), self.h.nrows());
        let h = self.h.as_slice();
        let (qv, rv) = (self.qvec.as_slice(), self.rvec.as_slice());
        let lx = data.l.lx.as_mut_slice();
        let Some(u) = u else {
            mat_vec::<L>(h, nz, 0, (0, x), None, qv, lx);
            return 0.5 * (dot::<L>(lx, x) + dot::<L>(qv, x));
        };
        let lu = data.l.lu.as_mut_slice();
        // [Lx; Lu] = [q; r] + [[Q N]; [Nᵀ R]]·[x; u], without the N blocks when N = 0
        let (nu_x, x_nu) = if self.has_n { (Some((nx, u)), Some((0, x))) } else { (None, None) };
        mat_vec::<L>(h, nz, 0, (0, x), nu_x, qv, lx);
        mat_vec::<L>(h, nz, nx, (nx, u), x_nu, rv, lu);
        0.5 * (dot::<L>(lx, x)
            + dot::<L>(self.qvec.as_slice(), x)
            + dot::<L>(lu, u)
            + dot::<L>(self.rvec.as_slice(), u))
    }

    /// `x⁺ = A x + B u + f` and the cost with its gradient.
    #[inline(always)]
    fn calc_generic<L: Arith>(&self, data: &mut ActionData, x: &[f64], u: &[f64]) {
        let nx = self.nx();
        mat_vec::<L>(self.ab.as_slice(), nx, 0, (0, x), Some((nx, u)), self.f.as_slice(), data.xnext.as_mut_slice());
        data.cost = self.cost_and_gradient::<L>(data, x, Some(u));
    }

    /// [`Self::calc_generic`] compiled with AVX2 + FMA.
    ///
    /// # Safety
    /// The CPU must support AVX2 and FMA.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    unsafe fn calc_fma(&self, data: &mut ActionData, x: &[f64], u: &[f64]) {
        self.calc_generic::<Fused>(data, x, u);
    }

    /// The terminal cost and gradient compiled with AVX2 + FMA.
    ///
    /// # Safety
    /// The CPU must support AVX2 and FMA.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    unsafe fn terminal_fma(&self, data: &mut ActionData, x: &[f64]) -> f64 {
        self.cost_and_gradient::<Fused>(data, x, None)
    }
}

impl ActionModel for LqrModel {
    fn state(&self) -> &Arc<dyn StateManifold> {
        &self.state
    }
    fn nu(&self) -> usize {
        self.b.ncols()
    }
    fn control_bounds(&self) -> Option<&ControlBounds> {
        self.bounds.as_ref()
    }
    fn name(&self) -> &str {
        "LQR"
    }
    /// Allocates the data and writes the constant blocks `Fx = A`, `Fu = B`, `Lxx = Q`,
    /// `Lxu = N`, `Luu = R`.
    fn create_data(&self) -> ActionData {
        let mut d = ActionData::for_model(self);
        d.fx.copy_from(&self.a);
        d.fu.copy_from(&self.b);
        d.l.lxx.copy_from(&self.q);
        d.l.lxu.copy_from(&self.n);
        d.l.luu.copy_from(&self.r);
        d
    }
    /// `x⁺ = A x + B u + f` and `ℓ(x, u)`; also leaves `Lx`, `Lu` in the data.
    fn calc(&self, data: &mut ActionData, x: &[f64], u: &[f64]) {
        #[cfg(target_arch = "x86_64")]
        if fma_available() {
            // SAFETY: the CPU supports AVX2 and FMA (checked at run time).
            return unsafe { self.calc_fma(data, x, u) };
        }
        self.calc_generic::<Plain>(data, x, u);
    }
    /// Nothing to do: `Lx`, `Lu` were computed by `calc` at this point and the other blocks are
    /// constant.
    fn calc_diff(&self, _data: &mut ActionData, _x: &[f64], _u: &[f64]) {}
    /// `ℓ_T = ½xᵀQx + qᵀx`, `x⁺ = x`; also leaves `Lx = Q x + q` in the data.
    fn calc_terminal(&self, data: &mut ActionData, x: &[f64]) {
        data.xnext.as_mut_slice().copy_from_slice(x);
        #[cfg(target_arch = "x86_64")]
        if fma_available() {
            // SAFETY: the CPU supports AVX2 and FMA (checked at run time).
            data.cost = unsafe { self.terminal_fma(data, x) };
            return;
        }
        data.cost = self.cost_and_gradient::<Plain>(data, x, None);
    }
    /// Nothing to do (`Lx` from `calc_terminal`, `Lxx = Q` constant).
    fn calc_diff_terminal(&self, _data: &mut ActionData, _x: &[f64]) {}
}
