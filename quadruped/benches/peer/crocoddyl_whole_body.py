"""Crocoddyl 3.2.1's side of the whole-body comparison (docs/whole-body.md): the trot and the
jump of Solo-12 built by Crocoddyl's own `SimpleQuadrupedalGaitProblem` with the parameters of its
`quadrupedal_gaits_fwddyn.py` example (each gait on a fresh builder, from the standing state),
solved by FDDP from `[x0]*(T+1)` and the quasi-static controls. Prints one JSON line per gait:
initial cost, iterations (Crocoddyl's count, `solver.iter`), final cost, and the median and the
smallest wall time per iteration over `--repeat` solves.

    python3 -m venv V && V/bin/pip install crocoddyl==3.2.1 example-robot-data pin==4.0.0
    OMP_NUM_THREADS=1 taskset -c 1 V/bin/python quadruped/benches/peer/crocoddyl_whole_body.py --repeat 20
"""

import argparse
import json
import os
import statistics
import time

os.environ.setdefault("OMP_NUM_THREADS", "1")

import crocoddyl  # noqa: E402
import example_robot_data  # noqa: E402
import numpy as np  # noqa: E402
import pinocchio  # noqa: E402
from crocoddyl.utils.quadruped import SimpleQuadrupedalGaitProblem  # noqa: E402


def build(gait, model, x0):
    g = SimpleQuadrupedalGaitProblem(model, "FL_FOOT", "FR_FOOT", "HL_FOOT", "HR_FOOT")
    if gait == "trot":
        return g.createTrottingProblem(x0, 0.15, 0.1, 1e-2, 25, 2)
    return g.createJumpingProblem(x0, 0.15, [0.0, 0.3, 0.0], 1e-2, 10, 20)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--gait", choices=["trot", "jump", "both"], default="both")
    ap.add_argument("--repeat", type=int, default=20)
    args = ap.parse_args()
    robot = example_robot_data.load("solo12")
    model = robot.model
    q0 = model.referenceConfigurations["standing"].copy()
    x0 = np.concatenate([q0, np.zeros(model.nv)])
    for gait in ["trot", "jump"] if args.gait == "both" else [args.gait]:
        problem = build(gait, model, x0)
        if hasattr(problem, "nthreads"):
            problem.nthreads = 1
        xs0 = [x0] * (problem.T + 1)
        us0 = problem.quasiStatic([x0] * problem.T)
        cost0 = problem.calc(xs0, us0)
        per_iter, res = [], None
        for _ in range(max(args.repeat, 1)):
            s = crocoddyl.SolverFDDP(problem)
            a = time.perf_counter()
            converged = s.solve(xs0, us0, 100, False)
            b = time.perf_counter()
            runs = s.iter + 1 if converged else s.iter
            per_iter.append((b - a) / runs)
            res = (converged, s.iter, s.cost, s.stop)
        print(json.dumps({
            "gait": gait, "nodes": problem.T + 1, "initial_cost": cost0, "converged": res[0],
            "iterations": res[1], "cost": res[2], "stop": res[3],
            "median_ms_per_iteration": 1e3 * statistics.median(per_iter),
            "min_ms_per_iteration": 1e3 * min(per_iter),
            "crocoddyl": crocoddyl.__version__, "pinocchio": pinocchio.__version__,
        }))


if __name__ == "__main__":
    main()
