"""Predict before committing: simulate a put on a copy of the believed scene.

The paper leaves prediction as future work ("opportunities for the agent to predict outcomes
... without committing to them"). Here, before a put goal is given, the put block is placed at
the goal pose (just above it, as a released block) in the imagination scene restored from the
belief, and physics runs until everything near it is still (at least a quarter of a second)
or ``predict_seconds`` have passed. The put *stands* if the block ends within
``stand_tolerance`` of the goal, upright, and no believed block moved more than that.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from cogbaxter.baxter.placement import yaw_pose
from cogbaxter.nodes.records import Position
from cogbaxter.nodes.spatial.belief import SpatialBelief
from cogbaxter.nodes.spatial.geometry import block_pose_of, distance
from cogbaxter.nodes.spatial.minds_eye import MindsEye
from cogbaxter.spatial import BodyKind, Scene

_STILL = 5e-4
"""Largest motion (m) over one cycle of every block for the scene to count as still."""

_MIN_SECONDS = 0.25
_MAX_TILT = 0.1


@dataclass(frozen=True)
class Prediction:
    """The outcome of a predicted put.

    Attributes:
        stands: whether the block would stand where it is put, disturbing nothing.
        final: where the put block's centre ends.
        disturbed: the believed blocks that would move (fall) because of it.
        seconds: simulated time the prediction ran.
    """

    stands: bool
    final: Position
    disturbed: tuple[str, ...]
    seconds: float


def _block_positions(scene: Scene) -> tuple[list[str], NDArray[np.float64]]:
    snapshot = scene.snapshot()
    rows = np.flatnonzero(snapshot.kind == int(BodyKind.BLOCK))
    ids = snapshot.ids
    return [ids[i] for i in rows], snapshot.pose[rows, :3, 3]


def predict_put(
    workspace: MindsEye, belief: SpatialBelief, position: Position, yaw: float
) -> Prediction:
    """Simulates letting a block go at ``position`` (its centre) with ``yaw`` in ``belief``'s
    scene."""
    cfg = workspace.config
    scene = workspace.imagine(belief)
    put = "_put"
    x, y, z = position
    scene.add_block(
        put,
        yaw_pose(x, y, z + cfg.drop_gap, yaw),
        size=cfg.block_edge,
        mass=cfg.block_mass,
        friction=cfg.block_friction,
    )
    ids, start = _block_positions(scene)
    last = start
    cycles = max(1, round(cfg.predict_seconds / cfg.cycle_period))
    minimum = round(_MIN_SECONDS / cfg.cycle_period)
    done = 0
    for done in range(1, cycles + 1):
        scene.step(workspace.substeps)
        _, now = _block_positions(scene)
        still = float(np.max(np.linalg.norm(now - last, axis=1))) <= _STILL
        last = now
        if still and done >= minimum:
            break
    moved = np.linalg.norm(last - start, axis=1)
    k = ids.index(put)
    final = block_pose_of(scene.pose(put))
    disturbed = tuple(b for i, b in enumerate(ids) if i != k and moved[i] > cfg.stand_tolerance)
    stands = (
        distance(final.position, position) <= cfg.stand_tolerance
        and final.tilt <= _MAX_TILT
        and not disturbed
    )
    return Prediction(stands, final.position, disturbed, done * cfg.cycle_period)


__all__ = ["Prediction", "predict_put"]
