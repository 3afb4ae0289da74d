"""The camera model and camera placement.

:class:`CameraModel` is the compiled model itself (its methods are documented on the class):
a pinhole camera with plumb-bob distortion in the OpenCV optical frame (z along the optical
axis, x to the right of the image, y down), pixel centres at integer coordinates.
``CameraModel.baxter_hand(width, height)`` gives Baxter's hand camera in each of its modes.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from cogbaxter._core import vision as _vision

CameraModel = _vision.CameraModel


def look_at(
    eye: ArrayLike, target: ArrayLike, up: ArrayLike = (0.0, 0.0, 1.0)
) -> NDArray[np.float64]:
    """The pose X_WorldCamera of a camera at ``eye`` whose optical axis points at ``target``.

    The image's "up" (the camera's -y) leans towards the world direction ``up``.

    Args:
        eye: camera position in the world, metres.
        target: a point the camera looks at.
        up: world direction that should appear upwards in the image.

    Returns:
        A 4x4 float64 rigid transform in the OpenCV optical convention.

    Raises:
        ValueError: if eye and target coincide or ``up`` is parallel to the line of sight.
    """
    p_eye = np.asarray(eye, dtype=np.float64).reshape(3)
    z = np.asarray(target, dtype=np.float64).reshape(3) - p_eye
    if np.linalg.norm(z) < 1e-12:
        raise ValueError("look_at: eye and target coincide")
    z /= np.linalg.norm(z)
    x = np.cross(z, np.asarray(up, dtype=np.float64).reshape(3))
    if np.linalg.norm(x) < 1e-9:
        raise ValueError("look_at: up is parallel to the line of sight")
    x /= np.linalg.norm(x)
    y = np.cross(z, x)
    pose = np.eye(4)
    pose[:3, 0], pose[:3, 1], pose[:3, 2], pose[:3, 3] = x, y, z, p_eye
    return pose
