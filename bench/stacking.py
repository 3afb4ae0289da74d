"""Tower heights: how tall a tower of 5 cm blocks stands 60 simulated seconds within 1 cm.

A tower stands if no block moves more than 1 cm from where it was put during the run. Towers
are built two ways: perfectly aligned (every block exactly on the one below, Bullet's hardest
case: coincident edges), and placed as a careful hand would, each block off by up to 2 mm and
1 degree of yaw (uniform, seeded). Each is tried with the scene's default settings and, as the
baseline in the same run, with Bullet's default solver mode (one friction direction, no
caching), and with twice the default solver iterations (20) for what they buy; all let
settled blocks sleep. The figure is the fraction of seeds that stand, per
height, and the tallest height at which every seed stood.

    .venv/bin/python bench/stacking.py [--quick] [--seconds S] [--seeds N] [--mass KG]
"""

from __future__ import annotations

import argparse

import numpy as np

from cogbaxter.spatial import Scene, SceneConfig

BLOCK = 0.05
TOLERANCE = 0.01

SETTINGS = {
    "default": SceneConfig(),
    "20 iterations": SceneConfig(solver_iterations=20),
    "baseline": SceneConfig(stacking_solver=False),
}


def pose(x: float, y: float, z: float, yaw: float) -> np.ndarray:
    X = np.eye(4)
    c, s = np.cos(yaw), np.sin(yaw)
    X[:2, :2] = [[c, -s], [s, c]]
    X[:3, 3] = (x, y, z)
    return X


def stands(
    config: SceneConfig, height: int, *, jitter: bool, seed: int, seconds: float, mass: float
) -> bool:
    """Whether a tower of `height` blocks stays within TOLERANCE for `seconds`."""
    rng = np.random.default_rng(seed)
    scene = Scene(config)
    scene.add_table("table", pose(0, 0, -0.025, 0), size=[1.0, 1.0, 0.05])
    starts = []
    for level in range(height):
        dx, dy = rng.uniform(-0.002, 0.002, 2) if jitter else (0.0, 0.0)
        yaw = np.radians(rng.uniform(-1, 1)) if jitter else 0.0
        X = pose(dx, dy, BLOCK / 2 + BLOCK * level, yaw)
        scene.add_block(f"b{level}", X, mass=mass)
        starts.append(X[:3, 3])
    ids = scene.block_ids()
    for _ in range(round(seconds * 4)):
        scene.step(60)  # a quarter of a second
        drift = max(
            np.linalg.norm(scene.pose(b)[:3, 3] - p) for b, p in zip(ids, starts, strict=True)
        )
        if drift > TOLERANCE:
            return False
        if not any(scene.is_awake(b) for b in ids):
            return True  # asleep, nothing left in the scene to wake it
    return True


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--quick", action="store_true", help="a short smoke run")
    parser.add_argument("--seconds", type=float, help="simulated seconds per tower")
    parser.add_argument("--seeds", type=int, help="placements tried per height (jittered)")
    parser.add_argument("--mass", type=float, default=0.1, help="block mass (kg)")
    args = parser.parse_args()
    seconds = args.seconds or (5.0 if args.quick else 60.0)
    seeds = args.seeds or (1 if args.quick else 5)
    heights = [4, 6] if args.quick else list(range(4, 21, 2))
    print(
        f"towers of {args.mass:g} kg, 5 cm blocks, {seconds:g} s, stand = every block "
        f"within {TOLERANCE * 100:g} cm"
    )
    for setting, config in SETTINGS.items():
        for jitter in (False, True):
            tries = seeds if jitter else 1
            cells, tallest, broken = [], 0, False
            for height in heights:
                stood = sum(
                    stands(
                        config, height, jitter=jitter, seed=seed, seconds=seconds, mass=args.mass
                    )
                    for seed in range(tries)
                )
                cells.append(f"{height}:{stood}/{tries}")
                if stood == tries and not broken:
                    tallest = height
                else:
                    broken = True
            placement = "jittered 2 mm / 1 deg" if jitter else "perfectly aligned"
            print(
                f"  {setting:<13} {placement:<22} tallest always standing: {tallest:2d}   "
                + "  ".join(cells)
            )


if __name__ == "__main__":
    main()
