"""The mind's eye scene before any block is believed: what the robot knows of its workspace.

The Spatial node's Bullet scene holds the floor and the layout's three tables (the robot knows
its layout), and per arm three non-solid boxes, its two fingers and the block it holds,
posed each cycle from the fingertip pose the controller reports: they push nothing, but they
hide from the cameras what the real fingers and held block hide (the fingers hang in front
of the hand camera), so that a block behind them is not expected to be seen. Nothing here
comes from the simulated world's ground truth.

The floor and tables are added by the same function as the simulated world's
(:func:`cogbaxter.baxter.scene.add_workspace`). The robot's body is not: the simulated world's
scene holds every link and spring-mounted, dynamic grippers posed from the true joints, while
the mind's eye needs only what hides blocks from the cameras, posed from the reported
fingertip, and must never push a believed block.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from cogbaxter.baxter.layout import FLOOR_Z, TABLES, Table
from cogbaxter.baxter.placement import yaw_pose
from cogbaxter.baxter.robot import WORLD_GRIPPER
from cogbaxter.baxter.scene import FLOOR, add_workspace
from cogbaxter.spatial import BodyKind, GripperState, Scene, SceneConfig

PARKED_Z = FLOOR_Z - 1.0
"""Height (m) at which an unused hand part waits, out of every view."""


def hand_parts(arm: str) -> tuple[str, str, str]:
    """The ids of the three boxes standing for ``arm``'s hand in the mind's eye: its two
    fingers and the block it holds."""
    return (f"{arm}_view_l_finger", f"{arm}_view_r_finger", f"{arm}_view_held")


def hand_poses(
    X_BaseGripper: NDArray[np.float64], gap: float, held: float | None
) -> NDArray[np.float64]:
    """The (3, 4, 4) poses of an arm's hand parts for a fingertip pose: the fingers ``gap``
    apart (inner faces), hanging up from the fingertips along the tip frame's z (which points
    out of the fingers), and a held block of edge ``held`` between them (parked when None)."""
    finger = WORLD_GRIPPER.finger_size
    X = np.array(X_BaseGripper, dtype=np.float64)
    poses = np.repeat(X[None], 3, axis=0)
    for k, side in enumerate((1.0, -1.0)):
        poses[k, :3, 3] += X[:3, 1] * side * (gap + finger[1]) / 2 - X[:3, 2] * finger[2] / 2
    if held is None:
        poses[2] = np.eye(4)
        poses[2, 2, 3] = PARKED_Z
    else:
        poses[2, :3, 3] -= X[:3, 2] * (held / 2)
    return poses


def finger_gap(state: GripperState, edge: float) -> float:
    """The gap between the fingers' inner faces (m) for a reported gripper state."""
    if state == GripperState.HOLDING:
        return edge
    if state == GripperState.CLOSED_EMPTY:
        return WORLD_GRIPPER.closed_gap
    return WORLD_GRIPPER.gap(WORLD_GRIPPER.max_travel)


def build_mind_scene(
    tables: dict[str, Table] | None = None,
    arms: tuple[str, ...] = ("left", "right"),
    config: SceneConfig | None = None,
    block_edge: float = 0.05,
) -> Scene:
    """A new mind's-eye scene: floor, tables, and each arm's hand boxes parked below the floor.

    Args:
        tables: the tables by name (default: the layout's three).
        arms: the arms whose hands are modelled.
        config: the physics settings (default: the scene's defaults, 240 Hz).
        block_edge: the cubes' edge (the held block's box).
    """
    scene = Scene(config if config is not None else SceneConfig())
    add_workspace(scene, (tables if tables is not None else dict(TABLES)).values())
    finger = WORLD_GRIPPER.finger_size
    for k, arm in enumerate(arms):
        for j, (part, size) in enumerate(
            zip(hand_parts(arm), (finger, finger, (block_edge,) * 3), strict=True)
        ):
            scene.add_robot_body(
                part,
                yaw_pose(0.3 * j, float(k), PARKED_Z),
                size=[float(v) for v in size],
                kind=BodyKind.ROBOT,
                solid=False,
            )
    return scene


__all__ = ["FLOOR", "PARKED_Z", "build_mind_scene", "finger_gap", "hand_parts", "hand_poses"]
