"""The anchor's side of `fddp_iteration/lqr12_T16`: one FDDP iteration of a random LQR
(nx = nu = 12, T = 16, the same construction as `LqrModel::random`, other random numbers) in
Crocoddyl, timed like `cargo run --release -p ocp_solvers --example lqr_iteration` (50 batches,
min and median per iteration), one thread, with the parts of the iteration.

    python3 -m venv /tmp/croc && /tmp/croc/bin/pip install crocoddyl==3.2.1
    OMP_NUM_THREADS=1 taskset -c 1 /tmp/croc/bin/python ocp_solvers/benches/crocoddyl_lqr.py

Run it next to the Rust example (same core, alternated): the host is shared and its speed
drifts. The timed loops call the C++ solver from Python; `solve(maxiter=0)` shows that call's
cost (a few µs: the lists of states and controls are converted at each call).
"""

import sys
import time

import crocoddyl
import numpy as np
from crocoddyl_sweep import lqr_problem as random_lqr  # the sweep's construction, one size

NX = NU = 12
T = 16


def lqr_problem():
    problem, x0, _ = random_lqr(NX, NU, T)
    problem.nthreads = 1  # the wheel defaults to 2 OpenMP threads
    return problem, x0


def timed(f, n, batches=50):
    """Min and median over `batches` batches of `n` calls, µs per call."""
    per_call = []
    for _ in range(batches):
        t = time.perf_counter()
        for _ in range(n):
            f()
        per_call.append((time.perf_counter() - t) * 1e6 / n)
    per_call.sort()
    return f"min {per_call[0]:.2f} µs, median {per_call[len(per_call) // 2]:.2f} µs"


def main():
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 200
    problem, x0 = lqr_problem()
    solver = crocoddyl.SolverFDDP(problem)
    xs0, us0 = [x0] * (T + 1), [np.zeros(NU)] * T
    print(f"Crocoddyl {crocoddyl.__version__} FDDP iteration, LQR nx=nu=12 T=16: "
          + timed(lambda: solver.solve(xs0, us0, 1, False), n))
    print("  solve(maxiter=0): " + timed(lambda: solver.solve(xs0, us0, 0, False), n))
    solver.solve(xs0, us0, 1, False)
    xs, us = list(solver.xs), list(solver.us)
    print("  problem.calc: " + timed(lambda: problem.calc(xs, us), n))
    print("  problem.calcDiff: " + timed(lambda: problem.calcDiff(xs, us), n))
    solver.setCandidate(xs, us, True)
    print("  backwardPass: " + timed(solver.backwardPass, n))
    print("  forwardPass(1): " + timed(lambda: solver.forwardPass(1.0), n))


if __name__ == "__main__":
    main()
