"""Where a block may be put: free space on a table or on a stack, checked against every body.

Whoever places a block in the simulated world (the scenario's initial layout, the human) puts
it at rest just above its support, never into another body: the block's box, grown by a
clearance, must not overlap any box of the scene's snapshot (blocks, arm links, gripper
parts, the human's hand; a cylinder counts as its bounding box, which is conservative).
Overlap is the separating-axis test for oriented boxes, vectorised over the scene's rows.
"""

from __future__ import annotations

import math
from collections.abc import Iterable

import numpy as np
from numpy.typing import NDArray

from cogbaxter.baxter.layout import Table
from cogbaxter.spatial import BoxScene, GripperSpec

DROP_GAP = 0.001
"""Height (m) above its support at which a placed block is let go: it settles at once."""


def yaw_pose(x: float, y: float, z: float, yaw: float = 0.0) -> NDArray[np.float64]:
    """A 4x4 pose at (x, y, z) turned by ``yaw`` about z."""
    X = np.eye(4)
    c, s = math.cos(yaw), math.sin(yaw)
    X[:2, :2] = [[c, -s], [s, c]]
    X[:3, 3] = (x, y, z)
    return X


def box_overlaps(
    X_WorldA: NDArray[np.float64],
    size_a: NDArray[np.float64],
    X_WorldB: NDArray[np.float64],
    size_b: NDArray[np.float64],
) -> NDArray[np.bool_]:
    """For each of the N boxes B (poses (N,4,4), sizes (N,3)), whether it overlaps box A.

    Boxes that only touch count as overlapping; grow a box's size to demand clearance.
    """
    R_A = X_WorldA[:3, :3]
    a = 0.5 * np.asarray(size_a, dtype=np.float64)
    b = 0.5 * np.asarray(size_b, dtype=np.float64)  # (N, 3)
    # B's axes and centre in A's frame: R[n, i, j] = A_i . B_j, t[n, i] = A_i . (cB - cA).
    R = np.einsum("ki,nkj->nij", R_A, X_WorldB[:, :3, :3])
    t = (X_WorldB[:, :3, 3] - X_WorldA[:3, 3]) @ R_A
    absR = np.abs(R) + 1e-12
    separated = np.any(np.abs(t) > a + np.einsum("nij,nj->ni", absR, b), axis=1)
    tB = np.einsum("ni,nij->nj", t, R)
    separated |= np.any(np.abs(tB) > np.einsum("nij,i->nj", absR, a) + b, axis=1)
    for i in range(3):
        i1, i2 = (i + 1) % 3, (i + 2) % 3
        for j in range(3):
            j1, j2 = (j + 1) % 3, (j + 2) % 3
            distance = np.abs(t[:, i2] * R[:, i1, j] - t[:, i1] * R[:, i2, j])
            reach = (
                a[i1] * absR[:, i2, j]
                + a[i2] * absR[:, i1, j]
                + b[:, j1] * absR[:, i, j2]
                + b[:, j2] * absR[:, i, j1]
            )
            separated |= distance > reach
    return ~separated


def space_is_free(
    X_WorldBlock: NDArray[np.float64],
    edge: float,
    boxes: BoxScene,
    ignore: Iterable[str],
    clearance: float,
    *,
    extra: tuple[NDArray[np.float64], NDArray[np.float64]] | None = None,
) -> bool:
    """Whether a cube of ``edge`` at ``X_WorldBlock``, grown by ``clearance`` on every side,
    overlaps none of the scene snapshot's boxes other than those named in ``ignore``, nor
    any of the ``extra`` boxes (poses (M,4,4), sizes (M,3))."""
    ignored = set(ignore)
    keep = np.array([i not in ignored for i in boxes.ids], dtype=bool)
    pose, size = boxes.pose[keep], boxes.size[keep]
    if extra is not None:
        pose, size = np.concatenate([pose, extra[0]]), np.concatenate([size, extra[1]])
    if len(pose) == 0:
        return True
    grown = np.full(3, edge + 2 * clearance)
    return not bool(box_overlaps(X_WorldBlock, grown, pose, size).any())


def gripper_envelope(
    X_WorldGripper: NDArray[np.float64], spec: GripperSpec
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """The box a gripper fills, fingers and the space between them included: from its
    fingertips (the tip frame's origin; z points out of the fingers) to the palm's back.
    Returns its pose and size."""
    finger, palm = spec.finger_size, spec.palm_size
    height = finger[2] + palm[2]
    X = X_WorldGripper.copy()
    X[:3, 3] -= X[:3, 2] * (height / 2)
    size = np.array([max(finger[0], palm[0]), palm[1], height])
    return X, size


def table_spots(
    table: Table, edge: float, margin: float, spacing: float, rng: np.random.Generator
) -> NDArray[np.float64]:
    """Candidate block centres (x, y) over ``table``, ``margin`` + half an edge inside its
    edges, about ``spacing`` apart, in a random order."""
    spots = table.grid(spacing, edge / 2 + margin)
    return spots[rng.permutation(len(spots))]


__all__ = [
    "DROP_GAP",
    "box_overlaps",
    "gripper_envelope",
    "space_is_free",
    "table_spots",
    "yaw_pose",
]
