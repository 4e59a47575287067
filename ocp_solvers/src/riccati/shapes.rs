//! Kernel tables: the run-time-size kernels of every knot, and the constant-size copies of a node
//! shape a client registers ([`FixedShape`]).
//!
//! Every kernel is one generic body (`step_kernel!` in `mod.rs`); a [`FixedShape`] is that body
//! compiled with the shape's sizes as constants (its short loops unroll: on 12 states and 12
//! controls one FDDP iteration of the random LQR takes about 20 % less time). The solver looks the
//! table up per knot; a knot of no registered shape takes the run-time sizes, with the same
//! results bit for bit (same operations in the same order).

use super::control::control;
use super::coupled::{scatter_gains, split_controls, CoupledBlocks};
use super::factor::StageFactor;
use super::gains::unconstrained_gains;
use super::knot::LqKnot;
use super::products::{q_function, FuMasks};
use super::value::{gap_terms, value_gradient, value_hessian};
use ocp_core::{ActionData, DMatrix, DVector};

/// The function pointers of one kernel table (each `unsafe`: a fixed copy may only run on its own
/// shape and CPU; the safe methods of [`StepKernels`] check the shape, the constructor the CPU).
/// Every pointer ends with the step's `(ndx, nu)`.
#[derive(Clone, Copy)]
#[allow(clippy::type_complexity)]
struct Table {
    q_function: unsafe fn(&mut StageFactor, &LqKnot, FuMasks, &[f64], &[f64], usize, usize),
    gains: unsafe fn(&mut StageFactor, f64, &mut [f64], &mut [f64], usize, usize) -> bool,
    value_hessian: unsafe fn(&StageFactor, &mut [f64], &[f64], f64, usize, usize),
    value_gradient: unsafe fn(&StageFactor, &mut [f64], &[f64], usize, usize) -> f64,
    gap_terms: unsafe fn(&mut [f64], &[f64], &[f64], &mut [f64], usize, usize) -> (f64, f64),
    control: unsafe fn(&mut [f64], &[f64], &[f64], &[f64], &[f64], f64, usize, usize),
    split: unsafe fn(&mut CoupledBlocks, &mut [u64], &ActionData, usize, usize) -> bool,
    scatter:
        unsafe fn(&CoupledBlocks, &ActionData, &[f64], f64, &mut DMatrix<f64>, &mut DVector<f64>, usize, usize) -> f64,
}

/// The kernels of the tuned step for one node shape, or for any (`shape: None`).
#[derive(Clone, Copy)]
pub(crate) struct StepKernels {
    /// `(ndx, nu)` of a fixed copy.
    shape: Option<(usize, usize)>,
    table: Table,
}

/// The run-time-size kernels (safe functions, coerced to the table's pointer types).
pub(crate) const RUN_TIME: StepKernels = StepKernels {
    shape: None,
    table: Table {
        q_function,
        gains: unconstrained_gains,
        value_hessian,
        value_gradient,
        gap_terms,
        control,
        split: split_controls,
        scatter: scatter_gains,
    },
};

impl StepKernels {
    /// Panics unless these kernels serve `(ndx, nu)` (the soundness condition of a fixed copy).
    #[inline(always)]
    fn check(&self, ndx: usize, nu: usize) {
        if let Some(s) = self.shape {
            assert!(s == (ndx, nu), "kernels of shape {s:?} called on ({ndx}, {nu})");
        }
    }

    /// True when these are the fixed copies of `(ndx, nu)`.
    pub fn serves(&self, ndx: usize, nu: usize) -> bool {
        self.shape == Some((ndx, nu))
    }

    /// True when these are fixed copies for `ndx` states (whatever their controls).
    pub fn serves_states(&self, ndx: usize) -> bool {
        self.shape.is_some_and(|s| s.0 == ndx)
    }

    /// See `products.rs`.
    pub fn q_function(&self, f: &mut StageFactor, d: &LqKnot, m: FuMasks, vx1: &[f64], vxx1: &[f64]) {
        let (ndx, nu) = (d.ndx(), d.nu());
        self.check(ndx, nu);
        // SAFETY: the shape was checked; a fixed table exists only on a CPU with its features
        unsafe { (self.table.q_function)(f, d, m, vx1, vxx1, ndx, nu) }
    }

    /// See `gains.rs`.
    pub fn gains(&self, f: &mut StageFactor, shift: f64, kfb: &mut [f64], kff: &mut [f64], ndx: usize) -> bool {
        let nu = kff.len();
        self.check(ndx, nu);
        // SAFETY: as in `q_function`
        unsafe { (self.table.gains)(f, shift, kfb, kff, ndx, nu) }
    }

    /// See `value.rs`.
    pub fn value_hessian(&self, f: &StageFactor, vxx: &mut [f64], kfb: &[f64], preg: f64, nu: usize) {
        let ndx = f.ndx();
        self.check(ndx, nu);
        // SAFETY: as in `q_function`
        unsafe { (self.table.value_hessian)(f, vxx, kfb, preg, ndx, nu) }
    }

    /// See `value.rs`.
    pub fn value_gradient(&self, f: &StageFactor, vx: &mut [f64], kff: &[f64]) -> f64 {
        let (ndx, nu) = (vx.len(), kff.len());
        self.check(ndx, nu);
        // SAFETY: as in `q_function`
        unsafe { (self.table.value_gradient)(f, vx, kff, ndx, nu) }
    }

    /// See `value.rs`: `(Vx·f, fᵀVxx f)` after `Vx += Vxx·f`.
    pub fn gap_terms(&self, vx: &mut [f64], vxx: &[f64], gap: &[f64], dx: &mut [f64]) -> (f64, f64) {
        let ndx = vx.len();
        let nu = match self.shape {
            Some((n, m)) => {
                assert_eq!(n, ndx, "gap kernels of {n} states called on {ndx}");
                m
            }
            None => 0,
        };
        // SAFETY: as in `q_function` (the gap kernel reads the state size only)
        unsafe { (self.table.gap_terms)(vx, vxx, gap, dx, ndx, nu) }
    }

    /// See `control.rs`.
    pub fn control(&self, u: &mut [f64], us: &[f64], kff: &[f64], kfb: &[f64], dx: &[f64], alpha: f64) {
        let (ndx, nu) = (dx.len(), u.len());
        self.check(ndx, nu);
        // SAFETY: as in `q_function`
        unsafe { (self.table.control)(u, us, kff, kfb, dx, alpha, ndx, nu) }
    }

    /// See `coupled.rs`.
    pub fn split(&self, red: &mut CoupledBlocks, masks: &mut [u64], d: &ActionData) -> bool {
        let (ndx, nu) = (d.l.ndx(), d.l.nu());
        self.check(ndx, nu);
        // SAFETY: as in `q_function`
        unsafe { (self.table.split)(red, masks, d, ndx, nu) }
    }

    /// See `coupled.rs`.
    pub fn scatter(
        &self,
        red: &CoupledBlocks,
        d: &ActionData,
        qu: &[f64],
        shift: f64,
        kfb: &mut DMatrix<f64>,
        kff: &mut DVector<f64>,
    ) -> f64 {
        let (ndx, nu) = (d.l.ndx(), d.l.nu());
        self.check(ndx, nu);
        // SAFETY: as in `q_function`
        unsafe { (self.table.scatter)(red, d, qu, shift, kfb, kff, ndx, nu) }
    }
}

/// A node shape — `N` state directions, `M` controls of the Riccati step — whose kernels are
/// compiled with constant sizes. A client registers the shapes its OCP uses most
/// ([`crate::DdpSolver::add_fixed_shape`]); the constants are chosen in the client's code, so the
/// framework names no problem's sizes. A step over the coupled controls of a node only (see
/// `coupled.rs`) looks up its own shape `(N, coupled)`.
#[derive(Clone, Copy)]
pub struct FixedShape {
    pub(crate) kernels: StepKernels,
}

impl FixedShape {
    /// The kernels of `N` states and `M` controls, or `None` where the CPU lacks AVX2 + FMA (the
    /// run-time-size kernels then serve every shape).
    pub fn new<const N: usize, const M: usize>() -> Option<Self> {
        #[cfg(target_arch = "x86_64")]
        if crate::kernels::fma_available() {
            use super::control::control_fixed;
            use super::coupled::{scatter_gains_fixed, split_controls_fixed};
            use super::gains::unconstrained_gains_fixed;
            use super::products::q_function_fixed;
            use super::value::{gap_terms_fixed, value_gradient_fixed, value_hessian_fixed};
            let table = Table {
                q_function: q_function_fixed::<N, M>,
                gains: unconstrained_gains_fixed::<N, M>,
                value_hessian: value_hessian_fixed::<N, M>,
                value_gradient: value_gradient_fixed::<N, M>,
                gap_terms: gap_terms_fixed::<N, M>,
                control: control_fixed::<N, M>,
                split: split_controls_fixed::<N, M>,
                scatter: scatter_gains_fixed::<N, M>,
            };
            return Some(Self { kernels: StepKernels { shape: Some((N, M)), table } });
        }
        None
    }

    /// `(ndx, nu)`.
    pub fn shape(&self) -> (usize, usize) {
        self.kernels.shape.unwrap_or((0, 0))
    }
}

impl std::fmt::Debug for FixedShape {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let (n, m) = self.shape();
        write!(f, "FixedShape({n} states, {m} controls)")
    }
}
