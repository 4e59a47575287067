"""The Rust side of the size sweep for the peer scripts (`crocoddyl_sweep.py`, `hpipm_sweep.py`):
one round of `lqr_sweep --json --fixed`, one JSON line per case, keyed by case name."""

import json
import subprocess


def rust_round(binary, batches):
    run = subprocess.run([binary, "--json", "--fixed", "--batches", str(batches)],
                         capture_output=True, text=True, check=True)
    return {r["case"]: r for r in map(json.loads, run.stdout.split("\n")[:-1])}
