"""Alternates the Pinocchio benchmark (pinocchio_dynamics.cpp) and ours (the `multibody_bench`
example) for a number of rounds on whatever core the caller pins, and prints a Markdown table of
both minima and their ratio (Pinocchio / ocp-rs: above 1 means ocp-rs is faster). Recipe in
docs/multibody.md, "Timings against Pinocchio".

    taskset -c 1 python3 pinocchio_compare.py --pinocchio BIN --solo-txt solo12.txt \
        --rust target/release/examples/multibody_bench --solo-urdf solo12.urdf --rounds 5
"""

import argparse
import json
import subprocess


def run(cmd):
    out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    return {(r["model"], r["algorithm"]): r["us"] for r in map(json.loads, out.splitlines())}


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--pinocchio", required=True)
    p.add_argument("--solo-txt", required=True)
    p.add_argument("--rust", required=True)
    p.add_argument("--solo-urdf", required=True)
    p.add_argument("--rounds", type=int, default=5)
    a = p.parse_args()
    best = {"pin": {}, "ours": {}}
    for _ in range(a.rounds):
        for side, cmd in (("pin", [a.pinocchio, a.solo_txt]), ("ours", [a.rust, a.solo_urdf])):
            for k, us in run(cmd).items():
                best[side][k] = min(us, best[side].get(k, float("inf")))
    print("| model | algorithm | Pinocchio µs | ocp-rs µs | Pinocchio / ocp-rs |")
    print("|---|---|---|---|---|")
    for k in best["pin"]:
        pin, ours = best["pin"][k], best["ours"][k]
        print(f"| {k[0]} | {k[1]} | {pin:.3f} | {ours:.3f} | {pin / ours:.2f} |")


if __name__ == "__main__":
    main()
