"""One simulated arm: its joint servo and its calibration error.

A :class:`SimulatedArm` keeps the encoder angles (what the robot's own model believes, and
what it reports), moves them towards the joint targets in a straight line in joint space with
a trapezoidal velocity profile (accelerating at the joints' acceleration limits up to the
URDF's velocity limits scaled by a speed ratio, braking to stop at the target, every joint
arriving together), and poses the arm's bodies at the true angles, encoder + offset: the
calibration error is ground truth.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from cogbaxter.kinematics import Chain, baxter_chain
from cogbaxter.spatial import ArmBodies, Scene


class SimulatedArm:
    """One arm: encoder angles, joint targets, velocity- and acceleration-limited motion and
    calibration error.

    Args:
        arm: ``left`` or ``right``.
        bodies: the arm's bodies in the scene (see :func:`cogbaxter.baxter.scene.build_scene`).
        start: initial encoder angles (rad).
        offsets: calibration error: true angle = encoder angle + offset (rad, per joint).
        speed_ratio: fraction of the URDF's velocity limits the servo uses, (0, 1].
        acceleration: each joint's acceleration limit (rad/s², positive; ``inf`` for the
            instant starts and stops of a pure velocity limit).
        step: the integration step of the motion (s); :meth:`advance` splits longer times.

    Raises:
        ValueError: for a start outside the joint limits, or a bad speed ratio,
            acceleration, step or offsets.
    """

    def __init__(
        self,
        arm: str,
        bodies: ArmBodies,
        start: NDArray[np.float64],
        offsets: NDArray[np.float64],
        speed_ratio: float = 1.0,
        *,
        acceleration: tuple[float, ...] | NDArray[np.float64] = (np.inf,) * 7,
        step: float = 1.0 / 240.0,
    ) -> None:
        self.arm = arm
        self.chain: Chain = baxter_chain(arm)
        self.camera_chain: Chain = baxter_chain(arm, "hand_camera")
        self.lower = self.chain.lower.copy()
        self.upper = self.chain.upper.copy()
        if not 0 < speed_ratio <= 1:
            raise ValueError(f"speed_ratio: must be in (0, 1], got {speed_ratio}")
        self.velocity = self.chain.velocity_limits * speed_ratio
        self.acceleration = np.array(acceleration, dtype=np.float64).reshape(7)
        if not np.all(self.acceleration > 0):  # also rejects NaN
            raise ValueError(f"{arm} arm: accelerations must be positive, got {acceleration}")
        if not (math.isfinite(step) and step > 0):
            raise ValueError(f"{arm} arm: step must be a positive time, got {step}")
        self.step = step
        # Braking aims at 90 % of the limit, so that the discrete steps never brake later
        # than the limit allows and overshoot.
        self._brake = 2.0 * 0.9 * self.acceleration
        self.speed = np.zeros(7)  # joint velocities (rad/s)
        self.encoder = np.array(start, dtype=np.float64).reshape(7)
        if np.any(self.encoder < self.lower) or np.any(self.encoder > self.upper):
            raise ValueError(f"{arm} arm: start {self.encoder} is outside the joint limits")
        self.offsets = np.array(offsets, dtype=np.float64).reshape(7)
        if not np.all(np.isfinite(self.offsets)):
            raise ValueError(f"{arm} arm: calibration offsets must be finite")
        self.target = self.encoder.copy()
        self.true = self.encoder + self.offsets
        self._delta = np.zeros(7)
        self.bodies = bodies
        self.gripper_closed = False

    def set_target(self, q: tuple[float, ...] | NDArray[np.float64]) -> None:
        """Moves towards ``q`` from now on (clamped to the joint limits)."""
        np.clip(q, self.lower, self.upper, out=self.target)

    def hold(self) -> None:
        """Stops as soon as the acceleration limits allow: the target becomes where braking
        from the current velocities ends (the encoder angles for an arm at rest)."""
        with np.errstate(invalid="ignore"):
            stopping = np.nan_to_num(self.speed * np.abs(self.speed) / self._brake)
        np.clip(self.encoder + stopping, self.lower, self.upper, out=self.target)

    def advance(self, dt: float) -> None:
        """Moves the encoder angles ``dt`` seconds towards the target, in steps of at most
        :attr:`step`."""
        n = max(1, math.ceil(dt / self.step - 1e-9))
        for _ in range(n):
            self._advance(dt / n)
        np.add(self.encoder, self.offsets, out=self.true)

    def _advance(self, h: float) -> None:
        # The wanted velocity points straight at the target, as fast as every joint's
        # velocity limit, and its distance to brake in, allow (all joints in proportion, so
        # they arrive together); the velocity turns towards it as fast as every joint's
        # acceleration limit allows, again in proportion, which keeps a move from rest on
        # the straight line in joint space.
        delta = np.subtract(self.target, self.encoder, out=self._delta)
        distance = np.abs(delta)
        if not np.any(distance) and not np.any(self.speed):
            return
        with np.errstate(divide="ignore", invalid="ignore"):
            cap = np.minimum(self.velocity, np.sqrt(self._brake * distance))
            ratio = np.where(distance > 0, cap / distance, np.inf)
        scale = min(float(ratio.min()), 1.0 / h)
        change = delta * scale - self.speed
        with np.errstate(divide="ignore", invalid="ignore"):
            room = np.where(change != 0, self.acceleration * h / np.abs(change), np.inf)
        self.speed += change * min(1.0, float(room.min()))
        move = self.speed * h
        # A joint that reaches its target in this step and can stop within a step stops on it.
        arrive = (np.abs(move) >= distance) & (np.abs(self.speed) <= 2.0 * self.acceleration * h)
        self.encoder += move
        self.encoder[arrive] = self.target[arrive]
        self.speed[arrive] = 0.0

    @property
    def moving(self) -> bool:
        """Whether the encoders have not reached the target yet, or are still moving."""
        return not np.array_equal(self.encoder, self.target) or bool(np.any(self.speed))

    def pose(self, scene: Scene, teleport: bool = False) -> None:
        """Sets the arm's bodies and gripper at the true angles, reached at the end of the
        scene's next step (or at once with ``teleport``)."""
        self.bodies.pose(scene, self.true, teleport=teleport)

    def X_BaseCamera(self) -> NDArray[np.float64]:
        """The hand camera's true pose (FK of the true angles to ``<arm>_hand_camera``)."""
        return self.camera_chain.fk(self.true)

    def X_BaseGripper(self) -> NDArray[np.float64]:
        """Where the arm's model puts the fingertips: FK of the encoder angles. It misses the
        true tip by the calibration error."""
        return self.chain.fk(self.encoder)


__all__ = ["SimulatedArm"]
