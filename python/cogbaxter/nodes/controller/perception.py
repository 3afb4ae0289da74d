"""What a controller makes of one camera frame: the blocks in it, placed in ``base``.

The camera's pose is forward kinematics of the joints measured *when the frame was exposed*:
frames arrive some time after their capture, and the arm may have moved since, so the
controller keeps a short history of readings and interpolates between the two around the
capture time (:func:`joints_at`). The detector gives each block's centre and face in the
camera frame; the world's up direction in the camera frame settles the tilt of oblique faces.

A frame is *disturbed* when, from (nearly) the same camera pose, a large part of the image has
changed since the last undisturbed frame: something passed close in front of the camera (a
hand), or the view was blurred. A block taken away changes a small patch, a hand most of the
picture. The comparison uses a coarse grid of pixels (:data:`GRID`), costing microseconds.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from cogbaxter.baxter.records import ArmReading, CameraFrame
from cogbaxter.kinematics import baxter_chain
from cogbaxter.nodes.controller.persistence import Sighting
from cogbaxter.nodes.records import fold_yaw
from cogbaxter.vision import CameraModel, Detector

GRID = 32
"""Columns of the pixel grid compared between frames (rows in proportion)."""

CHANGED_LEVELS = 30
"""A grid pixel has changed when it differs by more than this many grey levels (the sensor
noise is under 2)."""

DISTURBED_FRACTION = 0.10
"""A frame is disturbed when more than this fraction of the grid changed. One 5 cm block seen
from home covers about 1 % of the image, from the servoing height about 5 %."""

SAME_POSE_DISTANCE = 0.003
"""Camera positions (m) closer than this count as the same pose for the comparison."""

SAME_POSE_ANGLE = 0.005
"""Camera orientations (rad) closer than this count as the same pose."""

HISTORY = 12
"""Readings kept for placing frames in time (0.6 s at 20 Hz, well beyond the latency)."""

UP = np.array([0.0, 0.0, 1.0])


@dataclass(frozen=True, eq=False)
class FrameView:
    """One processed frame.

    Attributes:
        sequence: the frame's number.
        capture_time: when it was exposed (s).
        q: the joints measured at that time (interpolated).
        X_BaseCamera: the camera pose from FK of ``q``.
        X_BaseTip: the fingertip pose from FK of ``q``.
        sightings: the blocks identified in it.
        grid: its coarse pixel grid (see :data:`GRID`).
        disturbed: whether it is disturbed.
    """

    sequence: int
    capture_time: float
    q: tuple[float, ...]
    X_BaseCamera: NDArray[np.float64]
    X_BaseTip: NDArray[np.float64]
    sightings: tuple[Sighting, ...]
    grid: NDArray[np.uint8]
    disturbed: bool


def joints_at(history: Sequence[ArmReading], time: float) -> tuple[float, ...]:
    """The joints at ``time``, linearly interpolated between the readings around it (the
    oldest or newest reading outside the history's span).

    Raises:
        ValueError: if the history is empty.
    """
    if not history:
        raise ValueError("joints_at: no readings")
    if time <= history[0].time:
        return history[0].joints
    for before, after in itertools.pairwise(history):
        if after.time >= time:
            span = after.time - before.time
            w = 0.0 if span <= 0 else (time - before.time) / span
            return tuple(a + w * (b - a) for a, b in zip(before.joints, after.joints, strict=True))
    return history[-1].joints


def block_yaw(R_BaseFace: NDArray[np.float64]) -> float:
    """The yaw of a block resting flat, from any of its faces: the direction of the face's
    most level edge axis, folded to a quarter turn."""
    return _level_yaw(R_BaseFace[:, :2].tolist())


def _level_yaw(axes: list[list[float]]) -> float:
    """:func:`block_yaw` of a face's x and y axes in ``base`` (rows of a 3x2 list)."""
    (xx, yx), (xy, yy), (xz, yz) = axes
    if abs(xz) <= abs(yz):
        return fold_yaw(math.atan2(xy, xx))
    return fold_yaw(math.atan2(yy, yx))


def _grid(image: NDArray[np.uint8]) -> NDArray[np.uint8]:
    step = max(1, image.shape[1] // GRID)
    g = image[step // 2 :: step, step // 2 :: step]
    return g[..., 1] if g.ndim == 3 else g


def _same_pose(a: NDArray[np.float64], b: NDArray[np.float64]) -> bool:
    if math.dist(a[:3, 3].tolist(), b[:3, 3].tolist()) > SAME_POSE_DISTANCE:
        return False
    c = (float(np.vdot(a[:3, :3], b[:3, :3])) - 1) / 2  # the trace of a^T b
    return math.acos(min(1.0, max(-1.0, c))) <= SAME_POSE_ANGLE


class Perception:
    """A controller's eyes: its detector and the kinematics that place what it sees.

    Not thread-safe (the detector keeps working buffers).

    Args:
        arm: ``left`` or ``right``.
        camera: the arm's hand camera model.
        alphabet: the letters the detector identifies.
    """

    def __init__(self, arm: str, camera: CameraModel, alphabet: str) -> None:
        self.arm = arm
        self.detector = Detector(camera, alphabet)
        self.camera_chain = baxter_chain(arm, "hand_camera")
        self.tip_chain = baxter_chain(arm)

    def view(
        self,
        frame: CameraFrame,
        history: Sequence[ArmReading],
        reference: FrameView | None,
    ) -> FrameView:
        """Processes ``frame``: detection, placement in ``base``, disturbance.

        Args:
            frame: the frame.
            history: recent readings, oldest first.
            reference: the last undisturbed frame, to judge disturbance against.
        """
        q = joints_at(history, frame.capture_time)
        qa = np.array(q)
        X_BaseCamera = self.camera_chain.fk(qa)
        X_BaseTip = self.tip_chain.fk(qa)
        R = X_BaseCamera[:3, :3]
        detections = self.detector.detect(frame.image, R.T @ UP)
        sightings: tuple[Sighting, ...] = ()
        if detections:
            # All of a frame's blocks in two matrix products.
            p_Camera = np.array([d.p_CameraBlock for d in detections])
            p_Base = (p_Camera @ R.T + X_BaseCamera[:3, 3]).tolist()
            R_Face = R @ np.array([d.X_CameraFace[:3, :2] for d in detections])
            sightings = tuple(
                Sighting(d.letter, tuple(p), _level_yaw(axes), tuple(c))  # type: ignore[arg-type]
                for d, p, axes, c in zip(
                    detections, p_Base, R_Face.tolist(), p_Camera.tolist(), strict=True
                )
            )
        grid = _grid(frame.image).copy()
        disturbed = False
        if reference is not None and _same_pose(reference.X_BaseCamera, X_BaseCamera):
            changed = np.abs(grid.astype(np.int16) - reference.grid) > CHANGED_LEVELS
            disturbed = float(changed.mean()) > DISTURBED_FRACTION
        return FrameView(
            frame.sequence,
            frame.capture_time,
            q,
            X_BaseCamera,
            X_BaseTip,
            sightings,
            grid,
            disturbed,
        )


__all__ = [
    "CHANGED_LEVELS",
    "DISTURBED_FRACTION",
    "GRID",
    "HISTORY",
    "FrameView",
    "Perception",
    "block_yaw",
    "joints_at",
]
