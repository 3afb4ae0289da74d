"""The workspace layout: where the three tables stand around Baxter, and where each arm waits.

Everything is in Baxter's ``base`` frame (the torso frame: x forward, y left, z up), metres and
radians. The tables' tops are at ``z = -0.155`` (a 0.775 m table, with the base 0.93 m above
the floor, as in the Baxter simulator). They are placed so that, with top-down grasps of the
5 cm cubes of the blocks world, in stacks up to five high,

- each arm reaches every block position on its own table and on the shared table,
- and no block position on the other arm's table,

which ``tests/python/baxter/test_layout.py`` proves with the IK solver over a grid of each
table's surface. A block position is a block centre at least half a block edge inside the
table's edges; the heights are those of the centres of a stack's blocks. Top-down reach is
what limits Baxter here: pointing straight down, the fingertips reach about 0.8 m forward.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from types import MappingProxyType

import numpy as np
from numpy.typing import NDArray

from cogbaxter.baxter.names import OWN_TABLE, REACH, check_arm
from cogbaxter.baxter.names import TABLES as TABLE_NAMES
from cogbaxter.kinematics import IkSolver

FLOOR_Z = -0.93
"""Height of the floor in ``base`` (the base frame is 0.93 m above it)."""

TABLE_TOP_Z = -0.155
"""Height of every table top in ``base``."""

REACH_BLOCK_EDGE = 0.05
"""Edge of the cubes the reachability guarantee is made for, metres."""

REACH_STACK_HEIGHT = 5
"""Tallest stack (in blocks) whose every block the guarantee covers."""


@dataclass(frozen=True)
class Table:
    """A rectangular table standing on the floor, its edges along the base axes.

    Attributes:
        name: ``left_table``, ``right_table`` or ``shared_table``.
        top_centre: (x, y, z) of the centre of the top surface in ``base``.
        size: (x, y) extents of the top, metres.
    """

    name: str
    top_centre: tuple[float, float, float]
    size: tuple[float, float]

    @property
    def X_BaseTop(self) -> NDArray[np.float64]:
        """4x4 pose of the top surface's centre frame (z up, axes along the base's)."""
        pose = np.eye(4)
        pose[:3, 3] = self.top_centre
        return pose

    @property
    def height(self) -> float:
        """Height of the top above the floor, metres."""
        return self.top_centre[2] - FLOOR_Z

    @property
    def box_size(self) -> tuple[float, float, float]:
        """Full edges of the table as one box from the floor to the top."""
        return (self.size[0], self.size[1], self.height)

    @property
    def X_BaseBox(self) -> NDArray[np.float64]:
        """4x4 pose of that box's centre."""
        pose = self.X_BaseTop
        pose[2, 3] -= self.height / 2
        return pose

    def contains(self, x: float, y: float, margin: float = 0.0) -> bool:
        """True if (x, y) lies over the top, at least ``margin`` inside its edges."""
        cx, cy, _ = self.top_centre
        return abs(x - cx) <= self.size[0] / 2 - margin and abs(y - cy) <= self.size[1] / 2 - margin

    def grid(self, spacing: float, margin: float) -> NDArray[np.float64]:
        """(N, 2) points (x, y) over the top, ``margin`` inside the edges, about ``spacing``
        apart, including the corners of the inset rectangle.

        Raises:
            ValueError: if the spacing is not positive or the margin leaves no area.
        """
        if not spacing > 0:
            raise ValueError(f"spacing: must be positive, got {spacing}")
        half = [s / 2 - margin for s in self.size]
        if min(half) < 0:
            raise ValueError(f"margin {margin} leaves nothing of {self.name} ({self.size})")
        axes = [
            c + np.linspace(-h, h, max(2, math.ceil(2 * h / spacing) + 1))
            for c, h in zip(self.top_centre[:2], half, strict=True)
        ]
        xs, ys = np.meshgrid(*axes, indexing="ij")
        return np.column_stack([xs.ravel(), ys.ravel()])


@dataclass(frozen=True)
class ArmHome:
    """Where an arm waits: the gripper pointing straight down over its own table, high enough
    for the hand camera (0.142 m above the fingertips) to see the whole table top.

    Attributes:
        arm: ``left`` or ``right``.
        table: the table it waits over.
        p_BaseGripper: fingertip position in ``base``.
        yaw: the gripper's yaw (as in :meth:`cogbaxter.kinematics.IkSolver.top_down_pose`).
        joints: a configuration (s0, s1, e0, e1, w0, w1, w2) within the limits attaining that
            pose (within 1e-8).
    """

    arm: str
    table: str
    p_BaseGripper: tuple[float, float, float]
    yaw: float
    joints: tuple[float, ...]

    @property
    def X_BaseGripper(self) -> NDArray[np.float64]:
        """4x4 pose of the ``<arm>_gripper`` frame at home."""
        return IkSolver.top_down_pose(self.p_BaseGripper, self.yaw)


_LEFT, _RIGHT, _SHARED = TABLE_NAMES

LEFT_TABLE = Table(_LEFT, top_centre=(0.40, 0.725, TABLE_TOP_Z), size=(0.30, 0.35))
"""Beside Baxter's left shoulder: only the left arm reaches it."""

RIGHT_TABLE = Table(_RIGHT, top_centre=(0.40, -0.725, TABLE_TOP_Z), size=(0.30, 0.35))
"""The mirror image of the left table: only the right arm reaches it."""

SHARED_TABLE = Table(_SHARED, top_centre=(0.58, 0.0, TABLE_TOP_Z), size=(0.30, 0.40))
"""In front of Baxter, between the arms: both arms reach it."""

TABLES: MappingProxyType[str, Table] = MappingProxyType(
    {t.name: t for t in (LEFT_TABLE, RIGHT_TABLE, SHARED_TABLE)}
)
"""The three tables by name."""

HOME_HEIGHT = 0.30
"""Height of the fingertips above the table top at home, metres."""

HOMES: MappingProxyType[str, ArmHome] = MappingProxyType(
    {
        "left": ArmHome(
            arm="left",
            table=OWN_TABLE["left"],
            p_BaseGripper=(0.40, 0.725, TABLE_TOP_Z + HOME_HEIGHT),
            yaw=math.pi,
            joints=(
                0.356652585,
                -1.228714272,
                -0.261668193,
                1.743066152,
                0.099125359,
                1.069319626,
                0.847146625,
            ),
        ),
        "right": ArmHome(
            arm="right",
            table=OWN_TABLE["right"],
            p_BaseGripper=(0.40, -0.725, TABLE_TOP_Z + HOME_HEIGHT),
            yaw=math.pi,
            joints=(
                -0.356652585,
                -1.228714272,
                0.261668193,
                1.743066152,
                -0.099125359,
                1.069319626,
                -0.847146625,
            ),
        ),
    }
)
"""Each arm's home pose, over its own table (the arms mirror each other). At yaw pi the hand
camera's image has the robot's forward direction up and its right to the right, and the
table's longer side along the image's wider axis."""


def reachable_tables(arm: str) -> tuple[Table, Table]:
    """The tables ``arm`` reaches: its own, then the shared one.

    Raises:
        ValueError: for an unknown arm.
    """
    own, shared = REACH[check_arm(arm)]
    return TABLES[own], TABLES[shared]
