//! Dense KKT reference: the whole-trajectory Newton step of the multiple-shooting problem.

use crate::callback::{Callback, IterationInfo};
use crate::solve_args::SolveArgs;
use crate::solver::{NonFiniteQuantity, SolveStatus, Solver};
use ocp_core::{DMatrix, DVector, OcpError, Result, ShootingProblem};

/// Newton's method on the multiple-shooting problem with one dense linear solve per iteration:
///
/// `min ½zᵀHz + gᵀz  s.t.  δx_0 = f_0,  δx_{t+1} = Fx_t δx_t + Fu_t δu_t + f_{t+1}`,
///
/// `z = (δx_0 … δx_T, δu_0 … δu_{T−1})`, solved as `[H Aᵀ; A 0][z; −λ] = [−g; b]` by LU, then
/// full steps `x ← x ⊕ δx`, `u ← u + δu`. The system has `(2(T+1)·ndx + Σnu)²` entries: a
/// reference for tests on small problems, not a production solver. It computes no feedback
/// policy (`feedback_gains`/`feedforward` are empty). Control bounds are ignored.
pub struct KktSolver {
    problem: ShootingProblem,
    xs: Vec<DVector<f64>>,
    us: Vec<DVector<f64>>,
    fs: Vec<DVector<f64>>,
    cost: f64,
    stop: f64,
    iter: usize,
    callbacks: Vec<Box<dyn Callback>>,
    /// Converged when the Newton step's ∞-norm is below this.
    pub th_stop: f64,
}

impl KktSolver {
    /// A KKT solver for `problem`.
    pub fn new(problem: ShootingProblem) -> Self {
        Self {
            problem,
            xs: vec![],
            us: vec![],
            fs: vec![],
            cost: f64::NAN,
            stop: f64::NAN,
            iter: 0,
            callbacks: vec![],
            th_stop: 1e-12,
        }
    }

    /// One Newton step at the current iterate; returns the step's ∞-norm and the multipliers
    /// are discarded.
    fn newton_step(&mut self) -> Result<f64> {
        let pb = &mut self.problem;
        let t_end = pb.horizon();
        let ndx = pb.ndx();
        self.cost = pb.calc(&self.xs, &self.us)?;
        pb.calc_diff(&self.xs, &self.us)?;
        let state = pb.state().clone();
        let nus: Vec<usize> = (0..t_end).map(|k| pb.nu(k)).collect();
        let nxs = (t_end + 1) * ndx;
        let nz = nxs + nus.iter().sum::<usize>();
        let nc = (t_end + 1) * ndx;
        let n = nz + nc;
        let mut m = DMatrix::<f64>::zeros(n, n);
        let mut rhs = DVector::<f64>::zeros(n);
        let uoff: Vec<usize> = nus
            .iter()
            .scan(nxs, |o, &nu| {
                let cur = *o;
                *o += nu;
                Some(cur)
            })
            .collect();
        self.fs = vec![DVector::zeros(ndx); t_end + 1];
        state.diff(self.xs[0].as_slice(), pb.x0().as_slice(), self.fs[0].as_mut_slice());
        for t in 0..t_end {
            let d = pb.running_data(t);
            state.diff(self.xs[t + 1].as_slice(), d.xnext.as_slice(), self.fs[t + 1].as_mut_slice());
            let (xo, uo, nu) = (t * ndx, uoff[t], nus[t]);
            m.view_mut((xo, xo), (ndx, ndx)).copy_from(&d.l.lxx);
            m.view_mut((xo, uo), (ndx, nu)).copy_from(&d.l.lxu);
            m.view_mut((uo, xo), (nu, ndx)).tr_copy_from(&d.l.lxu);
            m.view_mut((uo, uo), (nu, nu)).copy_from(&d.l.luu);
            rhs.rows_mut(xo, ndx).copy_from(&(-&d.l.lx));
            rhs.rows_mut(uo, nu).copy_from(&(-&d.l.lu));
            // constraint row block t+1: δx_{t+1} − Fx δx_t − Fu δu_t = f_{t+1}
            let co = nz + (t + 1) * ndx;
            m.view_mut((co, (t + 1) * ndx), (ndx, ndx)).fill_with_identity();
            m.view_mut((co, xo), (ndx, ndx)).copy_from(&(-&d.fx));
            m.view_mut((co, uo), (ndx, nu)).copy_from(&(-&d.fu));
            rhs.rows_mut(co, ndx).copy_from(&self.fs[t + 1]);
        }
        let dt = pb.terminal_data();
        let xo = t_end * ndx;
        m.view_mut((xo, xo), (ndx, ndx)).copy_from(&dt.l.lxx);
        rhs.rows_mut(xo, ndx).copy_from(&(-&dt.l.lx));
        m.view_mut((nz, 0), (ndx, ndx)).fill_with_identity();
        rhs.rows_mut(nz, ndx).copy_from(&self.fs[0]);
        // symmetric KKT: mirror the constraint blocks
        let a = m.view((nz, 0), (nc, nz)).clone_owned();
        m.view_mut((0, nz), (nz, nc)).tr_copy_from(&a);
        let sol = m.lu().solve(&rhs).ok_or_else(|| OcpError::InvalidArgument("singular KKT system".into()))?;
        let mut dx = DVector::zeros(pb.nx());
        for t in 0..=t_end {
            let step = sol.rows(t * ndx, ndx).clone_owned();
            state.integrate(self.xs[t].as_slice(), step.as_slice(), dx.as_mut_slice());
            self.xs[t].copy_from(&dx);
        }
        for t in 0..t_end {
            self.us[t] += sol.rows(uoff[t], nus[t]);
        }
        Ok(sol.rows(0, nz).amax())
    }
}

impl Solver for KktSolver {
    fn solve(&mut self, args: SolveArgs<'_>) -> Result<SolveStatus> {
        let SolveArgs { xs: init_xs, us: init_us, max_iter, .. } = args;
        let t_end = self.problem.horizon();
        self.us = if init_us.is_empty() { self.problem.zero_controls() } else { init_us.to_vec() };
        self.xs = if init_xs.is_empty() { vec![self.problem.x0().clone(); t_end + 1] } else { init_xs.to_vec() };
        self.problem.check_trajectory(&self.xs, &self.us)?;
        for iter in 0..max_iter {
            self.iter = iter;
            let step = self.newton_step()?;
            self.stop = step;
            let info = IterationInfo {
                iter,
                cost: self.cost,
                stop: step,
                grad: step,
                preg: 0.0,
                step: 1.0,
                ffeas: crate::finite::max_abs_all(self.fs.iter().map(|f| f.as_slice())),
                dv_exp: 0.0,
                dv: 0.0,
                accepted: true,
            };
            for c in self.callbacks.iter_mut() {
                c.on_iteration(&info);
            }
            if !step.is_finite() {
                let named = crate::finite::non_finite_value(&self.problem)
                    .or_else(|| crate::finite::non_finite_block(&self.problem, t_end));
                return Ok(named.unwrap_or(SolveStatus::NonFinite { node: t_end, quantity: NonFiniteQuantity::Step }));
            }
            if step < self.th_stop {
                self.cost = self.problem.calc(&self.xs, &self.us)?;
                return Ok(SolveStatus::Converged);
            }
        }
        self.iter = max_iter;
        self.cost = self.problem.calc(&self.xs, &self.us)?;
        Ok(SolveStatus::MaxIterations)
    }
    fn problem(&self) -> &ShootingProblem {
        &self.problem
    }
    fn problem_mut(&mut self) -> &mut ShootingProblem {
        &mut self.problem
    }
    fn xs(&self) -> &[DVector<f64>] {
        &self.xs
    }
    fn us(&self) -> &[DVector<f64>] {
        &self.us
    }
    fn feedback_gains(&self) -> &[DMatrix<f64>] {
        &[]
    }
    fn feedforward(&self) -> &[DVector<f64>] {
        &[]
    }
    fn gaps(&self) -> &[DVector<f64>] {
        &self.fs
    }
    fn cost(&self) -> f64 {
        self.cost
    }
    fn stop(&self) -> f64 {
        self.stop
    }
    fn iterations(&self) -> usize {
        self.iter
    }
    fn expected_improvement(&self) -> (f64, f64) {
        (0.0, 0.0)
    }
    fn is_feasible(&self) -> bool {
        self.fs.iter().all(|f| f.amax() == 0.0)
    }
    fn regularization(&self) -> f64 {
        0.0
    }
    fn add_callback(&mut self, callback: Box<dyn Callback>) {
        self.callbacks.push(callback);
    }
    fn take_callbacks(&mut self) -> Vec<Box<dyn Callback>> {
        std::mem::take(&mut self.callbacks)
    }
}
