//! Regression test on convergence behaviour: the FDDP log of a fixed problem (the unicycle from
//! a fixed infeasible start) must match the committed `tests/logs/unicycle_fddp.log`: the same
//! iterations and status, and the same printed cost, regularisation, step and feasibility columns.
//! The derived columns (stop, |grad|, dV-exp, dV) may differ by one unit in their last printed
//! digit (a relative 2e-3): at 1e-10 they are round-off, which changes with the order of floating
//! additions (FMA kernels). After an intended change, regenerate with
//! `OCP_BLESS=1 cargo test --test solver_log` and review the diff.

use ocp::core::{ActionModel, DVector, ShootingProblem};
use ocp::models::Unicycle;
use ocp::solvers::{DdpSolver, SolveArgs, Solver, SolverLog};
use std::sync::Arc;

fn run_log() -> String {
    let model: Arc<dyn ActionModel> = Arc::new(Unicycle::new());
    let x0 = DVector::from_vec(vec![-1.0, -1.0, 1.0]);
    let pb = ShootingProblem::new(x0, vec![model.clone(); 50], model).unwrap();
    let xs: Vec<DVector<f64>> = (0..=50).map(|k| DVector::from_vec(vec![0.02 * k as f64, 0.5, 0.0])).collect();
    let us: Vec<DVector<f64>> = (0..50).map(|_| DVector::from_vec(vec![0.1, -0.1])).collect();
    let mut s = DdpSolver::fddp(pb);
    s.add_callback(Box::new(SolverLog::default()));
    let status = s.solve(SolveArgs::from_guess(&xs, &us).max_iter(100)).unwrap();
    let cbs = s.take_callbacks();
    let log = cbs[0].as_any().downcast_ref::<SolverLog>().unwrap();
    format!("{}status: {status:?} after {} iterations\n", log.to_table(), s.iterations())
}

#[test]
fn fddp_log_matches_the_committed_one() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/logs/unicycle_fddp.log");
    let log = run_log();
    if std::env::var_os("OCP_BLESS").is_some() {
        std::fs::write(&path, &log).unwrap();
        return;
    }
    let expected = std::fs::read_to_string(&path).expect("tests/logs/unicycle_fddp.log is committed");
    let (got, want): (Vec<&str>, Vec<&str>) = (log.lines().collect(), expected.lines().collect());
    assert_eq!(got.len(), want.len(), "iteration count drifted:\n{log}\nexpected:\n{expected}");
    assert_eq!(got.last(), want.last(), "status drifted");
    for (g, w) in got.iter().zip(&want).skip(1).take(got.len() - 2) {
        let (gc, wc): (Vec<&str>, Vec<&str>) = (g.split_whitespace().collect(), w.split_whitespace().collect());
        assert_eq!(gc.len(), 9, "{g}");
        // exact: iter, cost, preg, step, ||ffeas||
        for c in [0, 1, 4, 5, 6] {
            assert_eq!(gc[c], wc[c], "column {c} drifted:\n  got  {g}\n  want {w}");
        }
        // last printed digit: stop, |grad|, dV-exp, dV
        for c in [2, 3, 7, 8] {
            let (a, b): (f64, f64) = (gc[c].parse().unwrap(), wc[c].parse().unwrap());
            assert!((a - b).abs() <= 2e-3 * b.abs(), "column {c} drifted:\n  got  {g}\n  want {w}");
        }
    }
}
