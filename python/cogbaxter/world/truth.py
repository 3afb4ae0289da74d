"""Ground truth of a simulated world, for tests, benchmarks, traces and video.

Nothing in the hierarchy may read this: nodes reach the world only through its sensing and
task parameter functions (:mod:`cogbaxter.world.node`). Here is what those hide: where the
blocks really are and what rests on what, the arms' true joint angles and calibration
offsets, where the fingertips and cameras really are, what each camera was shown, and the
human's event log.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from cogbaxter.baxter.scene import snapshot_boxes
from cogbaxter.spatial import CameraIntrinsics, GripperReading, Scene, Visibility
from cogbaxter.vision import CameraModel, Lighting, Renderer

if TYPE_CHECKING:
    from cogbaxter.world.cameras import Capture
    from cogbaxter.world.human import LogEntry
    from cogbaxter.world.simulation import BaxterWorld


class GroundTruth:
    """Read access to the true state of ``world`` (the world's :attr:`truth`)."""

    def __init__(self, world: BaxterWorld) -> None:
        self._world = world

    @property
    def scene(self) -> Scene:
        """The physics scene itself (its queries: ray casts, contacts, snapshots)."""
        return self._world.scene

    @property
    def time(self) -> float:
        """Simulated seconds."""
        return self._world.time

    # -- blocks -----------------------------------------------------------------------------

    def blocks(self) -> list[str]:
        """The letters of the blocks in the scene, in the order they were added."""
        return self._world.scene.block_ids()

    def block_pose(self, letter: str) -> NDArray[np.float64]:
        """X_BaseBlock of a block's centre."""
        return self._world.scene.pose(letter)

    def block_positions(self) -> dict[str, NDArray[np.float64]]:
        """Every block's centre in ``base``."""
        scene = self._world.scene
        return {b: scene.pose(b)[:3, 3] for b in scene.block_ids()}

    def supports(self) -> dict[str, str]:
        """For every block resting on something, what: a block, a table or the floor."""
        return {s.upper: s.lower for s in self._world.scene.supports()}

    def piles(self) -> dict[str, list[str]]:
        """The piles standing on each table (and the floor), each as its letters top first,
        like the paper's tower names ("LAB": L on A on B). Held and airborne blocks are in
        none."""
        below = self.supports()
        blocks = set(self._world.scene.block_ids())
        above = {lower: upper for upper, lower in below.items()}
        piles: dict[str, list[str]] = {}
        for block, under in below.items():
            if under in blocks:
                continue
            letters = [block]
            while letters[-1] in above and len(letters) <= len(below):
                letters.append(above[letters[-1]])
            piles.setdefault(under, []).append("".join(reversed(letters)))
        return {table: sorted(p) for table, p in piles.items()}

    # -- arms ---------------------------------------------------------------------------------

    def joints(self, arm: str) -> NDArray[np.float64]:
        """The arm's true joint angles (encoders + calibration offsets)."""
        return self._world.simulated_arm(arm).true.copy()

    def encoder_joints(self, arm: str) -> NDArray[np.float64]:
        """The encoder angles before reading noise (what the robot's model believes)."""
        return self._world.simulated_arm(arm).encoder.copy()

    def offsets(self, arm: str) -> NDArray[np.float64]:
        """The calibration offsets: true angle = encoder angle + offset."""
        return self._world.simulated_arm(arm).offsets.copy()

    def target(self, arm: str) -> NDArray[np.float64]:
        """The joint targets the servo is moving to (after clamping to the limits)."""
        return self._world.simulated_arm(arm).target.copy()

    def gripper(self, arm: str) -> GripperReading:
        """The gripper's full reading, including which block it holds and where the
        fingertips are (``X_WorldGripper``, spring deflection included)."""
        return self._world.scene.gripper(arm)

    def X_BaseGripper(self, arm: str) -> NDArray[np.float64]:
        """Where the fingertip frame truly is."""
        return self._world.scene.gripper(arm).X_WorldGripper

    def X_BaseCamera(self, arm: str) -> NDArray[np.float64]:
        """The hand camera's true pose now."""
        return self._world.simulated_arm(arm).X_BaseCamera()

    # -- cameras --------------------------------------------------------------------------------

    def last_capture(self, arm: str) -> Capture:
        """What the arm's camera was last shown: time, true pose, box scene, brightness."""
        capture = self._world.cameras[arm].last_capture
        assert capture is not None  # the world captures at its start
        return capture

    def intrinsics(self, arm: str) -> CameraIntrinsics:
        """The arm camera's pinhole intrinsics, for the scene's visibility queries."""
        model = self._world.camera_model(arm)
        return CameraIntrinsics(model.fx, model.fy, model.cx, model.cy, model.width, model.height)

    def visibility_of(
        self, p_Base: NDArray[np.float64], arm: str, ignore: Sequence[str] = ()
    ) -> Visibility:
        """Whether the arm's camera, at its true pose now, sees each point (N, 3), bodies in
        ``ignore`` not counting (the scene's pinhole visibility query, no lens distortion)."""
        return self._world.scene.visibility(
            self.X_BaseCamera(arm),
            self.intrinsics(arm),
            np.ascontiguousarray(p_Base, dtype=np.float64),
            ignore=list(ignore),
        )

    def view(
        self,
        X_BaseCamera: NDArray[np.float64],
        camera: CameraModel,
        lighting: Lighting | None = None,
        color: bool = True,
    ) -> NDArray[np.uint8]:
        """The scene as it is now, rendered from any camera pose (third-person views)."""
        boxes = snapshot_boxes(self._world.scene.snapshot())
        return Renderer(camera, color=color).render(X_BaseCamera, boxes, lighting)

    # -- the human ------------------------------------------------------------------------------

    @property
    def events(self) -> tuple[LogEntry, ...]:
        """The human's event log: every event, applied or skipped, in time order."""
        return tuple(self._world.human.log)


__all__ = ["GroundTruth"]
