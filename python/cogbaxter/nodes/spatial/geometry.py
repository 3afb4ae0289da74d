"""Small pose helpers of the Spatial node."""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from cogbaxter.nodes.records import Position, fold_yaw
from cogbaxter.nodes.spatial.belief import BlockPose


def block_pose_of(X: NDArray[np.float64]) -> BlockPose:
    """A block's :class:`BlockPose` from its 4x4 pose: a cube's yaw is taken from whichever
    of its axes lies nearest the horizontal plane, its tilt from whichever lies nearest
    vertical."""
    R = X[:3, :3]
    up = int(np.argmax(np.abs(R[2, :])))
    tilt = math.acos(min(1.0, abs(float(R[2, up]))))
    side = R[:, (up + 1) % 3]
    yaw = fold_yaw(math.atan2(float(side[1]), float(side[0])))
    p = X[:3, 3]
    return BlockPose((float(p[0]), float(p[1]), float(p[2])), yaw, tilt)


def block_poses(X: NDArray[np.float64]) -> list[BlockPose]:
    """:func:`block_pose_of` for a batch of (N, 4, 4) poses, in one pass."""
    if len(X) == 0:
        return []
    R = X[:, :3, :3]
    n = np.arange(len(X))
    up = np.argmax(np.abs(R[:, 2, :]), axis=1)
    tilt = np.arccos(np.minimum(1.0, np.abs(R[n, 2, up])))
    side = R[n, :, (up + 1) % 3]
    quarter = math.pi / 2
    yaw = (np.arctan2(side[:, 1], side[:, 0]) + quarter / 2) % quarter - quarter / 2
    p = X[:, :3, 3]
    return [
        BlockPose((float(a), float(b), float(c)), float(y), float(t))
        for (a, b, c), y, t in zip(p.tolist(), yaw.tolist(), tilt.tolist(), strict=True)
    ]


def distance(a: Position, b: Position) -> float:
    """Euclidean distance between two positions."""
    return math.dist(a, b)


def horizontal(a: Position, b: Position) -> float:
    """Horizontal distance between two positions."""
    return math.hypot(a[0] - b[0], a[1] - b[1])


__all__ = ["block_pose_of", "block_poses", "distance", "horizontal"]
