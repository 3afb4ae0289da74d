"""Benchmarks cogbaxter's inverse and forward kinematics against KDL, measured in the same run.

1. The TRAC-IK protocol (ik_tests), for both arms: 10,000 joint vectors uniform within the
   limits (fixed seed), target = FK, every solve seeded from the mid-range configuration, full
   6-D pose at 1e-5 tolerance, 5 ms timeout. cogbaxter's solver and KDL's
   ChainIkSolverPos_NR_JL (one iteration per call, looped until success or timeout: TRAC-IK's
   "KDL" column) are timed by the C++ executable ``ik_bench``, alternating target by target.
2. Top-down grasps over the three table surfaces of cogbaxter.baxter.layout, seeded from each
   arm's home configuration: block positions at stack heights of 1..5 cubes, at 16 yaws,
   through the Python API (cube symmetry, and a given yaw), and the given-yaw targets again in
   C++ for both solvers.
3. Batch forward kinematics throughput, (N, 7) -> (N, 4, 4) from Python, against KDL's FK in
   C++ and a Python loop of single calls.

Usage: .venv/bin/python bench/ik.py [--quick] [--samples N] [--seed S] [--markdown]
Run scripts/setup first (it builds ik_bench under build/<wheel tag>/bench).
"""

from __future__ import annotations

import os

# One thread means one: numpy's BLAS worker threads would otherwise spin beside the timed
# loop (they must be limited before numpy loads).
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import argparse
import itertools
import json
import math
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from cogbaxter import kinematics
from cogbaxter.baxter import layout
from cogbaxter.kinematics import IkSolver

ROOT = Path(__file__).resolve().parent.parent


def ik_bench_executable() -> Path:
    """The ik_bench of the most recently built development tree."""
    found = sorted(ROOT.glob("build/*/bench/ik_bench"), key=lambda p: p.stat().st_mtime)
    if not found:
        sys.exit("bench/ik.py: no build/*/bench/ik_bench; run scripts/setup first")
    return found[-1]


def run_ik_bench(arguments: list[str]) -> dict:
    command = [str(ik_bench_executable()), "--urdf", str(kinematics.baxter_urdf_path())]
    output = subprocess.run(command + arguments, check=True, capture_output=True, text=True)
    for line in output.stderr.splitlines():  # failures on targets reachable by construction
        print(f"    {line}")
    return json.loads(output.stdout)


def summary(times: list[float], successes: int) -> dict:
    """The figures ik_bench reports, for times measured here."""
    ordered = sorted(times)
    q = (
        statistics.quantiles(ordered, n=100, method="inclusive")
        if len(ordered) > 1
        else ordered * 99
    )
    return {
        "runs": len(times),
        "successes": successes,
        "solve_rate": successes / len(times),
        "mean_all": statistics.fmean(times),
        "p25": q[24],
        "p50": statistics.median(ordered),
        "p75": q[74],
        "p99": q[98],
    }


def ms(seconds: float) -> str:
    return f"{seconds * 1e3:.3f}"


def row(name: str, s: dict) -> str:
    iqr = f"{ms(s['p25'])}-{ms(s['p75'])}"
    return (
        f"| {name} | {100 * s['solve_rate']:.2f} % | {ms(s['mean_all'])} | {ms(s['p50'])} "
        f"| {iqr} | {ms(s['p99'])} |"
    )


HEADER = (
    "| solver | solve rate | mean, all runs (ms) | median (ms) | IQR (ms) | p99 (ms) |\n"
    "|---|---|---|---|---|---|"
)


def trac_ik_protocol(samples: int, seed: int) -> None:
    print(f"\n## TRAC-IK protocol: {samples} targets per arm, nominal seed, 1e-5, 5 ms\n")
    print(HEADER)
    ratios = []
    for arm in kinematics.ARMS:
        r = run_ik_bench(
            ["--tip", f"{arm}_gripper", "--samples", str(samples), "--seed", str(seed)]
        )
        assert r["ours"]["rejected"] == 0, "a claimed solution failed the independent check"
        print(row(f"cogbaxter, {arm} arm", r["ours"]))
        print(row(f"KDL NR_JL, {arm} arm", r["kdl"]))
        ratios.append((arm, r))
    for arm, r in ratios:
        ours, kdl = r["ours"], r["kdl"]
        print(
            f"\n{arm}: cogbaxter is {kdl['mean_all'] / ours['mean_all']:.0f}x faster than KDL on "
            f"the mean over all runs, {kdl['p50'] / ours['p50']:.0f}x on the median; faster on "
            f"{100 * r['ours_faster_fraction']:.1f} % of the targets; mean over successes "
            f"{ms(ours['mean_success'])} ms vs {ms(kdl['mean_success'])} ms"
        )
    fk, jac = ratios[0][1]["fk_per_call"], ratios[0][1]["jacobian_per_call"]
    print(
        f"\nPer call (C++, left arm): FK {fk['ours'] * 1e6:.3f} us (KDL {fk['kdl'] * 1e6:.3f} us, "
        f"{fk['kdl'] / fk['ours']:.1f}x), FK + Jacobian {jac['ours'] * 1e6:.3f} us (KDL Jacobian "
        f"alone {jac['kdl'] * 1e6:.3f} us, {jac['kdl'] / jac['ours']:.1f}x)"
    )


def top_down(spacing: float, yaws: int) -> None:
    edge = layout.REACH_BLOCK_EDGE
    heights = [layout.TABLE_TOP_Z + edge / 2 + k * edge for k in range(layout.REACH_STACK_HEIGHT)]
    yaw_values = [i * (math.pi / 2) / yaws for i in range(yaws)]
    print(
        f"\n## Top-down grasps from the home configuration: block positions {spacing} m apart, "
        f"{len(heights)} stack heights, {4 * yaws} yaws, 5 ms timeout\n"
    )
    print(HEADER)
    for arm in kinematics.ARMS:
        chain = kinematics.baxter_chain(arm)
        solver = IkSolver(chain)
        home = np.array(layout.HOMES[arm].joints)
        for table in layout.TABLES.values():
            reachable = table in layout.reachable_tables(arm)
            cases = list(itertools.product(table.grid(spacing, edge / 2), heights, yaw_values))
            results = {}
            for symmetry in (4, 1):
                times, ok, poses = [], 0, []
                for (x, y), z, yaw in cases:
                    t0 = time.perf_counter()
                    r = solver.solve_top_down([x, y, z], yaw, home, yaw_symmetry=symmetry)
                    times.append(time.perf_counter() - t0)
                    ok += r.ok
                    poses.append(r.X_BaseTarget)
                results[symmetry] = (summary(times, ok), poses)
            label = f"{arm} arm, {table.name}{'' if reachable else ' (out of reach)'}"
            print(row(f"cogbaxter (Python), {label}, cube yaw", results[4][0]))
            print(row(f"cogbaxter (Python), {label}, given yaw", results[1][0]))
            with tempfile.TemporaryDirectory() as tmp:
                targets, seeds = Path(tmp) / "targets.f64", Path(tmp) / "seeds.f64"
                np.ascontiguousarray(results[1][1], dtype=np.float64).tofile(targets)
                np.tile(home, (len(cases), 1)).tofile(seeds)
                r = run_ik_bench(
                    ["--tip", f"{arm}_gripper", "--targets", str(targets), "--seeds", str(seeds)]
                )
            print(row(f"cogbaxter (C++), {label}, given yaw", r["ours"]))
            print(row(f"KDL NR_JL (C++), {label}, given yaw", r["kdl"]))


def batch_fk(count: int, repeats: int) -> None:
    chain = kinematics.baxter_chain("left")
    q = np.random.default_rng(0).uniform(chain.lower, chain.upper, size=(count, 7))
    out = np.empty((count, 4, 4))
    batch = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        chain.fk_batch(q, out=out)
        batch.append((time.perf_counter() - t0) / count)
    single = []
    loop = q[: min(count, 20000)]
    for _ in range(repeats):
        t0 = time.perf_counter()
        for qi in loop:
            chain.fk(qi)
        single.append((time.perf_counter() - t0) / len(loop))
    kdl = run_ik_bench(
        ["--tip", "left_gripper", "--samples", str(min(count, 20000)), "--seed", "3", "--no-kdl"]
    )
    kdl_fk = kdl["fk_per_call"]["kdl"]
    b, s = statistics.median(batch), statistics.median(single)
    print(f"\n## Batch forward kinematics, {count} configurations, median of {repeats}\n")
    print("| method | per configuration (us) | throughput (M/s) | spread (us) |")
    print("|---|---|---|---|")

    def fk_row(name: str, seconds: float, spread: str) -> None:
        print(f"| {name} | {seconds * 1e6:.3f} | {1e-6 / seconds:.2f} | {spread} |")

    def spread(values: list[float]) -> str:
        return f"{min(values) * 1e6:.3f}-{max(values) * 1e6:.3f}"

    fk_row("Chain.fk_batch (Python, one call)", b, spread(batch))
    fk_row("Chain.fk in a Python loop", s, spread(single))
    fk_row("KDL ChainFkSolverPos_recursive (C++ loop)", kdl_fk, "")
    print(
        f"\nfk_batch is {kdl_fk / b:.1f}x KDL's per-call FK in C++ and {s / b:.0f}x the Python loop"
    )


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--quick", action="store_true", help="a fast smoke run (small samples)")
    parser.add_argument(
        "--samples", type=int, default=10000, help="TRAC-IK protocol targets per arm"
    )
    parser.add_argument("--seed", type=int, default=1, help="seed of the protocol's joint vectors")
    args = parser.parse_args()
    samples = 300 if args.quick else args.samples
    print(f"cogbaxter IK benchmark; ik_bench: {ik_bench_executable()}")
    trac_ik_protocol(samples, args.seed)
    top_down(spacing=0.1 if args.quick else 0.05, yaws=1 if args.quick else 4)
    batch_fk(count=10000 if args.quick else 200000, repeats=3 if args.quick else 7)
    return 0


if __name__ == "__main__":
    sys.exit(main())
