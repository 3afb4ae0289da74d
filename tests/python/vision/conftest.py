"""Fixtures for the vision tests: Baxter's hand camera and small table-top scenes."""

from __future__ import annotations

import math

import numpy as np
import pytest

from cogbaxter import vision

TABLE_TOP = -0.155  # Baxter's table height in the base frame
BLOCK = 0.05


@pytest.fixture(scope="session")
def camera() -> vision.CameraModel:
    return vision.CameraModel.baxter_hand(640, 400)


@pytest.fixture(scope="session")
def renderer(camera: vision.CameraModel) -> vision.Renderer:
    return vision.Renderer(camera)


@pytest.fixture(scope="session")
def detector(camera: vision.CameraModel) -> vision.Detector:
    return vision.Detector(camera)


def table_scene() -> vision.SceneBuilder:
    """A builder holding the shared table, its top at TABLE_TOP."""
    builder = vision.SceneBuilder()
    builder.add_table(vision.pose_xyz_yaw((0.75, 0.0, TABLE_TOP - 0.035)), (0.8, 1.2, 0.07))
    return builder


def on_table(x: float, y: float, level: int = 0, yaw: float = 0.0) -> np.ndarray:
    """The pose of a block resting on the table (level 0) or on `level` blocks."""
    return vision.pose_xyz_yaw((x, y, TABLE_TOP + BLOCK / 2 + level * BLOCK), yaw)


def down_camera(x: float = 0.75, y: float = 0.0, height: float = 0.35) -> np.ndarray:
    """X_WorldCamera of a hand camera `height` above the table, looking straight down."""
    return vision.look_at((x, y, TABLE_TOP + height), (x + 1e-6, y, TABLE_TOP), up=(1.0, 0.0, 0.0))


def in_camera(X_WorldCamera: np.ndarray, X_WorldBox: np.ndarray) -> np.ndarray:
    """A box centre in the camera frame."""
    return (np.linalg.inv(X_WorldCamera) @ X_WorldBox)[:3, 3]


def degrees(angle: float) -> float:
    return math.degrees(angle)
