"""Crocoddyl's side of the size sweep (`cargo run --release -p ocp_solvers --features sweep --example lqr_sweep`):
one FDDP iteration on seeded random strictly convex LQRs (`ActionModelLQR`, the construction of
`LqrModel::random`, other random numbers), T = 32, and on `ActionModelUnicycle`, T = 100, one
thread. The Python call's own cost (`solve(maxiter=0)`: converting the lists of states and
controls) is timed alike and subtracted.

With `--rust BIN`, rounds alternate Crocoddyl and the Rust sweep (`BIN --json --fixed`) in one
run, on whatever core the caller pins (`taskset -c 1`), and print one JSON line per case with
both minima and their ratio:

    python3 -m venv /tmp/V && /tmp/V/bin/pip install crocoddyl==3.2.1
    cargo build --release -p ocp_solvers --features sweep --example lqr_sweep
    OMP_NUM_THREADS=1 taskset -c 1 /tmp/V/bin/python ocp_solvers/benches/crocoddyl_sweep.py \
        --rust target/release/examples/lqr_sweep --rounds 3
"""

import argparse
import json
import subprocess
import time

import crocoddyl
import numpy as np

from sweep_rust import rust_round

CASES = [(4, 2), (8, 4), (12, 12), (20, 12), (21, 6), (30, 10), (36, 12), (48, 16)]


def lqr_problem(nx, nu, t):
    rng = np.random.default_rng(42)

    def g(r, c):
        return rng.uniform(-1.0, 1.0, (r, c))

    a = 0.95 * np.eye(nx) + g(nx, nx) * 0.1 / np.sqrt(nx)
    b = g(nx, nu)
    gq = g(nx, nx)
    q = np.eye(nx) + gq.T @ gq / nx
    gr = g(nu, nu)
    r = np.eye(nu) + gr.T @ gr / nu
    n = g(nx, nu) * 0.1 / np.sqrt(nx * nu)
    f, qv, rv = 0.1 * g(nx, 1)[:, 0], g(nx, 1)[:, 0], g(nu, 1)[:, 0]
    model = crocoddyl.ActionModelLQR(a, b, (q + q.T) / 2, (r + r.T) / 2, n, f, qv, rv)
    x0 = np.array([((i * 7) % 5) - 2.0 for i in range(nx)])
    return crocoddyl.ShootingProblem(x0, [model] * t, model), x0, nu


def unicycle_problem():
    model = crocoddyl.ActionModelUnicycle()
    x0 = np.array([-1.0, -1.0, 1.0])
    return crocoddyl.ShootingProblem(x0, [model] * 100, model), x0, 2


def min_us(f, n, batches):
    best = float("inf")
    for _ in range(batches):
        t = time.perf_counter()
        for _ in range(n):
            f()
        best = min(best, (time.perf_counter() - t) * 1e6 / n)
    return best


def crocoddyl_round(batches):
    out = {}
    problems = [(f"lqr{nx}x{nu}", 32, *lqr_problem(nx, nu, 32)) for nx, nu in CASES]
    problems.append(("unicycle", 100, *unicycle_problem()))
    for name, t, problem, x0, nu in problems:
        problem.nthreads = 1  # the wheel defaults to 2 OpenMP threads
        solver = crocoddyl.SolverFDDP(problem)
        xs0, us0 = [x0] * (t + 1), [np.zeros(nu)] * t
        one = lambda: solver.solve(xs0, us0, 1, False)
        zero = lambda: solver.solve(xs0, us0, 0, False)
        one()
        n = max(5, int(2000 / min_us(one, 5, 3)))
        it, call = min_us(one, n, batches), min_us(zero, n, batches)
        out[name] = {"nx": problem.runningModels[0].state.nx, "nu": nu, "T": t,
                     "crocoddyl_us": it - call, "python_call_us": call}
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--rust", help="the lqr_sweep binary, alternated with Crocoddyl")
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--batches", type=int, default=15)
    a = ap.parse_args()
    croc, rust = {}, {}
    for _ in range(a.rounds):
        for name, r in crocoddyl_round(a.batches).items():
            if name not in croc or r["crocoddyl_us"] < croc[name]["crocoddyl_us"]:
                croc[name] = r
        if a.rust:
            for name, r in rust_round(a.rust, a.batches).items():
                if name not in rust or r["min_us"] < rust[name]["min_us"]:
                    rust[name] = r
    for name, c in croc.items():
        line = {"case": name, **c, "crocoddyl": crocoddyl.__version__}
        for kind, key in (("run_time", name), ("fixed", name + "_fixed")):
            if key in rust:
                line[f"ocp_rs_{kind}_us"] = rust[key]["min_us"]
                line[f"ratio_{kind}"] = c["crocoddyl_us"] / rust[key]["min_us"]
        print(json.dumps(line))


if __name__ == "__main__":
    main()
