//! An independent reference for quadratic shooting problems: the whole-trajectory QP solved by
//! clarabel (interior point), its active set then solved exactly by a dense KKT system.

use nalgebra::{DMatrix as M, DVector as V};
use ocp_core::{DVector, ShootingProblem};

/// The QP `min ½zᵀPz + cᵀz` s.t. `E z = e`, `lb ≤ u ≤ ub`, over `z = (x_0 … x_T, u_0 … u_{T−1})`,
/// read off the problem's quadratic model at the zero trajectory (exact for LQRs).
pub struct TrajectoryQp {
    p: M<f64>,
    c: V<f64>,
    e_mat: M<f64>,
    e_rhs: V<f64>,
    /// `(index in z, lb, ub)` for every control.
    bounds: Vec<(usize, f64, f64)>,
    nx: usize,
    nus: Vec<usize>,
}

impl TrajectoryQp {
    pub fn of(pb: &mut ShootingProblem) -> Self {
        let (t_end, nx) = (pb.horizon(), pb.nx());
        let nus: Vec<usize> = (0..t_end).map(|k| pb.nu(k)).collect();
        let n = (t_end + 1) * nx + nus.iter().sum::<usize>();
        let xs = vec![DVector::zeros(nx); t_end + 1];
        let us = pb.zero_controls();
        pb.calc(&xs, &us).unwrap();
        pb.calc_diff(&xs, &us).unwrap();
        let (mut p, mut c) = (M::zeros(n, n), V::zeros(n));
        let mut e_mat = M::zeros((t_end + 1) * nx, n);
        let mut e_rhs = V::zeros((t_end + 1) * nx);
        let mut bounds = Vec::new();
        for i in 0..nx {
            e_mat[(i, i)] = 1.0;
            e_rhs[i] = pb.x0()[i];
        }
        let mut uo = (t_end + 1) * nx;
        for t in 0..t_end {
            let (d, nu, xo) = (pb.running_data(t), nus[t], t * nx);
            p.view_mut((xo, xo), (nx, nx)).copy_from(&d.l.lxx);
            p.view_mut((xo, uo), (nx, nu)).copy_from(&d.l.lxu);
            p.view_mut((uo, xo), (nu, nx)).copy_from(&d.l.lxu.transpose());
            p.view_mut((uo, uo), (nu, nu)).copy_from(&d.l.luu);
            c.rows_mut(xo, nx).copy_from(&d.l.lx);
            c.rows_mut(uo, nu).copy_from(&d.l.lu);
            // x_{t+1} − Fx x_t − Fu u_t = f(0, 0)
            let r = (t + 1) * nx;
            for i in 0..nx {
                e_mat[(r + i, r + i)] = 1.0;
            }
            e_mat.view_mut((r, xo), (nx, nx)).copy_from(&(-&d.fx));
            e_mat.view_mut((r, uo), (nx, nu)).copy_from(&(-&d.fu));
            e_rhs.rows_mut(r, nx).copy_from(&d.xnext);
            let b = pb.running_model(t).control_bounds().cloned();
            for i in 0..nu {
                let (lb, ub) = b.as_ref().map_or((f64::NEG_INFINITY, f64::INFINITY), |b| (b.lb()[i], b.ub()[i]));
                bounds.push((uo + i, lb, ub));
            }
            uo += nu;
        }
        let (d, xo) = (pb.terminal_data(), t_end * nx);
        p.view_mut((xo, xo), (nx, nx)).copy_from(&d.l.lxx);
        c.rows_mut(xo, nx).copy_from(&d.l.lx);
        Self { p, c, e_mat, e_rhs, bounds, nx, nus }
    }

    /// The interior-point solution of clarabel (tolerances 1e-10).
    fn clarabel(&self) -> V<f64> {
        use clarabel::algebra::CscMatrix;
        use clarabel::solver::{
            DefaultSettingsBuilder, DefaultSolver, IPSolver, NonnegativeConeT, SolverStatus, ZeroConeT,
        };
        let n = self.c.len();
        let triu: Vec<Vec<f64>> =
            (0..n).map(|i| (0..n).map(|j| if j >= i { self.p[(i, j)] } else { 0.0 }).collect()).collect();
        let pm = CscMatrix::from(triu.iter().map(|r| r.iter()));
        let mut rows: Vec<Vec<f64>> =
            (0..self.e_mat.nrows()).map(|i| self.e_mat.row(i).iter().copied().collect()).collect();
        let mut rhs: Vec<f64> = self.e_rhs.iter().copied().collect();
        let n_eq = rows.len();
        for &(j, lb, ub) in &self.bounds {
            if ub.is_finite() {
                let mut r = vec![0.0; n];
                r[j] = 1.0;
                rows.push(r);
                rhs.push(ub);
            }
            if lb.is_finite() {
                let mut r = vec![0.0; n];
                r[j] = -1.0;
                rows.push(r);
                rhs.push(-lb);
            }
        }
        let am = CscMatrix::from(rows.iter().map(|r| r.iter()));
        let cones = [ZeroConeT(n_eq), NonnegativeConeT(rows.len() - n_eq)];
        let settings = DefaultSettingsBuilder::default()
            .tol_gap_abs(1e-10)
            .tol_gap_rel(1e-10)
            .tol_feas(1e-10)
            .verbose(false)
            .build()
            .unwrap();
        let c: Vec<f64> = self.c.iter().copied().collect();
        let mut solver = DefaultSolver::new(&pm, &c, &am, &rhs, &cones, settings).unwrap();
        solver.solve();
        assert_eq!(solver.solution.status, SolverStatus::Solved, "clarabel did not solve the reference QP");
        V::from_vec(solver.solution.x.clone())
    }

    /// The exact optimum: clarabel's active set (controls within 1e-6 of a bound), then the
    /// equality-constrained QP with those controls fixed, by a dense LU of its KKT matrix.
    /// Returns the controls of the optimum.
    pub fn solve(&self) -> Vec<DVector<f64>> {
        let z_ip = self.clarabel();
        let fixed: Vec<(usize, f64)> = self
            .bounds
            .iter()
            .filter_map(|&(j, lb, ub)| {
                if z_ip[j] - lb < 1e-6 {
                    Some((j, lb))
                } else if ub - z_ip[j] < 1e-6 {
                    Some((j, ub))
                } else {
                    None
                }
            })
            .collect();
        let (n, m) = (self.c.len(), self.e_mat.nrows() + fixed.len());
        let mut kkt = M::zeros(n + m, n + m);
        let mut rhs = V::zeros(n + m);
        kkt.view_mut((0, 0), (n, n)).copy_from(&self.p);
        rhs.rows_mut(0, n).copy_from(&(-&self.c));
        let me = self.e_mat.nrows();
        kkt.view_mut((n, 0), (me, n)).copy_from(&self.e_mat);
        kkt.view_mut((0, n), (n, me)).copy_from(&self.e_mat.transpose());
        rhs.rows_mut(n, me).copy_from(&self.e_rhs);
        for (r, &(j, v)) in fixed.iter().enumerate() {
            kkt[(n + me + r, j)] = 1.0;
            kkt[(j, n + me + r)] = 1.0;
            rhs[n + me + r] = v;
        }
        let mut z = kkt.lu().solve(&rhs).expect("the reference KKT matrix is regular");
        // the fixed controls sit on their bounds exactly (the solve leaves round-off there)
        for &(j, v) in &fixed {
            z[j] = v;
        }
        let diff = (z.rows(0, n) - &z_ip).amax();
        assert!(diff < 1e-5, "the polished optimum is {diff:e} away from clarabel's");
        let mut uo = (self.nus.len() + 1) * self.nx;
        self.nus
            .iter()
            .map(|&nu| {
                let u = DVector::from_iterator(nu, z.rows(uo, nu).iter().copied());
                uo += nu;
                u
            })
            .collect()
    }
}
