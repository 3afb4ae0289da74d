"""Arm bodies posed from joint angles (mirrors tests/cpp/spatial/test_arm_bodies.cc)."""

import numpy as np
import pytest
from spatial_helpers import at

from cogbaxter import CogbaxterError
from cogbaxter.kinematics import baxter_chain
from cogbaxter.spatial import ArmBodies, LinkBody, Scene, Shape

Q = np.array([0.2, -0.3, 0.0, 1.4, 0.0, 0.5, 0.0])


def arm_scene() -> tuple[Scene, ArmBodies]:
    scene = Scene()
    for link, length in [("left_lower_forearm", 0.1), ("left_wrist", 0.165)]:
        scene.add_robot_body(link, at(0, 0, 5), size=[0.12, 0.12, length], shape=Shape.CYLINDER)
    scene.add_gripper("left", at(0, 0, 5))
    bodies = [LinkBody(link, link) for link in ("left_lower_forearm", "left_wrist")]
    return scene, ArmBodies(baxter_chain("left"), bodies, gripper="left")


def test_bodies_and_gripper_follow_the_chain():
    """Mirrors ArmBodies.BodiesAndGripperFollowTheChain."""
    chain = baxter_chain("left")
    scene, arm = arm_scene()
    arm.pose(scene, Q, teleport=True)
    links = chain.link_poses(Q)
    np.testing.assert_allclose(
        scene.pose("left_wrist"), links[chain.link_names.index("left_wrist")], atol=1e-6
    )
    np.testing.assert_allclose(scene.gripper("left").X_WorldGripper, chain.fk(Q), atol=1e-6)
    poses = arm.body_poses(Q)
    assert poses.shape == (2, 4, 4)
    np.testing.assert_allclose(poses[1], scene.pose("left_wrist"), atol=1e-6)
    assert [b.body for b in arm.bodies] == ["left_lower_forearm", "left_wrist"]
    assert arm.gripper == "left"


def test_bad_arguments_are_refused():
    chain = baxter_chain("left")
    with pytest.raises(CogbaxterError, match="no link named 'right_wrist'"):
        ArmBodies(chain, [LinkBody("x", "right_wrist")])
    with pytest.raises(TypeError, match="chain"):
        ArmBodies("left", [])
    scene, arm = arm_scene()
    with pytest.raises(ValueError, match=r"q: expected shape \(7,\)"):
        arm.pose(scene, np.zeros(6))
    empty = Scene()
    with pytest.raises(CogbaxterError):
        arm.pose(empty, Q)
    with pytest.raises(ValueError, match="X_LinkBody"):
        LinkBody("x", "left_wrist", 2 * np.eye(4))
