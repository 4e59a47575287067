//! The tuned backward step of one knot: `Q`, the gains (with a node-local shift until the
//! node's model is convex) and the value function, through the kernel table of the knot's shape.

use super::box_gains::box_gains;
use super::coupled::CoupledBlocks;
use super::factor::{StageFactor, MAX_REGISTER_NU};
use super::knot::LqKnot;
use super::products::FuMasks;
use super::shapes::{FixedShape, StepKernels, RUN_TIME};
use super::value::{convex_enough, finite};
use crate::box_qp::BoxQp;
use crate::kernels::MAX_SPARSE_ROWS;
use crate::options::SolverOptions;
use ocp_core::{ActionData, ControlBounds, DMatrix, DVector};

/// Smallest state size at which a step removes decoupled controls: the work saved (the gains'
/// panels and `Vxx`, `∝ ndx²` per removed control) must beat gathering the blocks and scattering
/// the gains (`∝ ndx·nu`). Measured on nodes with half of their 12 controls decoupled (same-run
/// A/B, 3000 iterations): at 12 states −3 % and +3.5 % on two OCPs, at 20 and 21 states −4 % and
/// −8 %.
pub(crate) const MIN_DECOUPLED_STATES: usize = 16;

/// The next node's value function `V'(δx) = V'x·δx + ½δxᵀV'xx δx`, column-major slices.
#[derive(Clone, Copy)]
pub struct NextValue<'a> {
    /// `V'x` (`ndx`).
    pub vx: &'a [f64],
    /// `V'xx` (`ndx × ndx`, symmetric).
    pub vxx: &'a [f64],
}

/// Where a backward step writes: the node's value function and gains.
pub struct KnotOutput<'a> {
    /// `Vx` (`ndx`).
    pub vx: &'a mut DVector<f64>,
    /// `Vxx` (`ndx × ndx`).
    pub vxx: &'a mut DMatrix<f64>,
    /// `K` (`nu × ndx`).
    pub k: &'a mut DMatrix<f64>,
    /// `k` (`nu`).
    pub kff: &'a mut DVector<f64>,
}

/// The expected-improvement pieces of one step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepImprovement {
    /// `Qu·k`.
    pub qu_k: f64,
    /// `kᵀ H k` with `H = Quu + shift·I` (equal to `Qu·k` without active bounds).
    pub k_quu_k: f64,
    /// The node-local shift `μ` added to `preg` (0 when the node was convex as it is).
    pub local_shift: f64,
}

/// Why a backward step failed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StepFailure {
    /// `[Qx; Qu]` is not finite.
    NonFinite,
    /// No shift below `reg_max` made the node's model convex.
    RegularizationLimit,
}

/// The tuned backward step and the kernels it runs: the registered [`FixedShape`]s, the buffers of
/// the coupled controls and the box QP (sized for the largest node, reused knot after knot).
pub struct KnotKernels {
    fixed: Vec<StepKernels>,
    coupled: CoupledBlocks,
    boxqp: BoxQp,
}

impl Default for KnotKernels {
    fn default() -> Self {
        Self::new()
    }
}

impl KnotKernels {
    /// No fixed shapes, no buffers yet ([`KnotKernels::reserve`] sizes them).
    pub fn new() -> Self {
        Self { fixed: Vec::new(), coupled: CoupledBlocks::new(0, 0), boxqp: BoxQp::new(0) }
    }

    /// Registers a shape's constant-size kernels (replacing an earlier registration of it).
    pub fn add_fixed_shape(&mut self, shape: FixedShape) {
        let (n, m) = shape.shape();
        self.fixed.retain(|k| !k.serves(n, m));
        self.fixed.push(shape.kernels);
    }

    /// Sizes the buffers for knots of `ndx` states and up to `max_nu` controls (allocates only
    /// when they grow).
    pub fn reserve(&mut self, ndx: usize, max_nu: usize) {
        if max_nu > self.boxqp.capacity() {
            self.boxqp = BoxQp::new(max_nu);
        }
        if max_nu > self.coupled.capacity() || ndx != self.coupled.ndx() {
            self.coupled = CoupledBlocks::new(ndx, max_nu.max(self.coupled.capacity()));
        }
    }

    /// The kernels of `(ndx, nu)`: a registered fixed shape, else the run-time sizes.
    #[inline]
    pub(crate) fn for_shape(&self, ndx: usize, nu: usize) -> StepKernels {
        *self.fixed.iter().find(|k| k.serves(ndx, nu)).unwrap_or(&RUN_TIME)
    }

    /// The gap terms of a node (see `value.rs`): `Vx += Vxx·f`; returns `(Vx·f, fᵀVxx f)`.
    pub fn gap_terms(
        &self,
        vx: &mut DVector<f64>,
        vxx: &DMatrix<f64>,
        gap: &DVector<f64>,
        dx: &mut DVector<f64>,
    ) -> (f64, f64) {
        let ndx = vx.len();
        let k = *self.fixed.iter().find(|k| k.serves_states(ndx)).unwrap_or(&RUN_TIME);
        k.gap_terms(vx.as_mut_slice(), vxx.as_slice(), gap.as_slice(), dx.as_mut_slice())
    }

    /// The forward step `u = ū − α·k − K·dx`.
    pub fn control(&self, u: &mut [f64], us: &[f64], kff: &[f64], kfb: &[f64], dx: &[f64], alpha: f64) {
        self.for_shape(dx.len(), u.len()).control(u, us, kff, kfb, dx, alpha);
    }

    /// The backward step of the knot `d` (with `bounds = (bounds, ū)` for the box solvers):
    /// 1. `Q = L + [Fx Fu]ᵀV'xx[Fx Fu]`, `[Qx; Qu] = [Lx; Lu] + [Fx Fu]ᵀV'x`;
    /// 2. with `H = Quu + (preg + μ)·I`: `k = H⁻¹Qu`, `K = H⁻¹Qux` (box: the box QP's `k` and
    ///    `K` on its free controls), `μ = 0`, then `10·max(preg, reg_min)` growing by
    ///    `reg_incfactor` while `H` is not positive definite or the step not convex enough;
    /// 3. `Vxx = Qxx − Qxu·K + preg·I`, `Vx = Qx − Qxu·k + Kᵀ(H k − Qu)`.
    ///
    /// Controls that enter neither the dynamics nor a cross term of the cost are removed from
    /// steps 1–3 (`coupled.rs`) when the knot has 16 states or more (`MIN_DECOUPLED_STATES`).
    #[allow(clippy::too_many_arguments)]
    pub fn backward_step(
        &mut self,
        f: &mut StageFactor,
        d: &ActionData,
        bounds: Option<(&ControlBounds, &DVector<f64>)>,
        next: NextValue,
        out: KnotOutput,
        preg: f64,
        options: &SolverOptions,
    ) -> Result<StepImprovement, StepFailure> {
        let (ndx, nu) = (d.l.ndx(), d.l.nu());
        let full = self.for_shape(ndx, nu);
        let split =
            bounds.is_none() && nu <= MAX_REGISTER_NU && (MIN_DECOUPLED_STATES..=MAX_SPARSE_ROWS).contains(&ndx);
        let reduced = split && full.split(&mut self.coupled, &mut f.masks, d);
        let (knot, fu_masks) = match (reduced, split) {
            (true, _) => (self.coupled.blocks(d), FuMasks::Reduced),
            // the masks of Fu were found by the split
            (false, true) => (LqKnot::of(d), FuMasks::Given),
            (false, false) => (LqKnot::of(d), FuMasks::Compute),
        };
        // the control count of the step: the coupled ones, or all
        let nq = knot.nu();
        let step = if nq == nu { full } else { self.for_shape(ndx, nq) };
        step.q_function(f, &knot, fu_masks, next.vx, next.vxx);
        if !finite(&f.qv.as_slice()[..ndx + nq]) {
            return Err(StepFailure::NonFinite);
        }
        let KnotOutput { vx, vxx, k, kff } = out;
        let (mut shift, mut local) = (preg, 0.0f64);
        loop {
            let ok = match bounds {
                Some((b, u)) => {
                    box_gains(f, &mut self.boxqp, shift, u, b, k, kff, (options.boxqp_max_iter, options.boxqp_th_grad))
                }
                None if reduced => {
                    let c = &mut self.coupled;
                    step.gains(f, shift, &mut c.kfb[..nq * ndx], &mut c.kff[..nq], ndx) && c.pivots_positive(d, shift)
                }
                None => step.gains(f, shift, k.as_mut_slice(), kff.as_mut_slice(), ndx),
            };
            if ok {
                let kq = if reduced { &self.coupled.kfb[..nq * ndx] } else { k.as_slice() };
                step.value_hessian(f, vxx.as_mut_slice(), kq, preg, nq);
                if convex_enough(f, nq, vxx.as_slice(), preg) {
                    break;
                }
            }
            local = if local == 0.0 { 10.0 * preg.max(options.reg_min) } else { local * options.reg_incfactor };
            shift = preg + local;
            if shift >= options.reg_max || !local.is_finite() {
                return Err(StepFailure::RegularizationLimit);
            }
        }
        // Vx = Qx − Qxu k + Kᵀ (H k − Qu)   (the last term vanishes without active bounds)
        let qu_k = if reduced {
            step.value_gradient(f, vx.as_mut_slice(), &self.coupled.kff[..nq]);
            let qu = &f.qv.as_slice()[ndx..ndx + nq];
            full.scatter(&self.coupled, d, qu, shift, k, kff)
        } else {
            step.value_gradient(f, vx.as_mut_slice(), kff.as_slice())
        };
        let k_quu_k = if bounds.is_some() {
            // quu holds the full shifted Hessian H in the box case
            f.du.gemv(1.0, &f.quu, kff, 0.0);
            let khk = f.du.dot(kff);
            f.du -= &f.qv.rows(ndx, nu);
            vx.gemv_tr(1.0, k, &f.du, 1.0);
            khk
        } else {
            // k = H⁻¹Qu, so kᵀHk = Qu·k
            qu_k
        };
        Ok(StepImprovement { qu_k, k_quu_k, local_shift: local })
    }
}
