"""Test-only: hand-made ControllerReports for the Spatial node's unit tests (no world)."""

from __future__ import annotations

import math

import numpy as np

from cogbaxter.baxter.layout import HOMES, TABLE_TOP_Z, TABLES
from cogbaxter.kinematics import baxter_chain
from cogbaxter.nodes.records import (
    CameraView,
    ControllerReport,
    Goal,
    GoalState,
    GoalStatus,
    Position,
    SeenBlock,
)
from cogbaxter.spatial import GripperState

EDGE = 0.05
INTRINSICS = (640.0, 400.0, 403.15, 403.94, 331.31, 205.82)
HOME_CAMERA = {
    arm: baxter_chain(arm, tip="hand_camera").fk(np.array(HOMES[arm].joints)) for arm in HOMES
}


def on_table(table: str, dx: float = 0.0, dy: float = 0.0, level: int = 0) -> Position:
    """A block centre ``level`` blocks up, offset (dx, dy) from the table's centre."""
    x, y, _ = TABLES[table].top_centre
    return (x + dx, y + dy, TABLE_TOP_Z + EDGE / 2 + level * EDGE)


def seen(name: str, p: Position, t: float, yaw: float = 0.0, known: bool = True) -> SeenBlock:
    return SeenBlock(name, known, p, yaw, t)


def report(
    arm: str,
    t: float,
    blocks: tuple[SeenBlock, ...] = (),
    *,
    camera: bool = True,
    X_camera: np.ndarray | None = None,
    fingertip: Position | None = None,
    gripper: GripperState = GripperState.OPEN,
    goal: Goal | None = None,
    state: GoalState = GoalState.RUNNING,
    reason: str = "",
) -> ControllerReport:
    """A report from ``arm`` at time ``t``; the camera at the arm's home pose by default."""
    X = HOME_CAMERA[arm] if X_camera is None else X_camera
    view = CameraView(arm, t, tuple(X.ravel().tolist()), INTRINSICS) if camera else None
    tip = HOMES[arm].p_BaseGripper if fingertip is None else fingertip
    return ControllerReport(
        arm=arm,
        time=t,
        blocks=tuple(sorted(blocks, key=lambda b: b.name)),
        camera=view,
        fingertip=tip,
        fingertip_yaw=math.pi,
        gripper=gripper,
        effort=(0.0, 0.0, 0.0),
        status=GoalStatus(goal, state, reason=reason),
    )


def holding(arm: str, t: float, fingertip: Position, goal: Goal | None) -> ControllerReport:
    """A report from ``arm`` holding a block with its fingertips at ``fingertip``, camera off."""
    return report(
        arm, t, camera=False, fingertip=fingertip, gripper=GripperState.HOLDING, goal=goal
    )
