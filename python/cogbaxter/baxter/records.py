"""What crosses the edge between the simulated world (N₀) and an arm's controller.

Upwards (sensing, φ), per arm and cycle: an :class:`ArmReading` (the 7 measured joint
positions, the gripper state and the effort) and the newest delivered :class:`CameraFrame`
(the hand camera's image with its capture time). Downwards (task parameters, ψ): the
actuator settings :class:`JointTargets` and :class:`GripperCommand`.

Every record is an immutable, hashable value, so that sets of them are observations and task
parameters in the formalism's sense. A :class:`CameraFrame` carries an image array: it
compares by identity (``eq=False``) and its image is read-only.

Nothing here is ground truth: a reading is what Baxter's own sensors would report (joint
encoders with their calibration error and noise, the fingers' state, a force estimate), never
where the blocks or the arm really are.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from cogbaxter.baxter.names import JOINTS, check_arm
from cogbaxter.spatial import GripperState
from cogbaxter.vision import CameraModel


@dataclass(frozen=True)
class JointTargets:
    """Joint position targets for one arm: the arm moves towards them at its velocity limits.

    Targets outside the joint limits are clamped to them, as Baxter's joint controller does.

    Attributes:
        arm: ``left`` or ``right``.
        positions: 7 angles (rad) in the order of :data:`JOINTS`.

    Raises:
        ValueError: for an unknown arm, or positions that are not 7 finite numbers.
    """

    arm: str
    positions: tuple[float, ...]

    def __post_init__(self) -> None:
        check_arm(self.arm)
        try:
            positions = tuple(float(p) for p in self.positions)
        except (TypeError, ValueError):
            raise ValueError(
                f"JointTargets({self.arm}): positions must be 7 numbers, got {self.positions!r}"
            ) from None
        if len(positions) != len(JOINTS) or not all(math.isfinite(p) for p in positions):
            raise ValueError(
                f"JointTargets({self.arm}): positions must be 7 finite numbers, got {positions}"
            )
        object.__setattr__(self, "positions", positions)

    @classmethod
    def of(cls, arm: str, q: Iterable[float] | NDArray[np.float64]) -> JointTargets:
        """The targets ``q`` (any sequence or array of 7 numbers) for ``arm``."""
        return cls(arm, tuple(float(v) for v in np.asarray(q, dtype=np.float64).reshape(-1)))


@dataclass(frozen=True)
class GripperCommand:
    """Open or close one arm's gripper. The fingers keep the last command given.

    Attributes:
        arm: ``left`` or ``right``.
        close: True to close (the fingers stop on what they grip), False to open.

    Raises:
        ValueError: for an unknown arm.
    """

    arm: str
    close: bool

    def __post_init__(self) -> None:
        check_arm(self.arm)
        object.__setattr__(self, "close", bool(self.close))


ActuatorSetting = JointTargets | GripperCommand
"""A task parameter of the world node: one actuator setting of one arm."""


@dataclass(frozen=True)
class ArmReading:
    """One arm's proprioception at the end of a cycle.

    Attributes:
        arm: ``left`` or ``right``.
        time: simulated time of the reading (s).
        joints: the 7 measured joint positions (rad, :data:`JOINTS` order): the encoders,
            which differ from the true angles by the arm's calibration error, plus noise.
        gripper: what the fingers report: ``OPEN``, ``MOVING``, ``CLOSED_EMPTY`` or
            ``HOLDING`` (which block is held is not sensed).
        effort: the net contact force on the hand and what it holds (N, ``base`` frame),
            averaged over the cycle, with noise: near zero in free air.
    """

    arm: str
    time: float
    joints: tuple[float, ...]
    gripper: GripperState
    effort: tuple[float, float, float]

    @property
    def q(self) -> NDArray[np.float64]:
        """The measured joints as a new float64 array."""
        return np.array(self.joints, dtype=np.float64)


@dataclass(frozen=True, eq=False)
class CameraFrame:
    """A hand camera frame, as delivered (possibly some time after its capture).

    Compares by identity; two deliveries of the same frame are the same object, and
    ``sequence`` tells frames of one camera apart.

    Attributes:
        arm: whose hand camera took it.
        sequence: the camera's frame counter (0 for its first frame).
        capture_time: simulated time at which the image was exposed (s).
        image: (h, w) grey or (h, w, 3) RGB uint8, read-only.
        camera: the camera model (mode, intrinsics, distortion) the frame was taken with.
    """

    arm: str
    sequence: int
    capture_time: float
    image: NDArray[np.uint8] = field(repr=False)
    camera: CameraModel = field(repr=False)


__all__ = [
    "ActuatorSetting",
    "ArmReading",
    "CameraFrame",
    "GripperCommand",
    "JointTargets",
]
