"""The Bullet scene of Baxter's workspace and body, built one way for every user.

:func:`build_scene` makes a :class:`~cogbaxter.spatial.Scene` with the floor, the tables, the
robot's bodies from its URDF and both spring-mounted grippers, the arms posed at the joint
angles given. The simulated world builds its physics from it (posing the arms at their *true*
angles, then adding the blocks where they really are); a node's mind's eye builds the same
scene from what it knows (the workspace and the measured joints) and adds the blocks it
believes in. Nothing here is ground truth.

:func:`snapshot_boxes` hands a scene's snapshot to the renderer without copying it.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from cogbaxter import vision
from cogbaxter.baxter.layout import FLOOR_Z, Table
from cogbaxter.baxter.names import ARMS
from cogbaxter.baxter.placement import yaw_pose
from cogbaxter.baxter.robot import WORLD_GRIPPER, add_robot_bodies, baxter_geometry
from cogbaxter.kinematics import baxter_chain
from cogbaxter.spatial import ArmBodies, BoxScene, GripperSpec, LinkBody, Scene, SceneConfig

FLOOR = "floor"
"""The floor's id in the scene: always its first body (see :func:`snapshot_boxes`)."""

FLOOR_SIZE = (6.0, 6.0, 0.1)
FLOOR_COLOR = (96, 98, 104)
_PARKED = yaw_pose(0.0, 0.0, -3.0)  # where arm bodies wait until their arm is first posed


@dataclass(frozen=True)
class BaxterScene:
    """A scene holding Baxter's workspace and body.

    Attributes:
        scene: the Bullet scene.
        arms: each arm's bodies (its links and gripper), to pose with
            ``arms[arm].pose(scene, q)`` at the arm's joint angles ``q``.
    """

    scene: Scene
    arms: Mapping[str, ArmBodies]


def add_workspace(scene: Scene, tables: Iterable[Table]) -> None:
    """Adds the floor (first, so that it is the snapshot's first row) and the tables, each one
    box from the floor to its top: the static part of every scene of Baxter's workspace."""
    X_Floor = yaw_pose(0.0, 0.0, FLOOR_Z - FLOOR_SIZE[2] / 2)
    scene.add_table(FLOOR, X_Floor, size=list(FLOOR_SIZE), color=FLOOR_COLOR)
    for table in tables:
        scene.add_table(table.name, table.X_BaseBox, size=list(table.box_size))


def build_scene(
    tables: Iterable[Table],
    joints: Mapping[str, ArrayLike],
    config: SceneConfig | None = None,
    gripper: GripperSpec = WORLD_GRIPPER,
) -> BaxterScene:
    """Builds the floor, the tables, the robot's bodies and its grippers, in that order.

    Args:
        tables: the tables, each one box from the floor to its top.
        joints: each arm's 7 joint angles (rad), where its bodies and gripper are put.
        config: the scene's rates and solver (default: the scene's defaults).
        gripper: both grippers' specification.

    Raises:
        ValueError: if ``joints`` does not name exactly both arms.
    """
    if set(joints) != set(ARMS):
        raise ValueError(f"joints: expected the arms {ARMS}, got {tuple(joints)}")
    scene = Scene(config if config is not None else SceneConfig())
    add_workspace(scene, tables)
    geometry = baxter_geometry()
    add_robot_bodies(scene, geometry, _PARKED)
    arms: dict[str, ArmBodies] = {}
    for arm in ARMS:
        chain = baxter_chain(arm)
        q = np.array(joints[arm], dtype=np.float64).reshape(7)
        bodies = ArmBodies(
            chain, [LinkBody(b.id, b.link, b.X_LinkBody) for b in geometry.arms[arm]], gripper=arm
        )
        scene.add_gripper(arm, chain.fk(q), gripper)
        bodies.pose(scene, q, teleport=True)
        arms[arm] = bodies
    return BaxterScene(scene, arms)


def snapshot_boxes(snapshot: BoxScene, first_row: int = 0) -> vision.BoxScene:
    """The renderer's view of a scene's snapshot from row ``first_row`` on.

    The renderer reads the snapshot's arrays in place: slicing off the leading rows (the
    floor, with ``first_row=1``) copies nothing either.
    """
    return vision.BoxScene(
        snapshot.pose[first_row:],
        snapshot.size[first_row:],
        snapshot.color[first_row:],
        snapshot.glyphs[first_row:],
        snapshot.kind[first_row:],
    )


__all__ = [
    "FLOOR",
    "FLOOR_COLOR",
    "FLOOR_SIZE",
    "BaxterScene",
    "add_workspace",
    "build_scene",
    "snapshot_boxes",
]
