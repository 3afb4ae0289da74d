"""The Bullet rigid-body scene of the blocks world.

One :class:`Scene` serves twice: as the simulated world's physics and as the Spatial node's
"mind's eye" (the blocks it believes exist, predicted by physics). It holds static tables,
dynamic lettered blocks, kinematic robot bodies (arm links, the human's hand) and one
two-finger gripper per arm, and steps them at fixed 240 Hz substeps with the GIL released.

Robot bodies are posed from outside, as 4x4 poses; :class:`ArmBodies` computes them (and the
gripper's tip pose) from an arm's joint angles with a :class:`cogbaxter.kinematics.Chain`.

Frames and units: one world frame W (Baxter's ``base`` in the Baxter world: x forward, y left,
z up), metres, kilograms, seconds, newtons. Poses cross the boundary as 4x4 float64 arrays
``X_WorldBody``; point batches as (N, 3) float64 arrays. numpy arrays must already be float64
and C-contiguous (they are used in place); lists are converted.

Errors: an unknown or wrong-kind body id raises :class:`cogbaxter.CogbaxterError`; a bad
argument raises ``ValueError`` or ``TypeError`` naming it.

Example:
    >>> import numpy as np
    >>> from cogbaxter.spatial import Scene
    >>> scene = Scene()
    >>> X = np.eye(4); X[2, 3] = -0.025
    >>> scene.add_table("table", X, size=[1.0, 1.0, 0.05])
    >>> X = np.eye(4); X[2, 3] = 0.025
    >>> scene.add_block("A", X)
    >>> scene.step(240)
    >>> [(s.upper, s.lower) for s in scene.supports()]
    [('A', 'table')]
"""

from cogbaxter._core.spatial import (
    ArmBodies,
    BodyKind,
    BoxScene,
    CameraIntrinsics,
    GripperReading,
    GripperSpec,
    GripperState,
    LinkBody,
    RayHit,
    Scene,
    SceneConfig,
    SceneState,
    Shape,
    Support,
    ViewStatus,
    Visibility,
)

__all__ = [
    "ArmBodies",
    "BodyKind",
    "BoxScene",
    "CameraIntrinsics",
    "GripperReading",
    "GripperSpec",
    "GripperState",
    "LinkBody",
    "RayHit",
    "Scene",
    "SceneConfig",
    "SceneState",
    "Shape",
    "Support",
    "ViewStatus",
    "Visibility",
]
