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

/// `a·b + c`: fused when the caller is compiled with FMA (`FMA = true`), separate otherwise.
#[inline(always)]
fn madd<const FMA: bool>(a: f64, b: f64, c: f64) -> f64 {
    if FMA {
        a.mul_add(b, c)
    } else {
        a * b + c
    }
}

/// Column pairs of `M` (leading dimension `ld`, starting at column `c0`) times `x`, rows
/// `r0..r0 + R`, into two accumulator chains (even and odd columns).
#[inline(always)]
fn sweep<const FMA: bool, const R: usize>(
    m: &[f64],
    ld: usize,
    r0: usize,
    c0: usize,
    x: &[f64],
    e: &mut [f64; R],
    o: &mut [f64; R],
) {
    let n = x.len();
    let cols = &m[c0 * ld..(c0 + n) * ld];
    // the column slices below are loop-invariant offsets into fixed-size chunks (checks hoisted)
    for (cp, p) in cols.chunks_exact(2 * ld).zip(x.chunks_exact(2)) {
        let (ce, co) = (&cp[r0..r0 + R], &cp[ld + r0..ld + r0 + R]);
        for t in 0..R {
            e[t] = madd::<FMA>(ce[t], p[0], e[t]);
            o[t] = madd::<FMA>(co[t], p[1], o[t]);
        }
    }
    if n % 2 == 1 {
        let ce = &cols[(n - 1) * ld + r0..(n - 1) * ld + r0 + R];
        for t in 0..R {
            e[t] = madd::<FMA>(ce[t], x[n - 1], e[t]);
        }
    }
}

/// `y += M[r0 .. r0 + y.len(), c0 ..]·x (+ M[r0 .., c1 ..]·x1)` for a column-major `m` with
/// `ld` rows: blocks of 8 and 4 rows accumulated in registers over all columns of both segments
/// (one pass over `M`, `y` read and written once), scalar rows last.
#[inline(always)]
fn axpy_columns<const FMA: bool>(
    m: &[f64],
    ld: usize,
    r0: usize,
    (c0, x): (usize, &[f64]),
    second: Option<(usize, &[f64])>,
    y: &mut [f64],
) {
    #[inline(always)]
    fn block<const FMA: bool, const R: usize>(
        m: &[f64],
        ld: usize,
        r0: usize,
        (c0, x): (usize, &[f64]),
        second: Option<(usize, &[f64])>,
        y: &mut [f64],
    ) {
        let (mut e, mut o) = ([0.0; R], [0.0; R]);
        sweep::<FMA, R>(m, ld, r0, c0, x, &mut e, &mut o);
        if let Some((c1, x1)) = second {
            sweep::<FMA, R>(m, ld, r0, c1, x1, &mut e, &mut o);
        }
        for (t, yt) in y[..R].iter_mut().enumerate() {
            *yt += e[t] + o[t];
        }
    }
    let rows = y.len();
    let mut i = 0;
    while i + 8 <= rows {
        block::<FMA, 8>(m, ld, r0 + i, (c0, x), second, &mut y[i..]);
        i += 8;
    }
    if i + 4 <= rows {
        block::<FMA, 4>(m, ld, r0 + i, (c0, x), second, &mut y[i..]);
        i += 4;
    }
    for (k, yk) in y.iter_mut().enumerate().skip(i) {
        let mut s = x.iter().enumerate().fold(0.0, |s, (j, &xj)| madd::<FMA>(m[(c0 + j) * ld + r0 + k], xj, s));
        if let Some((c1, x1)) = second {
            s = x1.iter().enumerate().fold(s, |s, (j, &xj)| madd::<FMA>(m[(c1 + j) * ld + r0 + k], xj, s));
        }
        *yk += s;
    }
}

/// `a·b`, four interleaved chains.
#[inline(always)]
fn dot<const FMA: bool>(a: &[f64], b: &[f64]) -> f64 {
    let mut acc = [0.0; 4];
    let (ca, cb) = (a.chunks_exact(4), b.chunks_exact(4));
    let tail = ca.remainder().iter().zip(cb.remainder()).fold(0.0, |s, (x, y)| madd::<FMA>(*x, *y, s));
    for (x, y) in ca.zip(cb) {
        for t in 0..4 {
            acc[t] = madd::<FMA>(x[t], y[t], acc[t]);
        }
    }
    (acc[0] + acc[1]) + (acc[2] + acc[3]) + tail
}

/// True when the CPU has AVX2 and FMA (the feature test is cached by `std`).
#[inline]
fn fma_available() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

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
    fn cost_and_gradient<const FMA: bool>(&self, data: &mut ActionData, x: &[f64], u: Option<&[f64]>) -> f64 {
        let (nx, nz) = (self.nx(), self.h.nrows());
        let h = self.h.as_slice();
        let lx = data.lx.as_mut_slice();
        lx.copy_from_slice(self.qvec.as_slice());
        let Some(u) = u else {
            axpy_columns::<FMA>(h, nz, 0, (0, x), None, lx);
            return 0.5 * (dot::<FMA>(lx, x) + dot::<FMA>(self.qvec.as_slice(), x));
        };
        let lu = data.lu.as_mut_slice();
        lu.copy_from_slice(self.rvec.as_slice());
        // [Lx; Lu] = [q; r] + [[Q N]; [Nᵀ R]]·[x; u], without the N blocks when N = 0
        let (nu_x, x_nu) = if self.has_n { (Some((nx, u)), Some((0, x))) } else { (None, None) };
        axpy_columns::<FMA>(h, nz, 0, (0, x), nu_x, lx);
        axpy_columns::<FMA>(h, nz, nx, (nx, u), x_nu, lu);
        0.5 * (dot::<FMA>(lx, x)
            + dot::<FMA>(self.qvec.as_slice(), x)
            + dot::<FMA>(lu, u)
            + dot::<FMA>(self.rvec.as_slice(), u))
    }

    /// `x⁺ = A x + B u + f` and the cost with its gradient.
    #[inline(always)]
    fn calc_generic<const FMA: bool>(&self, data: &mut ActionData, x: &[f64], u: &[f64]) {
        let nx = self.nx();
        let xn = data.xnext.as_mut_slice();
        xn.copy_from_slice(self.f.as_slice());
        axpy_columns::<FMA>(self.ab.as_slice(), nx, 0, (0, x), Some((nx, u)), xn);
        data.cost = self.cost_and_gradient::<FMA>(data, x, Some(u));
    }

    /// [`Self::calc_generic`] compiled with AVX2 + FMA.
    ///
    /// # Safety
    /// The CPU must support AVX2 and FMA.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    unsafe fn calc_fma(&self, data: &mut ActionData, x: &[f64], u: &[f64]) {
        self.calc_generic::<true>(data, x, u);
    }

    /// The terminal cost and gradient compiled with AVX2 + FMA.
    ///
    /// # Safety
    /// The CPU must support AVX2 and FMA.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    unsafe fn terminal_fma(&self, data: &mut ActionData, x: &[f64]) -> f64 {
        self.cost_and_gradient::<true>(data, x, None)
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
        d.lxx.copy_from(&self.q);
        d.lxu.copy_from(&self.n);
        d.luu.copy_from(&self.r);
        d
    }
    /// `x⁺ = A x + B u + f` and `ℓ(x, u)`; also leaves `Lx`, `Lu` in the data.
    fn calc(&self, data: &mut ActionData, x: &[f64], u: &[f64]) {
        #[cfg(target_arch = "x86_64")]
        if fma_available() {
            // SAFETY: the CPU supports AVX2 and FMA (checked at run time).
            return unsafe { self.calc_fma(data, x, u) };
        }
        self.calc_generic::<false>(data, x, u);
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
        data.cost = self.cost_and_gradient::<false>(data, x, None);
    }
    /// Nothing to do (`Lx` from `calc_terminal`, `Lxx = Q` constant).
    fn calc_diff_terminal(&self, _data: &mut ActionData, _x: &[f64]) {}
}
