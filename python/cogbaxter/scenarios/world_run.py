"""``cogbaxter run world``: run the simulated Baxter world open-loop and look at it.

The world of a scenario file runs under the one-node ``reach`` hierarchy
(:mod:`cogbaxter.world.demo`): each arm goes through the fingertip positions given with
``--visit`` by dead reckoning (IK on the robot's own model), or stays at home. The command
writes a few frames of each hand camera and a third-person view as PNGs, and prints what
happened: the human's events, where the blocks ended up, each arm's dead-reckoning miss.
"""

from __future__ import annotations

import argparse
import math
import time
from collections.abc import Sequence
from pathlib import Path

import cv2
import numpy as np

from cogbaxter.baxter.names import ARMS
from cogbaxter.hierarchy import ActiveHierarchy, update
from cogbaxter.vision import CameraModel, look_at
from cogbaxter.world import BaxterWorld, Waypoint, builtin_scenarios, load_scenario, reach_hierarchy


def parse_visit(text: str) -> tuple[str, Waypoint]:
    """``left:0.45,0.70,-0.05`` -> the left arm's fingertips to (0.45, 0.70, -0.05), yaw pi.

    Raises:
        argparse.ArgumentTypeError: for anything else.
    """
    arm, _, rest = text.partition(":")
    try:
        x, y, z = (float(v) for v in rest.split(","))
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected ARM:X,Y,Z, got {text!r}") from None
    if arm not in ARMS:
        raise argparse.ArgumentTypeError(f"the arm must be one of {', '.join(ARMS)}, got {arm!r}")
    return arm, Waypoint((x, y, z), yaw=math.pi, dwell=0.5)


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="cogbaxter run world",
        description="Run the simulated Baxter world open-loop and write camera frames as PNGs.",
        epilog="shipped scenarios: " + ", ".join(builtin_scenarios()),
    )
    parser.add_argument(
        "--scenario", default="paper", metavar="NAME|FILE", help="a shipped scenario or a file"
    )
    parser.add_argument("--seconds", type=float, default=3.0, help="simulated time (default 3)")
    parser.add_argument(
        "--visit",
        action="append",
        type=parse_visit,
        default=[],
        metavar="ARM:X,Y,Z",
        help="a fingertip position (base frame) for an arm to go to, in order (repeatable)",
    )
    parser.add_argument(
        "--frames", type=int, default=3, help="camera frames per arm to write (default 3)"
    )
    parser.add_argument("--out", type=Path, default=Path("out/world"), help="folder for PNGs")
    return parser


def _write(path: Path, image: np.ndarray) -> None:
    bgr = image[:, :, ::-1] if image.ndim == 3 else image
    if not cv2.imwrite(str(path), np.ascontiguousarray(bgr)):
        raise OSError(f"cannot write {path}")


def main(argv: Sequence[str] | None = None) -> int:
    """Runs the command; returns the exit status."""
    args = _parser().parse_args(argv)
    if args.seconds <= 0 or args.frames < 0:
        print("cogbaxter run world: --seconds must be positive and --frames not negative")
        return 2
    scenario = load_scenario(args.scenario)
    world = BaxterWorld(scenario)
    waypoints: dict[str, list[Waypoint]] = {}
    for arm, waypoint in args.visit:
        waypoints.setdefault(arm, []).append(waypoint)
    x = ActiveHierarchy.initial(reach_hierarchy(world, waypoints))
    cycles = max(1, round(args.seconds / world.cycle_period))
    keep = {round(k * (cycles - 1) / max(1, args.frames - 1)) for k in range(args.frames)}
    args.out.mkdir(parents=True, exist_ok=True)
    written: list[Path] = []
    start = time.perf_counter()
    for cycle in range(cycles):
        x = update(x)
        if cycle in keep:
            for arm in world.arms:
                frame = world.frame(arm)
                if frame is not None:
                    path = args.out / f"{scenario.name}_{arm}_{frame.sequence:04d}.png"
                    _write(path, frame.image)
                    written.append(path)
    wall = time.perf_counter() - start
    overview = world.truth.view(
        look_at((1.9, 0.0, 0.8), (0.35, 0.0, -0.25)), CameraModel.baxter_hand(1280, 800)
    )
    path = args.out / f"{scenario.name}_overview.png"
    _write(path, overview)
    written.append(path)
    print(
        f"{scenario.name}: {world.time:.2f} simulated s in {wall:.2f} s "
        f"({world.time / wall:.1f}x real time)"
    )
    for entry in world.truth.events:
        status = "" if entry.applied else " (skipped)"
        print(f"  {entry.time:7.2f} s  {entry.kind.value:<6} {entry.details}{status}")
    print("piles:", ", ".join(f"{t}: {' '.join(p)}" for t, p in world.truth.piles().items()))
    for arm in world.arms:
        model = world.simulated_arm(arm).X_BaseGripper()[:3, 3]
        true = world.truth.X_BaseGripper(arm)[:3, 3]
        miss = float(np.linalg.norm((true - model)[:2])) * 1000
        print(f"{arm} arm: the model puts the fingertips {miss:.1f} mm from where they are")
    print("wrote", ", ".join(str(p) for p in written))
    return 0


__all__ = ["main", "parse_visit"]
