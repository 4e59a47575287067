//! The inverse-dynamics QP of the whole-body controller (TSID's `InverseDynamicsFormulationAccForce`,
//! all tasks at one priority level).
//!
//! Decision variables `x = [v̇ (nv); f₁ … f_nc (3 each)]`: generalised accelerations and the world-frame
//! contact forces of the `nc` stance feet. Equalities:
//! - floating-base dynamics, the six unactuated rows: `M_b v̇ + h_b = J_{c,b}ᵀ f` (`M_b = M[0..6, :]`,
//!   `J_{c,b}` the base columns of the stacked contact Jacobian `J_c`);
//! - stance feet: `J_{c,i} v̇ = a*_i`, with `a*_i = −J̇_i v + (PD on the contact point)`.
//!
//! Costs `Σ_k w_k‖A_k x − b_k‖² + ε‖x‖²` (acceleration tasks, force tracking `w_f‖f_i − f_i^ref‖²`).
//! Inequalities per stance foot (normal `+z`): `f_min ≤ f_z ≤ f_max`, `|f_x|, |f_y| ≤ μ' f_z`
//! (pyramid, `μ' = μ/√2` when inscribed in the cone).
//!
//! Solution: the `6 + 3nc` equalities are eliminated with the null space of [`NullSpace`]
//! (`x = x_p + N z`, always `nv − 6 = 12` free variables for Solo-12), leaving
//! `min ½zᵀHz + gᵀz s.t. C_z z ≥ d_z` (the cost halved) with `H = WᵀW + εI`, `W = A N` (rows
//! scaled by `√w`), `g = Wᵀ(A x_p − b) + ε Nᵀx_p` (`NᵀN = I`, so `ε‖x‖²` stays `ε‖z‖²` + linear), solved by [`DenseQp`]. Torques of the actuated joints from the
//! remaining dynamics rows: `τ = M_a v̇ + h_a − J_{c,a}ᵀ f`.

use nalgebra::{DMatrix, DVector, Vector3};

use super::dense_qp::{DenseQp, QpReport};
use super::error::{check_slice, WbcError};
use super::nullspace::NullSpace;

/// Most stance feet supported.
pub const MAX_CONTACTS: usize = 4;
/// Most weighted task rows (accelerations and forces) per solve.
pub const MAX_TASK_ROWS: usize = 64;
const ROWS_PER_CONTACT: usize = 6;

/// Normal-force bounds and friction pyramid of a stance foot.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ForceLimits {
    /// Friction coefficient μ (original 0.9).
    pub mu: f64,
    /// Minimum normal force (N) (original 1).
    pub f_min: f64,
    /// Maximum normal force (N) (original 25).
    pub f_max: f64,
    /// Use the pyramid inscribed in the cone (`μ' = μ/√2`, as TSID's `ContactPoint`) instead of the
    /// circumscribed one (`μ' = μ`).
    pub inscribed: bool,
}

impl Default for ForceLimits {
    fn default() -> Self {
        Self { mu: 0.9, f_min: 1.0, f_max: 25.0, inscribed: true }
    }
}

impl ForceLimits {
    /// Checks `μ ≥ 0`, `0 ≤ f_min ≤ f_max`, all finite.
    pub fn validate(&self) -> Result<(), WbcError> {
        let ok = self.mu.is_finite()
            && self.mu >= 0.0
            && self.f_min.is_finite()
            && self.f_max.is_finite()
            && 0.0 <= self.f_min
            && self.f_min <= self.f_max;
        if !ok {
            return Err(WbcError::InvalidParameter(format!("bad force limits {self:?}")));
        }
        Ok(())
    }
}

/// View of the reduced inequality-only QP `min ½zᵀHz + gᵀz s.t. C z ≥ d` (row-major data).
#[derive(Clone, Copy, Debug)]
pub struct ReducedQp<'a> {
    /// Variables (`nv − 6`).
    pub n: usize,
    /// Inequalities (6 per stance foot).
    pub m: usize,
    /// Hessian `H` (`n × n`).
    pub h: &'a [f64],
    /// Gradient `g`.
    pub g: &'a [f64],
    /// Constraint matrix `C` (`m × n`).
    pub c: &'a [f64],
    /// Bounds `d`.
    pub d: &'a [f64],
}

/// The QP builder and solver; buffers for a model with `nv` velocities and up to [`MAX_CONTACTS`]
/// contacts, so that a solve does not allocate.
#[derive(Clone, Debug)]
pub struct InverseDynamicsQp {
    nv: usize,
    nc: usize,
    nx: usize,
    /// Regularisation `ε` of all decision variables (default 1e-6).
    pub regularization: f64,
    mass: DMatrix<f64>,
    nle: DVector<f64>,
    jc: DMatrix<f64>,
    contact_acc: [Vector3<f64>; MAX_CONTACTS],
    limits: [ForceLimits; MAX_CONTACTS],
    contact_set: [bool; MAX_CONTACTS],
    rows: Vec<f64>,
    /// Column indices of each task row's non-zeros (posture and force rows have one; foot rows
    /// the base and one leg), found at each solve.
    nonzeros: Vec<usize>,
    nnz: Vec<usize>,
    rhs: Vec<f64>,
    n_rows: usize,
    eq_rhs: Vec<f64>,
    ns: NullSpace,
    w: Vec<f64>,
    rho: Vec<f64>,
    h: Vec<f64>,
    g: Vec<f64>,
    ntxp: Vec<f64>,
    cz: Vec<f64>,
    dz: Vec<f64>,
    solver: DenseQp,
    x: Vec<f64>,
    tau: Vec<f64>,
}

/// Entries `c..c + W` of a row of `W = R N`: `Σ_{k ∈ idx} row[k]·N[k][c + j]`, summed in the order
/// of `idx` from `−0` (as `Iterator::sum`).
#[inline(always)]
fn row_times_basis<const W: usize>(row: &[f64], idx: &[usize], ns: &NullSpace, c: usize, out: &mut [f64]) {
    let mut s = [-0.0f64; W];
    for &k in idx {
        let (rk, b) = (row[k], &ns.basis_row(k)[c..c + W]);
        for j in 0..W {
            s[j] += rk * b[j];
        }
    }
    out[c..c + W].copy_from_slice(&s);
}

/// Entries `b..b + W` of row `a` of `WᵀW` (`W` row-major, `rows × nz`): `Σᵢ W[i][a]·W[i][b + j]`,
/// summed in row order from `0`.
#[inline(always)]
fn gram_tile<const W: usize>(w: &[f64], nz: usize, rows: usize, a: usize, b: usize, h_row: &mut [f64]) {
    let mut s = [0.0f64; W];
    for wi in w.chunks_exact(nz).take(rows) {
        let (wa, wb) = (wi[a], &wi[b..b + W]);
        for j in 0..W {
            s[j] += wa * wb[j];
        }
    }
    h_row[b..b + W].copy_from_slice(&s);
}

impl InverseDynamicsQp {
    /// Allocates all buffers for a floating-base model with `nv > 6` velocities.
    pub fn new(nv: usize) -> Result<Self, WbcError> {
        if nv <= 6 {
            return Err(WbcError::InvalidParameter(format!("floating-base model needs nv > 6, got {nv}")));
        }
        let nx_max = nv + 3 * MAX_CONTACTS;
        let nz = nv - 6;
        let m_max = ROWS_PER_CONTACT * MAX_CONTACTS;
        Ok(Self {
            nv,
            nc: 0,
            nx: nv,
            regularization: 1e-6,
            mass: DMatrix::zeros(nv, nv),
            nle: DVector::zeros(nv),
            jc: DMatrix::zeros(3 * MAX_CONTACTS, nv),
            contact_acc: [Vector3::zeros(); MAX_CONTACTS],
            limits: [ForceLimits::default(); MAX_CONTACTS],
            contact_set: [false; MAX_CONTACTS],
            rows: vec![0.0; MAX_TASK_ROWS * nx_max],
            nonzeros: vec![0; MAX_TASK_ROWS * nx_max],
            nnz: vec![0; MAX_TASK_ROWS],
            rhs: vec![0.0; MAX_TASK_ROWS],
            n_rows: 0,
            eq_rhs: vec![0.0; 6 + 3 * MAX_CONTACTS],
            ns: NullSpace::new(nx_max, 6 + 3 * MAX_CONTACTS),
            w: vec![0.0; MAX_TASK_ROWS * nz],
            rho: vec![0.0; MAX_TASK_ROWS],
            h: vec![0.0; nz * nz],
            g: vec![0.0; nz],
            ntxp: vec![0.0; nz],
            cz: vec![0.0; m_max * nz],
            dz: vec![0.0; m_max],
            solver: DenseQp::new(nz, m_max),
            x: vec![0.0; nx_max],
            tau: vec![0.0; nv - 6],
        })
    }

    /// Starts a new problem with the mass matrix `M` (`nv × nv`), the nonlinear effects `h` and `nc`
    /// stance feet (each to be set with [`Self::set_contact`]); clears the tasks.
    pub fn begin(&mut self, mass: &DMatrix<f64>, nle: &DVector<f64>, nc: usize) -> Result<(), WbcError> {
        let nv = self.nv;
        if mass.nrows() != nv || mass.ncols() != nv {
            return Err(WbcError::WrongSize { what: "mass matrix (nv x nv)", expected: nv * nv, got: mass.len() });
        }
        if nc > MAX_CONTACTS {
            return Err(WbcError::WrongSize { what: "stance feet", expected: MAX_CONTACTS, got: nc });
        }
        check_slice("mass matrix", mass.as_slice(), nv * nv)?;
        check_slice("nonlinear effects", nle.as_slice(), nv)?;
        self.mass.copy_from(mass);
        self.nle.copy_from(nle);
        self.nc = nc;
        self.nx = nv + 3 * nc;
        self.n_rows = 0;
        self.contact_set = [false; MAX_CONTACTS];
        Ok(())
    }

    /// Stance foot `slot < nc`: its point Jacobian (`3 × nv`, world axes), the required contact-point
    /// acceleration `J v̇ = acceleration` (i.e. `a* − J̇v`), the force reference with weight
    /// `force_weight` (`w_f‖f − f^ref‖²`), and its force limits.
    pub fn set_contact(
        &mut self,
        slot: usize,
        jacobian: &DMatrix<f64>,
        acceleration: Vector3<f64>,
        force_ref: Vector3<f64>,
        force_weight: f64,
        limits: ForceLimits,
    ) -> Result<(), WbcError> {
        if slot >= self.nc {
            return Err(WbcError::WrongSize { what: "contact slot", expected: self.nc, got: slot });
        }
        if jacobian.nrows() != 3 || jacobian.ncols() != self.nv {
            return Err(WbcError::WrongSize {
                what: "contact jacobian (3 x nv)",
                expected: 3 * self.nv,
                got: jacobian.len(),
            });
        }
        check_slice("contact jacobian", jacobian.as_slice(), 3 * self.nv)?;
        check_slice("contact acceleration", acceleration.as_slice(), 3)?;
        check_slice("force reference", force_ref.as_slice(), 3)?;
        limits.validate()?;
        for r in 0..3 {
            for c in 0..self.nv {
                self.jc[(3 * slot + r, c)] = jacobian[(r, c)];
            }
        }
        self.contact_acc[slot] = acceleration;
        self.limits[slot] = limits;
        self.contact_set[slot] = true;
        if force_weight > 0.0 {
            let (sw, o) = (force_weight.sqrt(), self.nv + 3 * slot);
            for k in 0..3 {
                let row = self.push_row(force_weight, force_ref[k])?;
                row[o + k] = sw;
            }
        }
        Ok(())
    }

    /// Appends a zeroed row (length `nx`) with right-hand side `√w·rhs`; the caller writes its
    /// coefficients times `√w`.
    fn push_row(&mut self, weight: f64, rhs: f64) -> Result<&mut [f64], WbcError> {
        if !(weight.is_finite() && weight >= 0.0) {
            return Err(WbcError::InvalidParameter(format!("task weight must be finite and >= 0, got {weight}")));
        }
        if !rhs.is_finite() {
            return Err(WbcError::NonFinite { what: "task rhs", index: self.n_rows });
        }
        if self.n_rows >= MAX_TASK_ROWS {
            return Err(WbcError::WrongSize { what: "task rows", expected: MAX_TASK_ROWS, got: self.n_rows + 1 });
        }
        let sw = weight.sqrt();
        let i = self.n_rows;
        self.n_rows += 1;
        self.rhs[i] = sw * rhs;
        let nx_max = self.nv + 3 * MAX_CONTACTS;
        let row = &mut self.rows[i * nx_max..i * nx_max + self.nx];
        row.fill(0.0);
        Ok(row)
    }

    /// Acceleration task `w‖a v̇ − rhs‖²` for one row `a` (length nv).
    pub fn add_acceleration_row(&mut self, weight: f64, coeffs: &[f64], rhs: f64) -> Result<(), WbcError> {
        check_slice("task coefficients", coeffs, self.nv)?;
        let sw = weight.sqrt();
        let row = self.push_row(weight, rhs)?;
        for (r, c) in row.iter_mut().zip(coeffs) {
            *r = sw * c;
        }
        Ok(())
    }

    /// Acceleration task `w‖J v̇ − rhs‖²` for every row of `jac` (`k × nv`), `rhs` of length `k`.
    pub fn add_acceleration_task(&mut self, weight: f64, jac: &DMatrix<f64>, rhs: &[f64]) -> Result<(), WbcError> {
        if jac.ncols() != self.nv || rhs.len() != jac.nrows() {
            return Err(WbcError::WrongSize { what: "task jacobian / rhs", expected: self.nv, got: jac.ncols() });
        }
        let sw = weight.sqrt();
        for r in 0..jac.nrows() {
            let nv = self.nv;
            let row = self.push_row(weight, rhs[r])?;
            for c in 0..nv {
                row[c] = sw * jac[(r, c)];
            }
            if let Some(i) = row.iter().position(|x| !x.is_finite()) {
                return Err(WbcError::NonFinite { what: "task jacobian", index: i });
            }
        }
        Ok(())
    }

    /// Builds the reduced QP and solves it. Then [`Self::accelerations`], [`Self::force`] and
    /// [`Self::torques`] hold the solution.
    pub fn solve(&mut self) -> Result<QpReport, WbcError> {
        let (nv, nc, nx) = (self.nv, self.nc, self.nx);
        if let Some(slot) = (0..nc).find(|&s| !self.contact_set[s]) {
            return Err(WbcError::InvalidParameter(format!("contact slot {slot} was not set")));
        }
        let meq = 6 + 3 * nc;
        self.ns.reset(nx, meq)?;
        for r in 0..6 {
            for c in 0..nv {
                self.ns.set(r, c, self.mass[(r, c)]);
            }
            for k in 0..3 * nc {
                self.ns.set(r, nv + k, -self.jc[(k, r)]);
            }
            self.eq_rhs[r] = -self.nle[r];
        }
        for k in 0..3 * nc {
            for c in 0..nv {
                self.ns.set(6 + k, c, self.jc[(k, c)]);
            }
            self.eq_rhs[6 + k] = self.contact_acc[k / 3][k % 3];
        }
        self.ns.factor(&self.eq_rhs[..meq])?;
        let nz = self.ns.dim();
        self.reduced_cost(nx);
        let xp = self.ns.particular();
        // Inequalities on the forces: rows c_fᵀ f ≥ b, mapped to z.
        let mut m = 0;
        for slot in 0..nc {
            let lim = self.limits[slot];
            let mu = if lim.inscribed { lim.mu / std::f64::consts::SQRT_2 } else { lim.mu };
            let rows: [([f64; 3], f64); ROWS_PER_CONTACT] = [
                ([0.0, 0.0, 1.0], lim.f_min),
                ([0.0, 0.0, -1.0], -lim.f_max),
                ([-1.0, 0.0, mu], 0.0),
                ([1.0, 0.0, mu], 0.0),
                ([0.0, -1.0, mu], 0.0),
                ([0.0, 1.0, mu], 0.0),
            ];
            let o = nv + 3 * slot;
            let (n0, n1, n2) = (self.ns.basis_row(o), self.ns.basis_row(o + 1), self.ns.basis_row(o + 2));
            for (cf, b) in rows {
                for c in 0..nz {
                    self.cz[m * nz + c] = cf[0] * n0[c] + cf[1] * n1[c] + cf[2] * n2[c];
                }
                self.dz[m] = b - (cf[0] * xp[o] + cf[1] * xp[o + 1] + cf[2] * xp[o + 2]);
                m += 1;
            }
        }
        let report = self.solver.solve(nz, m, &self.h, &self.g, &self.cz, &self.dz)?;
        let z = &self.solver.solution()[..nz];
        self.ns.expand(z, &mut self.x);
        if self.x[..nx].iter().any(|v| !v.is_finite()) {
            return Err(WbcError::NonFiniteResult("QP solution"));
        }
        for j in 0..nv - 6 {
            let r = 6 + j;
            let mut s = self.nle[r];
            for c in 0..nv {
                s += self.mass[(r, c)] * self.x[c];
            }
            for k in 0..3 * nc {
                s -= self.jc[(k, r)] * self.x[nv + k];
            }
            self.tau[j] = s;
        }
        Ok(QpReport {
            objective: report.objective + 0.5 * self.rho[..self.n_rows].iter().map(|r| r * r).sum::<f64>(),
            ..report
        })
    }

    /// The reduced cost `½zᵀHz + gᵀz` on the null space of the last factorisation (see the
    /// module doc): `W = R N`, `ρ = R x_p − r` over each task row's non-zeros, `H = WᵀW + εI`,
    /// `g = Wᵀρ + ε Nᵀx_p`.
    fn reduced_cost(&mut self, nx: usize) {
        let nx_max = self.nv + 3 * MAX_CONTACTS;
        let nz = self.ns.dim();
        let xp = self.ns.particular();
        // W = R N and ρ = R x_p − r over each row's non-zeros (most task rows are sparse); the
        // entries of a row of W are summed side by side, each in the order of the non-zeros
        for i in 0..self.n_rows {
            let row = &self.rows[i * nx_max..i * nx_max + nx];
            let idx = &mut self.nonzeros[i * nx_max..(i + 1) * nx_max];
            let mut n = 0;
            for (k, a) in row.iter().enumerate() {
                if *a != 0.0 {
                    idx[n] = k;
                    n += 1;
                }
            }
            self.nnz[i] = n;
            let idx = &idx[..n];
            self.rho[i] = idx.iter().map(|&k| row[k] * xp[k]).sum::<f64>() - self.rhs[i];
            let wi = &mut self.w[i * nz..(i + 1) * nz];
            for c in (0..nz).step_by(4) {
                match nz - c {
                    1 => row_times_basis::<1>(row, idx, &self.ns, c, wi),
                    2 => row_times_basis::<2>(row, idx, &self.ns, c, wi),
                    3 => row_times_basis::<3>(row, idx, &self.ns, c, wi),
                    _ => row_times_basis::<4>(row, idx, &self.ns, c, wi),
                }
            }
        }
        // H = WᵀW + εI (upper triangle, then mirrored), g = Wᵀρ + ε Nᵀx_p; every entry sums its
        // rows in order (a row whose factor is zero adds an exact zero)
        let eps = self.regularization;
        let (w, rows) = (&self.w[..self.n_rows * nz], self.n_rows);
        for a in 0..nz {
            for b in (a..nz).step_by(4) {
                let h_row = &mut self.h[a * nz..(a + 1) * nz];
                match nz - b {
                    1 => gram_tile::<1>(w, nz, rows, a, b, h_row),
                    2 => gram_tile::<2>(w, nz, rows, a, b, h_row),
                    3 => gram_tile::<3>(w, nz, rows, a, b, h_row),
                    _ => gram_tile::<4>(w, nz, rows, a, b, h_row),
                }
            }
            let mut ga = 0.0;
            for (wi, rho) in w.chunks_exact(nz).zip(&self.rho[..rows]) {
                ga += wi[a] * rho;
            }
            self.g[a] = ga;
        }
        // Nᵀx_p, each entry summed in row order
        let ntxp = &mut self.ntxp[..nz];
        ntxp.fill(-0.0);
        for (i, &xi) in xp.iter().enumerate() {
            for (t, b) in ntxp.iter_mut().zip(self.ns.basis_row(i)) {
                *t += b * xi;
            }
        }
        for a in 0..nz {
            self.h[a * nz + a] += eps;
            for b in a + 1..nz {
                self.h[b * nz + a] = self.h[a * nz + b];
            }
            self.g[a] += eps * ntxp[a];
        }
    }

    /// The reduced QP of the last [`Self::solve`] (`min ½zᵀHz + gᵀz s.t. C z ≥ d`, row-major), e.g.
    /// to cross-check [`DenseQp`] against another solver.
    pub fn reduced(&self) -> ReducedQp<'_> {
        let n = self.ns.dim();
        let m = ROWS_PER_CONTACT * self.nc;
        ReducedQp { n, m, h: &self.h[..n * n], g: &self.g[..n], c: &self.cz[..m * n], d: &self.dz[..m] }
    }

    /// Generalised accelerations `v̇` of the last solve (length nv).
    pub fn accelerations(&self) -> &[f64] {
        &self.x[..self.nv]
    }

    /// Contact force of stance slot `slot` (world axes) of the last solve (zero for an unused slot).
    pub fn force(&self, slot: usize) -> Vector3<f64> {
        if slot >= self.nc {
            return Vector3::zeros();
        }
        let o = self.nv + 3 * slot;
        Vector3::new(self.x[o], self.x[o + 1], self.x[o + 2])
    }

    /// Joint torques `τ = M_a v̇ + h_a − J_{c,a}ᵀ f` of the last solve (length nv − 6).
    pub fn torques(&self) -> &[f64] {
        &self.tau
    }

    /// Number of stance feet of the current problem.
    pub fn n_contacts(&self) -> usize {
        self.nc
    }
}
