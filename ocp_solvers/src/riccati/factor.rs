//! One node's stage factor: `Q`, the factorisation of `Quu` and the step's scratch.

use ocp_core::{DMatrix, DVector};

/// Largest `nu` handled by the register-panel gains (larger nodes use the column kernels).
pub(crate) const MAX_REGISTER_NU: usize = 24;

/// The buffers of one node's backward step with `ndx` state directions and `nu` controls
/// (allocated once, reused at every pass). The gains themselves live with the solver's
/// trajectory (`K_t`, `k_t`), which exposes them.
pub struct StageFactor {
    pub(crate) nu: usize,
    /// `[Fx Fu]ᵀ` (`(ndx + nu) × ndx`) on the dense products, `Wᵀ` on the sparse ones.
    pub(crate) transposed: DMatrix<f64>,
    /// `W = V'xx·[Fx Fu]`, `ndx × (ndx + nu)`.
    pub(crate) w: DMatrix<f64>,
    /// `[[Qxx, Qxu], [·, Quu]]`: the lower triangles of `Qxx` and `Quu` (from the 4-row block
    /// at or above the diagonal) and the full `Qxu` block; `Qux` is not formed.
    pub(crate) q: DMatrix<f64>,
    /// `[Qx; Qu]`.
    pub(crate) qv: DVector<f64>,
    /// `Quu + shift·I`: its Cholesky factor for `nu` above the register kernels, or the box-QP
    /// Hessian.
    pub(crate) quu: DMatrix<f64>,
    /// `LDLᵀ` factor of `Quu + shift·I` padded with an identity block to `nu` rounded up to a
    /// multiple of 4 (`0 × 0` when `nu` exceeds the register kernels).
    pub(crate) ldl: DMatrix<f64>,
    /// `[Qux | Qu]ᵀ`, then the transposed gains `[K | k]ᵀ`, `(ndx + 1) × nu` (only for `nu`
    /// above the register kernels).
    pub(crate) rt: DMatrix<f64>,
    /// Box bounds on the step `δu`.
    pub(crate) lb: DVector<f64>,
    pub(crate) ub: DVector<f64>,
    /// The box QP's solution `δu*`, then `H k`.
    pub(crate) du: DVector<f64>,
    /// One column of `Qux` restricted to the free controls (box gains).
    pub(crate) free_column: DVector<f64>,
    /// Nonzero rows of each column of `[Fx Fu]` (bit `i` for row `i`), when `ndx` allows it.
    pub(crate) masks: Vec<u64>,
}

impl StageFactor {
    /// Buffers for a node of `ndx` state directions and `nu` controls.
    pub fn new(ndx: usize, nu: usize) -> Self {
        let register = nu <= MAX_REGISTER_NU;
        let padded = nu.div_ceil(4) * 4;
        Self {
            nu,
            transposed: DMatrix::zeros(ndx + nu, ndx),
            w: DMatrix::zeros(ndx, ndx + nu),
            q: DMatrix::zeros(ndx + nu, ndx + nu),
            qv: DVector::zeros(ndx + nu),
            quu: DMatrix::zeros(nu, nu),
            ldl: if register { DMatrix::zeros(padded, padded) } else { DMatrix::zeros(0, 0) },
            rt: if register { DMatrix::zeros(0, 0) } else { DMatrix::zeros(ndx + 1, nu) },
            lb: DVector::zeros(nu),
            ub: DVector::zeros(nu),
            du: DVector::zeros(nu),
            free_column: DVector::zeros(nu),
            masks: vec![0; ndx + nu],
        }
    }

    /// State directions.
    pub fn ndx(&self) -> usize {
        self.w.nrows()
    }

    /// Controls.
    pub fn nu(&self) -> usize {
        self.nu
    }

    /// `[Qx; Qu]` of the last step (over the controls the step solved for).
    pub fn q_gradient(&self) -> &[f64] {
        self.qv.as_slice()
    }
}
