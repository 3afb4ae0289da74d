"""Box scenes: what the renderer draws and the spatial module's snapshot produces.

A scene is five C-contiguous arrays with one row per box (the contract in the project's
architecture notes). :class:`BoxScene` holds them without copying: a snapshot's arrays can be
wrapped every frame for the cost of a Python object. The renderer checks them and draws from a
copy it takes of them (a few hundred bytes a box), so that a thread changing them meanwhile
cannot make it read unchecked values.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from enum import IntEnum

import numpy as np
from numpy.typing import ArrayLike, NDArray

from cogbaxter._core import vision as _vision


class BoxKind(IntEnum):
    """How the renderer draws a box."""

    BLOCK = 0  #: lettered block: faces in its colour, each with a printed label
    TABLE = 1  #: table: wood grain tinted by its colour
    ROBOT = 2  #: arm link or gripper part: flat colour
    HAND = 3  #: the human's hand, an occluder: flat colour


class Face(IntEnum):
    """The faces of a box, in the order of the ``glyphs`` array's columns.

    A glyph on a side face (±x, ±y) stands upright along the box's +z; on the top face (+z)
    it reads along +x with its top towards +y; on the bottom face (-z) it reads along -x.
    """

    PLUS_X = 0
    MINUS_X = 1
    PLUS_Y = 2
    MINUS_Y = 3
    PLUS_Z = 4
    MINUS_Z = 5


@dataclass(frozen=True)
class BoxScene:
    """The box-scene arrays (N boxes), held without copying.

    Attributes:
        pose: (N, 4, 4) float64, X_WorldBox of each box's centre frame.
        size: (N, 3) float64, full edge lengths along the box's x, y, z, metres.
        color: (N, 3) uint8, RGB of the box.
        glyphs: (N, 6) int32, code point printed on each face (0 = none), see :class:`Face`.
        kind: (N,) int32, a :class:`BoxKind` per box.
    """

    pose: NDArray[np.float64]
    size: NDArray[np.float64]
    color: NDArray[np.uint8]
    glyphs: NDArray[np.int32]
    kind: NDArray[np.int32]

    def __len__(self) -> int:
        return int(self.kind.shape[0])

    def validate(self) -> None:
        """Checks dtypes, shapes, contiguity and every row (rigid poses, positive sizes, kinds).

        Raises:
            TypeError: an array has the wrong dtype.
            ValueError: naming the array, row and field that is wrong.
        """
        _vision.validate_scene(self.pose, self.size, self.color, self.glyphs, self.kind)

    @staticmethod
    def empty() -> BoxScene:
        """A scene with no boxes."""
        return BoxScene(
            np.zeros((0, 4, 4)),
            np.zeros((0, 3)),
            np.zeros((0, 3), np.uint8),
            np.zeros((0, 6), np.int32),
            np.zeros(0, np.int32),
        )

    @staticmethod
    def concatenate(scenes: Sequence[BoxScene]) -> BoxScene:
        """The boxes of several scenes in one (copies)."""
        if not scenes:
            return BoxScene.empty()
        return BoxScene(
            np.concatenate([s.pose for s in scenes]),
            np.concatenate([s.size for s in scenes]),
            np.concatenate([s.color for s in scenes]),
            np.concatenate([s.glyphs for s in scenes]),
            np.concatenate([s.kind for s in scenes]),
        )

    def face_of(self, face_id: int) -> tuple[int, Face]:
        """The (box index, face) of a renderer face id (``box * 6 + face``)."""
        return face_id // 6, Face(face_id % 6)


def pose_xyz_yaw(position: ArrayLike, yaw: float = 0.0) -> NDArray[np.float64]:
    """A 4x4 pose at ``position`` turned by ``yaw`` radians about the world z axis."""
    pose = np.eye(4)
    c, s = math.cos(yaw), math.sin(yaw)
    pose[:2, :2] = [[c, -s], [s, c]]
    pose[:3, 3] = np.asarray(position, dtype=np.float64).reshape(3)
    return pose


class SceneBuilder:
    """Collects boxes one at a time and builds a :class:`BoxScene` (tests, demos, benchmarks).

    Example:
        >>> builder = SceneBuilder()
        >>> table = builder.add_table(pose_xyz_yaw((0.7, 0.0, -0.19)), (0.6, 1.0, 0.07))
        >>> block = builder.add_block("A", pose_xyz_yaw((0.7, 0.0, -0.13), 0.3))
        >>> len(builder.build())
        2
    """

    def __init__(self) -> None:
        self._pose: list[NDArray[np.float64]] = []
        self._size: list[tuple[float, float, float]] = []
        self._color: list[tuple[int, int, int]] = []
        self._glyphs: list[tuple[int, ...]] = []
        self._kind: list[int] = []

    def add_box(
        self,
        X_WorldBox: ArrayLike,
        size: Sequence[float],
        color: Sequence[int],
        kind: BoxKind,
        glyphs: Sequence[int] = (0, 0, 0, 0, 0, 0),
    ) -> int:
        """Adds a box and returns its index.

        Raises:
            ValueError: if the pose is not 4x4, size not 3 values or glyphs not 6.
        """
        pose = np.asarray(X_WorldBox, dtype=np.float64)
        if pose.shape != (4, 4):
            raise ValueError(f"X_WorldBox: expected shape (4, 4), got {pose.shape}")
        if len(size) != 3 or len(color) != 3 or len(glyphs) != 6:
            raise ValueError("add_box: size and color take 3 values, glyphs 6")
        self._pose.append(pose)
        self._size.append((float(size[0]), float(size[1]), float(size[2])))
        self._color.append((int(color[0]), int(color[1]), int(color[2])))
        self._glyphs.append(tuple(int(g) for g in glyphs))
        self._kind.append(int(kind))
        return len(self._kind) - 1

    def add_block(
        self,
        symbol: str,
        X_WorldBox: ArrayLike,
        edge: float = 0.05,
        color: Sequence[int] = (200, 70, 55),
    ) -> int:
        """Adds a cubic block with ``symbol`` printed on all six faces; returns its index.

        Raises:
            ValueError: if ``symbol`` is not one character.
        """
        if len(symbol) != 1:
            raise ValueError(f"add_block: symbol must be one character, got {symbol!r}")
        return self.add_box(
            X_WorldBox, (edge, edge, edge), color, BoxKind.BLOCK, (ord(symbol),) * 6
        )

    def add_table(
        self,
        X_WorldBox: ArrayLike,
        size: Sequence[float],
        color: Sequence[int] = (186, 140, 96),
    ) -> int:
        """Adds a table top (a wood-textured box); returns its index."""
        return self.add_box(X_WorldBox, size, color, BoxKind.TABLE)

    def build(self) -> BoxScene:
        """The scene of every box added so far (new arrays)."""
        n = len(self._kind)
        return BoxScene(
            np.array(self._pose, dtype=np.float64).reshape(n, 4, 4),
            np.array(self._size, dtype=np.float64).reshape(n, 3),
            np.array(self._color, dtype=np.uint8).reshape(n, 3),
            np.array(self._glyphs, dtype=np.int32).reshape(n, 6),
            np.array(self._kind, dtype=np.int32).reshape(n),
        )
