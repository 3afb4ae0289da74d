"""One simulated arm: its joint servo and its calibration error.

A :class:`SimulatedArm` keeps the encoder angles (what the robot's own model believes, and
what it reports), moves them towards the joint targets in a straight line in joint space at
the URDF's velocity limits (scaled by a speed ratio, every joint arriving together), and poses
the arm's bodies at the true angles, encoder + offset: the calibration error is ground truth.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from cogbaxter.kinematics import Chain, baxter_chain
from cogbaxter.spatial import ArmBodies, Scene


class SimulatedArm:
    """One arm: encoder angles, joint targets, velocity-limited motion and calibration error.

    Args:
        arm: ``left`` or ``right``.
        bodies: the arm's bodies in the scene (see :func:`cogbaxter.baxter.scene.build_scene`).
        start: initial encoder angles (rad).
        offsets: calibration error: true angle = encoder angle + offset (rad, per joint).
        speed_ratio: fraction of the URDF's velocity limits the servo uses, (0, 1].

    Raises:
        ValueError: for a start outside the joint limits, or a bad speed ratio or offsets.
    """

    def __init__(
        self,
        arm: str,
        bodies: ArmBodies,
        start: NDArray[np.float64],
        offsets: NDArray[np.float64],
        speed_ratio: float = 1.0,
    ) -> None:
        self.arm = arm
        self.chain: Chain = baxter_chain(arm)
        self.camera_chain: Chain = baxter_chain(arm, "hand_camera")
        self.lower = self.chain.lower.copy()
        self.upper = self.chain.upper.copy()
        if not 0 < speed_ratio <= 1:
            raise ValueError(f"speed_ratio: must be in (0, 1], got {speed_ratio}")
        self.velocity = self.chain.velocity_limits * speed_ratio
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
        """Stops where the arm is: the target becomes the current encoder angles."""
        self.target[:] = self.encoder

    def advance(self, dt: float) -> None:
        """Moves the encoder angles ``dt`` seconds towards the target: a straight line in
        joint space, as fast as the slowest joint allows (every joint arrives together)."""
        delta = np.subtract(self.target, self.encoder, out=self._delta)
        # The fraction of the remaining way each joint can cover in dt at its limit.
        need = float(np.max(np.abs(delta) / self.velocity))
        if need <= dt:
            self.encoder[:] = self.target
        else:
            delta *= dt / need
            self.encoder += delta
        np.add(self.encoder, self.offsets, out=self.true)

    @property
    def moving(self) -> bool:
        """Whether the encoders have not reached the target yet."""
        return not np.array_equal(self.encoder, self.target)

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
