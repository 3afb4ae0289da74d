"""The Spatial node's working scenes: where beliefs (values) meet Bullet (mutable).

Specification apart from state: a :class:`MindsEye` is the node's fixed part (its config, its
IK solvers and two Bullet scenes used as scratch space), a :class:`SpatialBelief` the state.
The *main* scene advances the belief from cycle to cycle; it remembers which
:class:`~cogbaxter.spatial.SceneState` it holds, so the usual case (the belief it produced last
comes back) costs no restore, while any other belief is restored first. The *imagination*
scene is where predictions run: restored from a belief, stepped, thrown away.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from cogbaxter.baxter.layout import HOMES, TABLES, Table
from cogbaxter.kinematics import IkSolver, baxter_chain
from cogbaxter.nodes.spatial.belief import SpatialBelief, SpatialConfig
from cogbaxter.nodes.spatial.mind_scene import build_mind_scene
from cogbaxter.spatial import CameraIntrinsics, Scene, SceneConfig, SceneState
from cogbaxter.vision import CameraModel


class MindsEye:
    """The mutable machinery behind the Spatial node's pure functions.

    Args:
        config: the node's settings.
        tables: the tables it knows (default: the layout's).
        arms: the arms (default: left and right).
        intrinsics: each arm camera's pinhole model, for choosing put spots in view of the
            arm's home camera (default: Baxter's 640x400 hand camera).
    """

    def __init__(
        self,
        config: SpatialConfig | None = None,
        tables: dict[str, Table] | None = None,
        arms: tuple[str, ...] = ("left", "right"),
        intrinsics: CameraIntrinsics | None = None,
    ) -> None:
        self.config = config if config is not None else SpatialConfig()
        self.tables: dict[str, Table] = dict(tables if tables is not None else TABLES)
        self.arms = arms
        physics = SceneConfig()
        self.substeps = max(1, round(self.config.cycle_period * physics.substep_rate))
        self.scene: Scene = build_mind_scene(self.tables, arms, physics, self.config.block_edge)
        self.imagination: Scene = build_mind_scene(
            self.tables, arms, physics, self.config.block_edge
        )
        self._empty = self.scene.save_state()
        self._current: SceneState | None = self._empty
        self.solvers = {arm: IkSolver(baxter_chain(arm)) for arm in arms}
        cameras = {arm: baxter_chain(arm, tip="hand_camera") for arm in arms}
        self.home_joints = {arm: np.array(HOMES[arm].joints) for arm in arms}
        self.X_BaseHomeCamera: dict[str, NDArray[np.float64]] = {
            arm: cameras[arm].fk(self.home_joints[arm]) for arm in arms
        }
        if intrinsics is None:
            model = CameraModel.baxter_hand(640, 400)
            intrinsics = CameraIntrinsics(
                model.fx, model.fy, model.cx, model.cy, model.width, model.height
            )
        self.intrinsics = intrinsics

    def initial_state(self) -> SceneState:
        """The state of the scene with no blocks (the initial belief's)."""
        return self._empty

    def load(self, belief: SpatialBelief) -> Scene:
        """The main scene holding ``belief``'s state (restored unless it holds it already)."""
        if self._current is not belief.state:
            self.scene.restore_state(belief.state)
            self._current = belief.state
        return self.scene

    def save(self) -> SceneState:
        """The main scene's state now, remembered as the one it holds."""
        self._current = self.scene.save_state()
        return self._current

    def imagine(self, belief: SpatialBelief) -> Scene:
        """The imagination scene, restored to ``belief``'s state."""
        self.imagination.restore_state(belief.state)
        return self.imagination


__all__ = ["MindsEye"]
