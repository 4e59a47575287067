//! Preallocated buffers of the DDP family, sized per node from the problem's shapes.

use crate::riccati::{KnotKernels, StageFactor};
use ocp_core::{DMatrix, DVector, ShootingProblem};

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
    /// The stage factors of the running nodes.
    pub factors: Vec<StageFactor>,
    pub dx: DVector<f64>,
    pub dx2: DVector<f64>,
    pub xtmp: DVector<f64>,
    /// The Riccati step's kernels and shared buffers (kept across reshapes: it holds the
    /// registered fixed shapes).
    pub kernels: KnotKernels,
    /// Buffers of removed or reshaped nodes, reused when a node of that shape comes back (an MPC
    /// shifting a horizon of mixed node types reallocates nothing once every shape was seen).
    spare: Spare,
}

/// The per-node buffers of one position.
struct Slot {
    work: StageFactor,
    us: DVector<f64>,
    us_try: DVector<f64>,
    kfb: DMatrix<f64>,
    kff: DVector<f64>,
}

impl Slot {
    fn new(ndx: usize, nu: usize) -> Self {
        Self {
            work: StageFactor::new(ndx, nu),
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
            factors: vec![],
            dx: DVector::zeros(0),
            dx2: DVector::zeros(0),
            xtmp: DVector::zeros(0),
            kernels: KnotKernels::new(),
            spare: Spare::default(),
        }
    }

    fn swap_slot(&mut self, k: usize, slot: &mut Slot) {
        std::mem::swap(&mut self.factors[k], &mut slot.work);
        std::mem::swap(&mut self.us[k], &mut slot.us);
        std::mem::swap(&mut self.us_try[k], &mut slot.us_try);
        std::mem::swap(&mut self.kfb[k], &mut slot.kfb);
        std::mem::swap(&mut self.kff[k], &mut slot.kff);
    }

    fn take_spare_slot(&mut self, nu: usize) -> Slot {
        match self.spare.slots.iter().position(|s| s.work.nu() == nu) {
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
            let kernels = std::mem::take(&mut self.kernels);
            *self = Self::empty();
            self.kernels = kernels;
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
            while self.factors.len() > t {
                let slot = Slot {
                    work: self.factors.pop().expect("len > t"),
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
            if k >= self.factors.len() {
                let slot = self.take_spare_slot(nu);
                self.us.push(slot.us);
                self.us_try.push(slot.us_try);
                self.kfb.push(slot.kfb);
                self.kff.push(slot.kff);
                self.factors.push(slot.work);
                changed = true;
            } else if self.factors[k].nu() != nu {
                let mut slot = self.take_spare_slot(nu);
                self.swap_slot(k, &mut slot);
                self.spare.slots.push(slot);
                changed = true;
            }
        }
        self.kernels.reserve(ndx, max_nu);
        changed
    }
}
