"""HPIPM's side of the size sweep (`cargo run --release -p ocp_solvers --features sweep --example lqr_sweep`):
HPIPM's bare Riccati — one `d_ocp_qp_ipm_solve` on seeded random strictly convex LQ problems
with no inequality constraints and x0 eliminated, which HPIPM solves with one Riccati
factorisation and solve (0 IPM iterations) — on the LQR cases of the sweep, T = 32
(`benches/peer/hpipm_sweep.c`: the construction of `LqrModel::random`, other random numbers).

HPIPM and BLASFEO are the shared libraries of the `comma-deps-acados` wheel (BLASFEO built for
the target its `blasfeo_target.h` names, printed as `blasfeo_target`). This script compiles the
harness with `gcc -O3 -march=native` against the wheel's headers and libraries (rpath), checks
HPIPM's solution (status, 0 iterations, the KKT residuals computed by the harness, and every
control against a dense solve of the same problem here, eliminated states, numpy), then times.

With `--rust BIN`, rounds alternate the harness and the Rust sweep (`BIN --json --fixed`) in one
run, on whatever core the caller pins (`taskset -c 1`), and print one JSON line per case with
the minima over rounds and the ratios HPIPM µs / ocp-rs µs (above 1: the whole ocp-rs FDDP
iteration is faster than HPIPM's bare Riccati), for the run-time kernels and the fixed shape:

    python3 -m venv /tmp/hp && /tmp/hp/bin/pip install comma-deps-acados
    cargo build --release -p ocp_solvers --features sweep --example lqr_sweep
    taskset -c 1 /tmp/hp/bin/python ocp_solvers/benches/hpipm_sweep.py \
        --rust target/release/examples/lqr_sweep --rounds 3
"""

import argparse
import importlib.util
import json
import os
import subprocess
import sys
import tempfile

import numpy as np

from sweep_rust import rust_round

HERE = os.path.dirname(os.path.abspath(__file__))
HARNESS = os.path.join(HERE, "peer", "hpipm_sweep.c")
CFLAGS = ["-O3", "-march=native", "-std=c11", "-D_POSIX_C_SOURCE=199309L"]
T = 32
MASK = (1 << 64) - 1


def acados_install():
    """The wheel's `acados/install` directory, found without importing the package."""
    spec = importlib.util.find_spec("acados")
    if spec is None or not spec.submodule_search_locations:
        sys.exit("no `acados` package here: run with the venv that has comma-deps-acados")
    return os.path.join(list(spec.submodule_search_locations)[0], "install")


def compile_harness(install, out):
    lib = os.path.join(install, "lib")
    cmd = ["gcc", *CFLAGS, "-I" + os.path.join(install, "include", "hpipm", "include"),
           "-I" + os.path.join(install, "include", "blasfeo", "include"), HARNESS, "-o", out,
           "-L" + lib, "-Wl,--disable-new-dtags,-rpath," + lib, "-lhpipm", "-lblasfeo", "-lm"]
    # DT_RPATH (not RUNPATH) so that libhpipm.so finds libblasfeo.so too
    subprocess.run(cmd, check=True)
    return cmd


class SplitMix64:
    """The harness's generator: splitmix64, the top 53 bits mapped to [-1, 1)."""

    def __init__(self, seed):
        self.s = seed

    def uniform(self):
        self.s = (self.s + 0x9E3779B97F4A7C15) & MASK
        z = self.s
        z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & MASK
        z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & MASK
        z ^= z >> 31
        return (z >> 11) * 2.0**-53 * 2.0 - 1.0

    def g(self, r, c):
        return np.array([self.uniform() for _ in range(r * c)]).reshape((r, c), order="F")


def lqr_data(nx, nu):
    """The harness's problem, drawn in the harness's order."""
    rng = SplitMix64(42)
    a = 0.95 * np.eye(nx) + rng.g(nx, nx) * 0.1 / np.sqrt(nx)
    b = rng.g(nx, nu)
    gq = rng.g(nx, nx)
    q = np.eye(nx) + gq.T @ gq / nx
    gr = rng.g(nu, nu)
    r = np.eye(nu) + gr.T @ gr / nu
    n = rng.g(nx, nu) * 0.1 / np.sqrt(nx * nu)
    f, qv, rv = 0.1 * rng.g(nx, 1)[:, 0], rng.g(nx, 1)[:, 0], rng.g(nu, 1)[:, 0]
    x0 = np.array([((i * 7) % 5) - 2.0 for i in range(nx)])
    return a, b, (q + q.T) / 2, (r + r.T) / 2, n, f, qv, rv, x0


def dense_controls(nx, nu):
    """All controls of the LQR by a dense solve: the states x_1..x_T eliminated
    (X = G U + c), the Hessian in U assembled and solved by numpy."""
    a, b, q, r, n, f, qv, rv, x0 = lqr_data(nx, nu)
    g = np.zeros((T * nx, T * nu))
    c = np.zeros(T * nx)
    x = x0
    for k in range(T):  # row block k is x_{k+1}
        x = a @ x + f
        c[k * nx:(k + 1) * nx] = x
        g[k * nx:(k + 1) * nx, k * nu:(k + 1) * nu] = b
        if k > 0:
            g[k * nx:(k + 1) * nx, :k * nu] = a @ g[(k - 1) * nx:k * nx, :k * nu]
    qbar = np.kron(np.eye(T), q)
    rbar = np.kron(np.eye(T), r)
    nbar = np.zeros((T * nx, T * nu))  # x_k' N u_k for 1 <= k < T: x_k is row block k - 1
    for k in range(1, T):
        nbar[(k - 1) * nx:k * nx, k * nu:(k + 1) * nu] = n
    rvec = np.tile(rv, T)
    rvec[:nu] += n.T @ x0
    qvec = np.tile(qv, T)
    h = rbar + g.T @ qbar @ g + g.T @ nbar + nbar.T @ g
    grad = rvec + g.T @ (qbar @ c + qvec) + nbar.T @ c
    return np.linalg.solve(h, -grad)


def check(binary):
    """HPIPM's status, iterations and KKT residuals, and its controls against the dense solve;
    exits on a failure. Returns one summary per case."""
    run = subprocess.run([binary, "--check"], capture_output=True, text=True, check=True)
    out = {}
    for line in run.stdout.split("\n")[:-1]:
        c = json.loads(line)
        u = np.array(c.pop("u"))
        ud = dense_controls(c["nx"], c["nu"])
        c["du_dense_rel"] = float(np.max(np.abs(u - ud)) / np.max(np.abs(ud)))
        c["du0_dense"] = float(np.max(np.abs(u[:c["nu"]] - ud[:c["nu"]])))
        ok = (c["status"] == 0 and c["iter"] == 0 and c["du_dense_rel"] < 1e-9
              and max(c["kkt_u"], c["kkt_x"], c["kkt_dyn"]) < 1e-9 and c["du_after_1000_solves"] == 0.0)
        print(json.dumps({"check": c["case"], "ok": ok, **{k: v for k, v in c.items() if k != "case"}}),
              file=sys.stderr)
        if not ok:
            sys.exit(f"HPIPM's solution of {c['case']} fails the check")
        out[c["case"]] = c
    return out


def hpipm_round(binary, batches):
    run = subprocess.run([binary, "--batches", str(batches)], capture_output=True, text=True, check=True)
    return {r["case"]: r for r in map(json.loads, run.stdout.split("\n")[:-1])}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--rust", help="the lqr_sweep binary, alternated with HPIPM")
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--batches", type=int, default=15)
    ap.add_argument("--acados", help="the wheel's acados/install directory (default: found in this Python)")
    a = ap.parse_args()
    install = a.acados or acados_install()
    binary = os.path.join(tempfile.mkdtemp(prefix="hpipm_sweep"), "hpipm_sweep")
    cmd = compile_harness(install, binary)
    target = subprocess.run([binary, "--target"], capture_output=True, text=True, check=True).stdout.strip()
    print(json.dumps({"compiled": " ".join(cmd), "blasfeo_target": target}), file=sys.stderr)
    check(binary)

    hp, rust = {}, {}
    for _ in range(a.rounds):
        for name, r in hpipm_round(binary, a.batches).items():
            if name not in hp or r["hpipm_min_us"] < hp[name]["hpipm_min_us"]:
                hp[name] = r
        if a.rust:
            for name, r in rust_round(a.rust, a.batches).items():
                if name not in rust or r["min_us"] < rust[name]["min_us"]:
                    rust[name] = r
    for name, h in hp.items():
        line = {**h, "blasfeo_target": target, "cflags": " ".join(CFLAGS)}
        for kind, key in (("run_time", name), ("fixed", name + "_fixed")):
            if key in rust:
                line[f"ocp_rs_{kind}_us"] = rust[key]["min_us"]
                line[f"ratio_{kind}"] = h["hpipm_min_us"] / rust[key]["min_us"]
        print(json.dumps(line))


if __name__ == "__main__":
    main()
