"""The arms' calibration error: per-joint offsets between the robot's model and the true arm.

Baxter's joint encoders and kinematic model are not accurate enough to pick up a 5 cm block
by dead reckoning (the paper, Section 4): commanding the joints that the model says put the
fingertips over a block leaves them a centimetre or two away. The simulated arm reproduces
this with a fixed offset per joint: the true angle is the encoder angle plus the offset, and
the cameras ride on the true arm, so servoing on what the camera sees cancels the error.

:func:`draw_offsets` draws seeded offsets sized so that dead reckoning misses each block
position of the arm's tables by an amount in a given range (horizontally, where a grasp
needs it); :func:`dead_reckoning_miss` measures the miss of any offsets over those positions.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Mapping

import numpy as np
from numpy.typing import NDArray

from cogbaxter.baxter.layout import REACH_BLOCK_EDGE, ArmHome, Table
from cogbaxter.baxter.names import ARMS, REACH
from cogbaxter.baxter.workspace import Workspace
from cogbaxter.kinematics import IkOptions, IkSolver, baxter_chain
from cogbaxter.world.scenario import CalibrationSettings

GRASP_HEIGHTS = (REACH_BLOCK_EDGE / 2, 2.5 * REACH_BLOCK_EDGE)
"""Heights above the table top of the fingertips at which the miss is measured: a block on
the table and the top of a three-block stack."""

WORLD_IK = IkOptions(timeout=math.inf, max_attempts=50)
"""The IK budget of every solve made while a world is built: attempts, not wall-clock time,
so that the same scenario and seed give the same world in every process whatever the
machine's load (a solve cut short by a timeout ends at a load-dependent iterate). Every grasp
over the layout's tables solves within 6 attempts; 50 leaves room for moved tables.
"""

MAX_DRAWS = 200
"""Random directions tried before :func:`draw_offsets` gives up on a range."""


def grasp_configurations(
    arm: str, tables: tuple[Table, ...], home: ArmHome, spacing: float = 0.05
) -> NDArray[np.float64]:
    """(N, 7) joint angles of top-down grasps over a grid of block positions on ``tables``,
    at :data:`GRASP_HEIGHTS`, found by IK from the home configuration."""
    return _grasp_configurations(
        arm,
        tuple((t.top_centre, t.size) for t in tables),
        home.joints,
        home.yaw,
        spacing,
    )


@functools.cache
def _grasp_configurations(
    arm: str,
    tables: tuple[tuple[tuple[float, float, float], tuple[float, float]], ...],
    home: tuple[float, ...],
    yaw: float,
    spacing: float,
) -> NDArray[np.float64]:
    solver = IkSolver(baxter_chain(arm))
    seed = np.array(home)
    found = []
    for top_centre, size in tables:
        table = Table("t", top_centre, size)
        for x, y in table.grid(spacing, REACH_BLOCK_EDGE / 2):
            for height in GRASP_HEIGHTS:
                result = solver.solve_top_down(
                    [x, y, top_centre[2] + height],
                    yaw=yaw,
                    seed=seed,
                    yaw_symmetry=4,
                    options=WORLD_IK,
                )
                if result.ok:
                    found.append(result.q)
    q = np.array(found).reshape(-1, 7)
    q.setflags(write=False)
    return q


def dead_reckoning_miss(
    arm: str, q: NDArray[np.float64], offsets: NDArray[np.float64]
) -> NDArray[np.float64]:
    """Horizontal distance (m) between where the model puts the fingertips, FK(q), and where
    they truly are, FK(q + offsets), for each configuration of ``q`` (N, 7)."""
    chain = baxter_chain(arm)
    p_model = chain.fk_batch(np.ascontiguousarray(q))[:, :2, 3]
    p_true = chain.fk_batch(np.ascontiguousarray(q + offsets))[:, :2, 3]
    return np.linalg.norm(p_true - p_model, axis=1)


def draw_offsets(
    arm: str,
    q: NDArray[np.float64],
    miss: tuple[float, float],
    rng: np.random.Generator,
) -> NDArray[np.float64]:
    """Seeded offsets whose dead-reckoning miss over the configurations ``q`` lies in
    ``miss`` = (least, most) metres at every one of them.

    A random direction in joint space is scaled so that the median miss is the middle of the
    range; directions whose misses spread wider than the range are drawn again.

    Raises:
        ValueError: for a range that is empty or negative, or one too narrow for any of
            :data:`MAX_DRAWS` directions.
    """
    low, high = miss
    if not 0 <= low <= high:
        raise ValueError(f"miss: expected 0 <= least <= most, got {miss}")
    if high == 0:
        return np.zeros(7)
    if len(q) == 0:
        raise ValueError(f"{arm} arm: no reachable grasp to size the calibration error on")
    middle = (low + high) / 2
    for _ in range(MAX_DRAWS):
        direction = rng.normal(size=7)
        # The miss is close to linear in the offsets at this size: scale once, then check.
        unit = dead_reckoning_miss(arm, q, direction * 1e-3)
        offsets = direction * 1e-3 * middle / float(np.median(unit))
        misses = dead_reckoning_miss(arm, q, offsets)
        if misses.min() >= low and misses.max() <= high:
            return offsets
    raise ValueError(
        f"{arm} arm: no calibration error in {MAX_DRAWS} draws gives a dead-reckoning miss "
        f"between {low} and {high} m everywhere on its tables; widen the range"
    )


def calibration_offsets(
    arms: Mapping[str, tuple[tuple[Table, ...], ArmHome]],
    miss: tuple[float, float],
    seed: int,
) -> dict[str, NDArray[np.float64]]:
    """Offsets for each arm (reachable tables and home given per arm), from one seed."""
    rng = np.random.default_rng(seed)
    return {
        arm: draw_offsets(arm, grasp_configurations(arm, tables, home), miss, rng)
        for arm, (tables, home) in arms.items()
    }


def world_offsets(
    settings: CalibrationSettings, workspace: Workspace
) -> dict[str, NDArray[np.float64]]:
    """Each arm's offsets in a world: the given ones, or drawn over its reachable tables.

    Raises:
        ValueError: for a miss range that no draw meets (see :func:`draw_offsets`).
    """
    if settings.offsets is not None:
        return {arm: np.array(settings.offsets[arm], dtype=np.float64) for arm in ARMS}
    arms = {
        arm: (tuple(workspace.tables[name] for name in REACH[arm]), workspace.homes[arm])
        for arm in ARMS
    }
    return calibration_offsets(arms, settings.miss, settings.seed)


__all__ = [
    "GRASP_HEIGHTS",
    "MAX_DRAWS",
    "WORLD_IK",
    "calibration_offsets",
    "dead_reckoning_miss",
    "draw_offsets",
    "grasp_configurations",
    "world_offsets",
]
