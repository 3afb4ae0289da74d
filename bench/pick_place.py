"""Pick-and-place trial campaign of the Controller nodes: servoing against dead reckoning.

For each arm, ``--trials`` seeded trials (:mod:`cogbaxter.nodes.trials`: a ``paper``-like
world with the 1-2 cm calibration miss drawn per seed, sensor noise and camera latency; a block
at a random position and any yaw on the arm's own or the shared table, put on another block or
on a table spot), run twice: with visual servoing (the controller as shipped) and with it off
(dead reckoning from the measured joints and the positions the camera reported). Printed side
by side: success rates (the block standing within 1 cm and 5 degrees of the goal), the
failures by reason, the final position and yaw errors (median, p95), and the simulated time.

    .venv/bin/python bench/pick_place.py [--trials 200] [--arm left|right|both] [--first 0]
        [--servo-only]
"""

from __future__ import annotations

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import argparse
import collections
import math
import re
import statistics
import time

import numpy as np

from cogbaxter.nodes.trials import TrialResult, run_trial


def summary(results: list[TrialResult]) -> list[str]:
    ok = [r for r in results if r.success]
    errors = [r.position_error * 1000 for r in results if not math.isnan(r.position_error)]
    yaws = [math.degrees(r.yaw_error) for r in results if not math.isnan(r.yaw_error)]
    seconds = [r.seconds for r in ok]
    lines = [f"success {len(ok)}/{len(results)} = {100 * len(ok) / max(1, len(results)):.1f} %"]
    if errors:
        lines.append(
            f"position error median {statistics.median(errors):.1f} mm, "
            f"p95 {np.percentile(errors, 95):.1f} mm; yaw error median "
            f"{statistics.median(yaws):.1f} deg, p95 {np.percentile(yaws, 95):.1f} deg"
        )
    if seconds:
        lines.append(f"simulated time of a success: median {statistics.median(seconds):.2f} s")
    # Misses grouped by kind: the figures in the reasons become N.
    reasons = collections.Counter(
        re.sub(r"\d+(\.\d+)?", "N", r.reason) for r in results if not r.success
    )
    lines += [f"  {count:4d} x {reason}" for reason, count in reasons.most_common()]
    return lines


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--trials", type=int, default=200, help="trials per arm (default 200)")
    parser.add_argument("--first", type=int, default=0, help="the first seed (default 0)")
    parser.add_argument("--arm", choices=["left", "right", "both"], default="both")
    parser.add_argument("--quiet", action="store_true", help="no line per trial")
    parser.add_argument(
        "--servo-only", action="store_true", help="skip the dead-reckoning runs (half the time)"
    )
    args = parser.parse_args()
    arms = ["left", "right"] if args.arm == "both" else [args.arm]
    modes = (True,) if args.servo_only else (True, False)
    start = time.perf_counter()
    for arm in arms:
        runs: dict[bool, list[TrialResult]] = {True: [], False: []}
        for seed in range(args.first, args.first + args.trials):
            for servo in modes:
                runs[servo].append(run_trial(seed, arm, servo))
            if not args.quiet:
                s = runs[True][-1]
                line = (
                    f"{arm} {seed:4d}  servo {'ok  ' if s.success else 'FAIL'} "
                    f"{s.position_error * 1000:5.1f} mm {s.reason[:60]:60s}"
                )
                if not args.servo_only:
                    d = runs[False][-1]
                    line += f" | dead reckoning {'ok  ' if d.success else 'FAIL'} {d.reason[:50]}"
                print(line, flush=True)
        print(f"== {arm} arm, seeds {args.first}..{args.first + args.trials - 1}")
        for servo, label in ((True, "visual servoing"), (False, "dead reckoning")):
            if servo not in modes:
                continue
            print(f"{label}:")
            for line in summary(runs[servo]):
                print(f"  {line}")
    print(f"({time.perf_counter() - start:.0f} s wall)")


if __name__ == "__main__":
    main()
