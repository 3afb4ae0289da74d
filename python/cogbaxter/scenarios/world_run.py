"""An open-loop run of the simulated Baxter world, writing camera frames as PNGs.

The world of a scenario file runs under the one-node ``reach`` hierarchy
(:mod:`cogbaxter.world.demo`): each arm goes through the fingertip positions it is given by
dead reckoning (IK on the robot's own model), or stays at home. A few frames of each hand
camera are written, and at the end a third-person view. ``cogbaxter run world``
(:mod:`cogbaxter.cli.world`) prints what happened.
"""

from __future__ import annotations

import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import cv2
import numpy as np

from cogbaxter.hierarchy import ActiveHierarchy, update
from cogbaxter.vision import CameraModel, look_at
from cogbaxter.world import BaxterWorld, Waypoint, WorldScenario, reach_hierarchy


@dataclass
class WorldRun:
    """What an open-loop run did, filled as it goes.

    Attributes:
        world: the simulated world (its truth says where everything ended up); None until
            it is built.
        cycles: update cycles completed.
        wall: wall-clock seconds spent.
        written: the PNG files written, in order.
    """

    world: BaxterWorld | None = None
    cycles: int = 0
    wall: float = 0.0
    written: list[Path] = field(default_factory=list)


def write_png(path: Path, image: np.ndarray) -> None:
    """Writes an RGB (or grey) image as a PNG.

    Raises:
        OSError: if it cannot be written.
    """
    bgr = image[:, :, ::-1] if image.ndim == 3 else image
    if not cv2.imwrite(str(path), np.ascontiguousarray(bgr)):
        raise OSError(f"cannot write {path}")


def run_open_loop(
    scenario: WorldScenario,
    visits: Mapping[str, Sequence[Waypoint]],
    seconds: float,
    frames: int,
    out: Path,
    *,
    result: WorldRun | None = None,
) -> WorldRun:
    """Runs the world for ``seconds`` under the reach hierarchy, writing ``frames`` frames per
    arm (spread over the run) and a final overview into ``out`` (created if missing).

    Args:
        scenario: the world to run.
        visits: per arm, the fingertip positions to go through, in order.
        seconds: simulated time to run, above 0.
        frames: camera frames per arm to write, 0 or more.
        out: the folder for the PNGs.
        result: the record to fill (a new one by default); filled as the run goes, so a
            caller whose run is interrupted keeps every frame written so far.

    Raises:
        ValueError: for ``seconds`` not above 0 or ``frames`` below 0.
        OSError: if the folder or a file cannot be written.
    """
    if not (np.isfinite(seconds) and seconds > 0) or frames < 0:
        raise ValueError("seconds must be positive and finite, frames not negative")
    world = BaxterWorld(scenario)
    result = WorldRun() if result is None else result
    result.world = world
    waypoints = {arm: list(points) for arm, points in visits.items()}
    x = ActiveHierarchy.initial(reach_hierarchy(world, waypoints))
    cycles = max(1, round(seconds / world.cycle_period))
    keep = {round(k * (cycles - 1) / max(1, frames - 1)) for k in range(frames)}
    out.mkdir(parents=True, exist_ok=True)
    start = time.perf_counter()
    try:
        for cycle in range(cycles):
            x = update(x)
            result.cycles += 1
            if cycle in keep:
                for arm in world.arms:
                    frame = world.frame(arm)
                    if frame is not None:
                        path = out / f"{scenario.name}_{arm}_{frame.sequence:04d}.png"
                        write_png(path, frame.image)
                        result.written.append(path)
    finally:
        result.wall = time.perf_counter() - start
    overview = world.truth.view(
        look_at((1.9, 0.0, 0.8), (0.35, 0.0, -0.25)), CameraModel.baxter_hand(1280, 800)
    )
    path = out / f"{scenario.name}_overview.png"
    write_png(path, overview)
    result.written.append(path)
    return result
