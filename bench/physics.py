"""Bullet scene throughput: physics substeps per second at 240 Hz for 6, 12 and 50 blocks.

Each scene (towers, or blocks scattered on a table) is timed under four settings, interleaved
so that all see the same machine load:

- baseline: Bullet's default solver mode (one friction direction, no caching), never sleeping;
- stacking: cogbaxter's solver mode (two friction directions with caching), never sleeping,
  i.e. the cost when every block is moving;
- default: stacking plus sleeping of settled blocks, the scene as shipped, timed from the
  moment the blocks are placed (they settle and sleep after about two seconds);
- settled: the same scene timed after 4 untimed seconds, once every block that can sleep
  does: the usual state of the world between manipulations, and of the mind's eye.

A last scene adds what the simulated world moves every 1/20 s: two grippers and 16 arm links
posed from outside, with one step() call per camera cycle. Figures are medians over repeats
with their p10-p90 spread, and each setting's ratio to the baseline.

    .venv/bin/python bench/physics.py [--quick] [--seconds S] [--repeats R] [--iterations N]
"""

from __future__ import annotations

import os

# One thread means one: numpy's BLAS worker threads would otherwise spin beside the timed
# loop (they must be limited before numpy loads).
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import argparse
import statistics
import time
from collections.abc import Callable

import numpy as np

from cogbaxter.spatial import Scene, SceneConfig

BLOCK = 0.05
RATE = 240


def settings(iterations: int) -> dict[str, SceneConfig]:
    return {
        "baseline": SceneConfig(stacking_solver=False, sleeping=False),
        "stacking": SceneConfig(sleeping=False, solver_iterations=iterations),
        "default": SceneConfig(solver_iterations=iterations),
        "settled": SceneConfig(solver_iterations=iterations),
    }


SETTLE_SECONDS = 4.0


def at(x: float, y: float, z: float) -> np.ndarray:
    X = np.eye(4)
    X[:3, 3] = (x, y, z)
    return X


def table(scene: Scene) -> None:
    scene.add_table("table", at(0.0, 0.0, -0.025), size=[1.5, 1.5, 0.05])


def towers(count: int, height: int) -> Callable[[Scene], None]:
    """`count` towers of `height` blocks, 10 cm apart."""

    def build(scene: Scene) -> None:
        table(scene)
        columns = int(np.ceil(np.sqrt(count)))
        for t in range(count):
            x, y = 0.1 * (t % columns), 0.1 * (t // columns)
            for level in range(height):
                scene.add_block(f"t{t}.{level}", at(x, y, BLOCK / 2 + BLOCK * level))

    return build


def scattered(count: int) -> Callable[[Scene], None]:
    """`count` blocks resting on the table in a grid, 8 cm apart."""

    def build(scene: Scene) -> None:
        table(scene)
        columns = int(np.ceil(np.sqrt(count)))
        for b in range(count):
            scene.add_block(f"b{b}", at(0.08 * (b % columns), 0.08 * (b // columns), BLOCK / 2))

    return build


def top_down(x: float, y: float, z: float) -> np.ndarray:
    X = np.diag([1.0, -1.0, -1.0, 1.0])
    X[:3, 3] = (x, y, z)
    return X


class Arms:
    """Two grippers and 16 link boxes circling above the blocks, moved every 1/20 s."""

    LINKS = 8

    def __init__(self, scene: Scene) -> None:
        self.scene = scene
        self.t = 0.0
        self.ids = [f"{arm}_link{i}" for arm in ("left", "right") for i in range(self.LINKS)]
        for arm in ("left", "right"):
            scene.add_gripper(arm, self.gripper_pose(arm))
            scene.command_gripper(arm, close=True)
        for i, X in zip(range(len(self.ids)), self.link_poses(), strict=True):
            scene.add_robot_body(self.ids[i], X, size=[0.08, 0.08, 0.15])

    def gripper_pose(self, arm: str) -> np.ndarray:
        sign = 1.0 if arm == "left" else -1.0
        phase = 2 * np.pi * 0.25 * self.t
        return top_down(0.2 + 0.1 * np.cos(phase), sign * (0.3 + 0.1 * np.sin(phase)), 0.25)

    def link_poses(self) -> np.ndarray:
        poses = []
        for arm in ("left", "right"):
            tip = self.gripper_pose(arm)[:3, 3]
            for i in range(self.LINKS):
                poses.append(at(tip[0] - 0.08 * i, tip[1], 0.45 + 0.05 * i))
        return np.stack(poses)

    def cycle(self, substeps: int) -> None:
        self.t += substeps / RATE
        for arm in ("left", "right"):
            self.scene.set_gripper_pose(arm, self.gripper_pose(arm))
        self.scene.set_robot_body_poses(self.ids, self.link_poses())
        self.scene.step(substeps)


def steps_per_second(
    build: Callable[[Scene], None],
    config: SceneConfig,
    seconds: float,
    *,
    with_arms: bool,
    settle: bool,
) -> float:
    scene = Scene(config)
    build(scene)
    substeps = round(seconds * RATE)
    if with_arms:
        arms = Arms(scene)
        cycle = RATE // 20
        for _ in range(round(SETTLE_SECONDS * 20) if settle else 0):
            arms.cycle(cycle)
        start = time.perf_counter()
        for _ in range(substeps // cycle):
            arms.cycle(cycle)
        elapsed = time.perf_counter() - start
        return (substeps // cycle) * cycle / elapsed
    if settle:
        scene.step(round(SETTLE_SECONDS * RATE))
    start = time.perf_counter()
    scene.step(substeps)
    return substeps / (time.perf_counter() - start)


def spread(figures: list[float]) -> str:
    if len(figures) < 2:
        return "single run"
    q = statistics.quantiles(figures, n=10)
    return f"p10-p90 {q[0]:8.0f}-{q[-1]:<8.0f}"


def measure(
    name: str,
    build: Callable[[Scene], None],
    configs: dict[str, SceneConfig],
    seconds: float,
    repeats: int,
    *,
    with_arms: bool = False,
) -> None:
    figures: dict[str, list[float]] = {s: [] for s in configs}
    for _ in range(repeats):  # interleaved, so every setting sees the same machine load
        for setting, config in configs.items():
            settle = setting == "settled"
            figures[setting].append(
                steps_per_second(build, config, seconds, with_arms=with_arms, settle=settle)
            )
    base = statistics.median(figures["baseline"])
    print(f"{name} ({seconds:g} simulated s, median of {repeats})")
    for setting, values in figures.items():
        median = statistics.median(values)
        print(
            f"  {setting:<9} {median:9.0f} steps/s  {median / RATE:6.1f}x real time  "
            f"({spread(values)})  {median / base:5.2f}x baseline"
        )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--quick", action="store_true", help="a short smoke run")
    parser.add_argument("--seconds", type=float, help="simulated seconds per run")
    parser.add_argument("--repeats", type=int, help="runs per scene and setting")
    parser.add_argument(
        "--iterations",
        type=int,
        default=SceneConfig().solver_iterations,
        help="solver iterations of the stacking and default settings",
    )
    args = parser.parse_args()
    configs = settings(args.iterations)
    seconds = args.seconds or (0.5 if args.quick else 4.0)
    repeats = args.repeats or (1 if args.quick else 7)
    scenes = [
        ("6 blocks, 1 tower of 6", towers(1, 6)),
        ("6 blocks, scattered", scattered(6)),
        ("12 blocks, 2 towers of 6", towers(2, 6)),
        ("12 blocks, scattered", scattered(12)),
        ("50 blocks, 10 towers of 5", towers(10, 5)),
        ("50 blocks, scattered", scattered(50)),
    ]
    if args.quick:
        scenes = scenes[:2]
    for name, build in scenes:
        measure(name, build, configs, seconds, repeats)
    measure(
        "12 blocks scattered + 2 grippers + 16 links moving at 20 Hz",
        scattered(12),
        configs,
        seconds,
        repeats,
        with_arms=True,
    )


if __name__ == "__main__":
    main()
