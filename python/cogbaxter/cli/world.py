"""``cogbaxter run world``: run the simulated Baxter world open-loop and look at it.

The run is :func:`cogbaxter.scenarios.world_run.run_open_loop`; this prints what happened:
the human's events, where the blocks ended up, each arm's dead-reckoning miss, the files.
"""

from __future__ import annotations

import argparse
import math
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from cogbaxter.cli import arguments
from cogbaxter.cli.output import interrupted
from cogbaxter.scenarios.world_run import WorldRun, run_open_loop
from cogbaxter.world import Waypoint, builtin_scenarios, load_scenario


def parse_visit(text: str) -> tuple[str, Waypoint]:
    """``left:0.45,0.70,-0.05`` -> the left arm's fingertips to (0.45, 0.70, -0.05), yaw pi.

    Raises:
        argparse.ArgumentTypeError: for anything else.
    """
    arm, _, rest = text.partition(":")
    try:
        x, y, z = (float(v) for v in rest.split(","))
    except ValueError:
        raise arguments.Error(f"expected ARM:X,Y,Z, got {text!r}") from None
    if not all(math.isfinite(v) for v in (x, y, z)):
        raise arguments.Error(f"expected finite coordinates, got {text!r}")
    if arm not in ("left", "right"):
        raise arguments.Error(f"the arm must be left or right, got {arm!r}")
    return arm, Waypoint((x, y, z), yaw=math.pi, dwell=0.5)


def parser() -> argparse.ArgumentParser:
    """The scenario's options."""
    parser = argparse.ArgumentParser(
        prog="cogbaxter run world",
        description="Run the simulated Baxter world open-loop and write camera frames as PNGs.",
        epilog="shipped scenarios: " + ", ".join(builtin_scenarios()),
    )
    parser.add_argument(
        "--scenario", default="paper", metavar="NAME|FILE", help="a shipped scenario or a file"
    )
    parser.add_argument(
        "--seconds",
        type=arguments.bounded_float(0.001, 3600.0),
        default=3.0,
        help="simulated seconds, up to an hour (default 3)",
    )
    parser.add_argument(
        "--visit",
        action="append",
        type=parse_visit,
        default=[],
        metavar="ARM:X,Y,Z",
        help="a fingertip position (base frame) for an arm to go to, in order (repeatable)",
    )
    parser.add_argument(
        "--frames",
        type=arguments.bounded_int(0, 1000),
        default=3,
        help="camera frames per arm to write (default 3)",
    )
    parser.add_argument(
        "--out", type=arguments.writable_folder, default=Path("out/world"), help="folder for PNGs"
    )
    return parser


def main(argv: Sequence[str]) -> int:
    """Runs the command; returns the exit status."""
    args = parser().parse_args(argv)
    scenario = load_scenario(args.scenario)
    waypoints: dict[str, list[Waypoint]] = {}
    for arm, waypoint in args.visit:
        waypoints.setdefault(arm, []).append(waypoint)
    run = WorldRun()
    try:
        run_open_loop(scenario, waypoints, args.seconds, args.frames, args.out, result=run)
    except KeyboardInterrupt:
        _report(scenario.name, run)
        return interrupted(f"{run.cycles} cycles completed")
    _report(scenario.name, run)
    return 0


def _report(name: str, run: WorldRun) -> None:
    world = run.world
    if world is None:
        return
    rate = f"{world.time / run.wall:.1f}x real time" if run.wall > 0 else "no time measured"
    print(f"{name}: {world.time:.2f} simulated s in {run.wall:.2f} s ({rate})")
    for entry in world.truth.events:
        status = "" if entry.applied else " (skipped)"
        print(f"  {entry.time:7.2f} s  {entry.kind.value:<6} {entry.details}{status}")
    print("piles:", ", ".join(f"{t}: {' '.join(p)}" for t, p in world.truth.piles().items()))
    for arm in world.arms:
        model = world.simulated_arm(arm).X_BaseGripper()[:3, 3]
        true = world.truth.X_BaseGripper(arm)[:3, 3]
        miss = float(np.linalg.norm((true - model)[:2])) * 1000
        print(f"{arm} arm: the model puts the fingertips {miss:.1f} mm from where they are")
    print("wrote", ", ".join(str(p) for p in run.written) or "nothing")


__all__ = ["main", "parse_visit"]
