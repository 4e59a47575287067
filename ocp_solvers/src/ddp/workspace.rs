//! Preallocated buffers of the DDP family, sized per node from the problem's shapes.

use super::decoupled::DecoupledControls;
use crate::box_qp::BoxQp;
use ocp_core::{DMatrix, DVector, ShootingProblem};

/// Largest `nu` handled by the register-panel gains (larger nodes use the column kernels).
pub(crate) const MAX_REGISTER_NU: usize = 24;

/// Buffers of one running node with `nu` controls.
pub(crate) struct NodeWork {
    pub nu: usize,
    /// `[Fx Fu]ᵀ`, `(ndx + nu) × ndx`.
    pub fxfut: DMatrix<f64>,
    /// `V'xx·[Fx Fu]`.
    pub w: DMatrix<f64>,
    /// `[[Qxx, Qxu], [·, Quu]]`: the lower triangles of `Qxx` and `Quu` (from the 4-row block
    /// at or above the diagonal) and the full `Qxu` block; `Qux` is not formed.
    pub q: DMatrix<f64>,
    /// `[Qx; Qu]`.
    pub qv: DVector<f64>,
    /// Regularised `Quu` (Cholesky factor for `nu` above the register kernels, or the box-QP
    /// Hessian).
    pub quu: DMatrix<f64>,
    /// Cholesky factor of `Quu + shift·I` padded with an identity block to `nu` rounded up to a
    /// multiple of 4 (`0 × 0` when `nu` exceeds the register kernels).
    pub llt: DMatrix<f64>,
    /// `[Qux | Qu]ᵀ`, then the transposed gains `[K | k]ᵀ`, `(ndx + 1) × nu` (only for `nu`
    /// above the register kernels).
    pub rt: DMatrix<f64>,
    /// Box bounds on the step `δu`.
    pub lb: DVector<f64>,
    pub ub: DVector<f64>,
    /// Scratch of size nu.
    pub tmp: DVector<f64>,
    /// Nonzero rows of each column of `[Fx Fu]` (bit `i` for row `i`), when `ndx` allows it.
    pub masks: Vec<u64>,
}

impl NodeWork {
    fn new(ndx: usize, nu: usize) -> Self {
        Self {
            nu,
            fxfut: DMatrix::zeros(ndx + nu, ndx),
            w: DMatrix::zeros(ndx, ndx + nu),
            q: DMatrix::zeros(ndx + nu, ndx + nu),
            qv: DVector::zeros(ndx + nu),
            quu: DMatrix::zeros(nu, nu),
            llt: if nu <= MAX_REGISTER_NU {
                DMatrix::zeros(nu.div_ceil(4) * 4, nu.div_ceil(4) * 4)
            } else {
                DMatrix::zeros(0, 0)
            },
            rt: if nu <= MAX_REGISTER_NU { DMatrix::zeros(0, 0) } else { DMatrix::zeros(ndx + 1, nu) },
            lb: DVector::zeros(nu),
            ub: DVector::zeros(nu),
            tmp: DVector::zeros(nu),
            masks: vec![0; ndx + nu],
        }
    }
}

/// All buffers of a solve.
pub(crate) struct Workspace {
    pub nx: usize,
    pub ndx: usize,
    pub xs: Vec<DVector<f64>>,
    pub us: Vec<DVector<f64>>,
    pub xs_try: Vec<DVector<f64>>,
    pub us_try: Vec<DVector<f64>>,
    pub fs: Vec<DVector<f64>>,
    pub vx: Vec<DVector<f64>>,
    pub vxx: Vec<DMatrix<f64>>,
    pub kfb: Vec<DMatrix<f64>>,
    pub kff: Vec<DVector<f64>>,
    pub nodes: Vec<NodeWork>,
    pub dx: DVector<f64>,
    pub dx2: DVector<f64>,
    pub xtmp: DVector<f64>,
    pub boxqp: BoxQp,
    /// The coupled controls of the node in the backward pass (sized for the largest node).
    pub decoupled: DecoupledControls,
    /// Buffers of removed or reshaped nodes, reused when a node of that shape comes back (an MPC
    /// shifting a horizon of mixed node types reallocates nothing once every shape was seen).
    spare: Spare,
}

/// The per-node buffers of one position.
struct Slot {
    work: NodeWork,
    us: DVector<f64>,
    us_try: DVector<f64>,
    kfb: DMatrix<f64>,
    kff: DVector<f64>,
}

impl Slot {
    fn new(ndx: usize, nu: usize) -> Self {
        Self {
            work: NodeWork::new(ndx, nu),
            us: DVector::zeros(nu),
            us_try: DVector::zeros(nu),
            kfb: DMatrix::zeros(nu, ndx),
            kff: DVector::zeros(nu),
        }
    }
}

#[derive(Default)]
struct Spare {
    slots: Vec<Slot>,
    states: Vec<DVector<f64>>,
    tangents: Vec<DVector<f64>>,
    hessians: Vec<DMatrix<f64>>,
}

impl Workspace {
    pub fn empty() -> Self {
        Self {
            nx: 0,
            ndx: 0,
            xs: vec![],
            us: vec![],
            xs_try: vec![],
            us_try: vec![],
            fs: vec![],
            vx: vec![],
            vxx: vec![],
            kfb: vec![],
            kff: vec![],
            nodes: vec![],
            dx: DVector::zeros(0),
            dx2: DVector::zeros(0),
            xtmp: DVector::zeros(0),
            boxqp: BoxQp::new(0),
            decoupled: DecoupledControls::new(0, 0),
            spare: Spare::default(),
        }
    }

    fn swap_slot(&mut self, k: usize, slot: &mut Slot) {
        std::mem::swap(&mut self.nodes[k], &mut slot.work);
        std::mem::swap(&mut self.us[k], &mut slot.us);
        std::mem::swap(&mut self.us_try[k], &mut slot.us_try);
        std::mem::swap(&mut self.kfb[k], &mut slot.kfb);
        std::mem::swap(&mut self.kff[k], &mut slot.kff);
    }

    fn take_spare_slot(&mut self, nu: usize) -> Slot {
        match self.spare.slots.iter().position(|s| s.work.nu == nu) {
            Some(i) => self.spare.slots.swap_remove(i),
            None => Slot::new(self.ndx, nu),
        }
    }

    /// Matches the buffers to the problem's shapes, reallocating only what changed
    /// (a new horizon length, or nodes whose `nu` changed). Returns true if anything changed.
    pub fn fit(&mut self, problem: &ShootingProblem) -> bool {
        let (t, nx, ndx) = (problem.horizon(), problem.nx(), problem.ndx());
        let mut changed = false;
        if nx != self.nx || ndx != self.ndx {
            *self = Self::empty();
            self.nx = nx;
            self.ndx = ndx;
            self.dx = DVector::zeros(ndx);
            self.dx2 = DVector::zeros(ndx);
            self.xtmp = DVector::zeros(nx);
            changed = true;
        }
        if self.xs.len() != t + 1 {
            let sp = &mut self.spare;
            while self.xs.len() > t + 1 {
                sp.states.extend(self.xs.pop());
                sp.states.extend(self.xs_try.pop());
                sp.tangents.extend(self.fs.pop());
                sp.tangents.extend(self.vx.pop());
                sp.hessians.extend(self.vxx.pop());
            }
            while self.xs.len() < t + 1 {
                self.xs.push(sp.states.pop().unwrap_or_else(|| DVector::zeros(nx)));
                self.xs_try.push(sp.states.pop().unwrap_or_else(|| DVector::zeros(nx)));
                self.fs.push(sp.tangents.pop().unwrap_or_else(|| DVector::zeros(ndx)));
                self.vx.push(sp.tangents.pop().unwrap_or_else(|| DVector::zeros(ndx)));
                self.vxx.push(sp.hessians.pop().unwrap_or_else(|| DMatrix::zeros(ndx, ndx)));
            }
            while self.nodes.len() > t {
                let slot = Slot {
                    work: self.nodes.pop().expect("len > t"),
                    us: self.us.pop().expect("parallel"),
                    us_try: self.us_try.pop().expect("parallel"),
                    kfb: self.kfb.pop().expect("parallel"),
                    kff: self.kff.pop().expect("parallel"),
                };
                self.spare.slots.push(slot);
            }
            changed = true;
        }
        let mut max_nu = 0;
        for k in 0..t {
            let nu = problem.nu(k);
            max_nu = max_nu.max(nu);
            if k >= self.nodes.len() {
                let slot = self.take_spare_slot(nu);
                self.us.push(slot.us);
                self.us_try.push(slot.us_try);
                self.kfb.push(slot.kfb);
                self.kff.push(slot.kff);
                self.nodes.push(slot.work);
                changed = true;
            } else if self.nodes[k].nu != nu {
                let mut slot = self.take_spare_slot(nu);
                self.swap_slot(k, &mut slot);
                self.spare.slots.push(slot);
                changed = true;
            }
        }
        if max_nu > self.boxqp.capacity() {
            self.boxqp = BoxQp::new(max_nu);
        }
        if max_nu > self.decoupled.capacity() {
            self.decoupled = DecoupledControls::new(ndx, max_nu);
        }
        changed
    }
}
