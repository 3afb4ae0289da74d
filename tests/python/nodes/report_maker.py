"""Test-only: ControllerReports made honestly from a simulated world's ground truth.

Stands in for the two Controller nodes (built elsewhere) so that the Spatial node can be tested
on its own. Per arm and cycle it does what a controller's vision would, from the truth:

- which blocks the camera sees: every block whose top face (five points) the scene's
  visibility query says the camera, at its *true* pose, sees (so other blocks, arm links,
  fingers and the human's hand occlude, and the image border cuts off);
- visual persistence: a per-block counter up by one per frame seen, down by one per frame
  missed, 0..4; only blocks at 4 are reported (so a block appears four frames after it comes
  into view and disappears one frame after it leaves);
- where it puts them: the true centre seen from the true camera, mapped through the camera
  pose the arm's *encoders* give (FK of the measured joints), so each arm's calibration error
  biases its reports as it would on the robot, plus Gaussian noise;
- symbols outside the alphabet come as unknown (``known=False``) with an id kept while the
  block stays in view.

It is not a Controller node: it has no goals of its own; tests pass the status to report.
"""

from __future__ import annotations

import math

import numpy as np

from cogbaxter.kinematics import baxter_chain
from cogbaxter.nodes.records import CameraView, ControllerReport, GoalState, GoalStatus, SeenBlock
from cogbaxter.spatial import ViewStatus
from cogbaxter.world import BaxterWorld

ALPHABET = "ABCLTO"
EDGE = 0.05
_CORNERS = np.array([[0, 0], [0.4, 0.4], [0.4, -0.4], [-0.4, 0.4], [-0.4, -0.4]]) * EDGE


class ReportMaker:
    """Makes each arm's ControllerReport from ``world``'s truth each cycle."""

    def __init__(self, world: BaxterWorld, *, noise: float = 0.001, seed: int = 0) -> None:
        self.world = world
        self.noise = noise
        self.rng = np.random.default_rng(seed)
        self.camera = {arm: baxter_chain(arm, tip="hand_camera") for arm in world.arms}
        self.gripper = {arm: baxter_chain(arm) for arm in world.arms}
        self.persistence: dict[str, dict[str, int]] = {arm: {} for arm in world.arms}
        self.unknown_ids: dict[str, dict[str, str]] = {arm: {} for arm in world.arms}
        self.count = 0

    def visible(self, arm: str) -> list[str]:
        """The blocks whose top face the arm's camera truly sees now."""
        truth = self.world.truth
        held = {truth.gripper(a).held for a in self.world.arms}
        blocks = [b for b in truth.blocks() if b not in held]
        if not blocks:
            return []
        points = []
        for b in blocks:
            X = truth.block_pose(b)
            local = np.column_stack([_CORNERS, np.full(5, EDGE / 2 + 5e-4), np.ones(5)])
            points.append((local @ X.T)[:, :3])
        status = np.asarray(truth.visibility_of(np.concatenate(points), arm).status)
        ok = (status == int(ViewStatus.VISIBLE)).reshape(len(blocks), 5).all(axis=1)
        return [b for b, v in zip(blocks, ok, strict=True) if v]

    def report(self, arm: str, status: GoalStatus | None = None) -> ControllerReport:
        """The arm's report this cycle (call once per arm per cycle)."""
        world, truth = self.world, self.world.truth
        reading = world.reading(arm)
        q = np.array(reading.joints)
        X_believed = self.camera[arm].fk(q)
        X_true = truth.X_BaseCamera(arm)
        X_bias = X_believed @ np.linalg.inv(X_true)
        seen = set(self.visible(arm))
        counters = self.persistence[arm]
        for b in set(counters) | seen:
            counters[b] = min(4, counters.get(b, 0) + 1) if b in seen else max(0, counters[b] - 1)
        blocks = []
        for b in sorted(b for b, p in counters.items() if p == 4 and b in seen):
            X = X_bias @ truth.block_pose(b)
            p = X[:3, 3] + self.rng.normal(0.0, self.noise, 3)
            yaw = math.atan2(X[1, 0], X[0, 0])
            known = b in ALPHABET
            if known:
                name = b
            else:
                ids = self.unknown_ids[arm]
                if b not in ids:
                    self.count += 1
                    ids[b] = f"?{self.count}"
                name = ids[b]
            blocks.append(SeenBlock(name, known, tuple(p.tolist()), yaw, world.time))
        for b in [b for b, p in counters.items() if p == 0]:
            self.unknown_ids[arm].pop(b, None)
        X_tip = self.gripper[arm].fk(q)
        model = world.camera_model(arm)
        return ControllerReport(
            arm=arm,
            time=world.time,
            blocks=tuple(blocks),
            camera=CameraView(
                arm,
                world.time,
                tuple(X_believed.ravel().tolist()),
                (model.width, model.height, model.fx, model.fy, model.cx, model.cy),
            ),
            fingertip=tuple(X_tip[:3, 3].tolist()),
            fingertip_yaw=math.atan2(X_tip[1, 0], X_tip[0, 0]),
            gripper=reading.gripper,
            effort=reading.effort,
            status=status if status is not None else GoalStatus(None, GoalState.RUNNING),
        )

    def reports(self) -> frozenset[ControllerReport]:
        """Both arms' reports this cycle."""
        return frozenset(self.report(arm) for arm in self.world.arms)
