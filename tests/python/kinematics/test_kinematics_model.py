"""The Baxter model as the installed package sees it: the URDF file, its joints and limits,
known positions, the tip offset and the hand camera's optical frame.

Mirrors tests/cpp/kinematics/test_urdf_chain.cc and test_chain.cc (known values).
"""

import math
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest

import cogbaxter
from cogbaxter import kinematics

ROOT = Path(__file__).resolve().parents[3]

# Published (RethinkRobotics/baxter_common): lower, upper (rad), velocity (rad/s), effort (N m).
PUBLISHED = {
    "s0": (-1.70168, 1.70168, 1.5, 50),
    "s1": (-2.147, 1.047, 1.5, 100),
    "e0": (-3.05418, 3.05418, 1.5, 50),
    "e1": (-0.05, 2.618, 1.5, 50),
    "w0": (-3.059, 3.059, 4.0, 15),
    "w1": (-1.5708, 2.094, 4.0, 15),
    "w2": (-3.059, 3.059, 4.0, 15),
}


def test_urdf_is_found_in_the_package_and_is_the_source_trees():
    path = kinematics.baxter_urdf_path()
    assert path.is_file()
    assert path.name == "baxter.urdf"
    assert path.parent.name == "data"
    assert path.parent.parent.name == "cogbaxter"
    source = ROOT / "urdf" / "baxter.urdf"
    # The C++ tests read the source tree's file: Python must read the same model.
    assert path.read_bytes() == source.read_bytes()


def test_urdf_uses_primitive_geometry_only():
    root = ET.parse(kinematics.baxter_urdf_path()).getroot()
    assert root.find(".//mesh") is None
    links = {link.get("name"): link for link in root.iter("link")}
    for arm in kinematics.ARMS:
        for part in (
            "upper_shoulder",
            "lower_shoulder",
            "upper_elbow",
            "lower_elbow",
            "upper_forearm",
            "lower_forearm",
            "wrist",
            "hand",
            "gripper_base",
            "gripper_l_finger",
            "gripper_r_finger",
        ):
            assert links[f"{arm}_{part}"].find("collision/geometry") is not None, part
        assert links[f"{arm}_hand_camera"] is not None


@pytest.mark.parametrize("arm", kinematics.ARMS)
def test_arm_joints_and_limits_are_the_published_ones(arm):
    chain = kinematics.baxter_chain(arm)
    assert chain.joint_names == tuple(f"{arm}_{j}" for j in PUBLISHED)
    lower, upper, velocity, effort = (
        np.array(col) for col in zip(*PUBLISHED.values(), strict=True)
    )
    np.testing.assert_allclose(chain.lower, lower, atol=1e-5)
    np.testing.assert_allclose(chain.upper, upper, atol=1e-5)
    np.testing.assert_array_equal(chain.velocity_limits, velocity)
    np.testing.assert_array_equal(chain.effort_limits, effort)
    np.testing.assert_allclose(chain.mid_configuration(), (lower + upper) / 2, atol=1e-5)
    assert chain.base == "base"
    assert chain.tip == f"{arm}_gripper"
    assert chain.link_names[-3:] == (f"{arm}_hand", f"{arm}_gripper_base", f"{arm}_gripper")


def test_zero_configuration_matches_the_reference_gripper_position():
    # The plain baxter.urdf's gripper frame (hand + 0.025 m) is our gripper_base.
    left = kinematics.baxter_chain("left", tip="gripper_base")
    right = kinematics.baxter_chain("right", tip="gripper_base")
    np.testing.assert_allclose(left.fk(np.zeros(7))[:3, 3], [0.8151, 1.0101, 0.3210], atol=2e-4)
    np.testing.assert_allclose(right.fk(np.zeros(7))[:3, 3], [0.8151, -1.0101, 0.3210], atol=2e-4)


def test_tip_is_at_the_fingertips_beyond_the_hand():
    hand = kinematics.baxter_chain("left", tip="hand")
    tip = kinematics.baxter_chain("left")
    rng = np.random.default_rng(0)
    for _ in range(10):
        q = rng.uniform(tip.lower, tip.upper)
        X_BaseHand, X_BaseTip = hand.fk(q), tip.fk(q)
        np.testing.assert_allclose(X_BaseTip[:3, :3], X_BaseHand[:3, :3], atol=1e-12)
        np.testing.assert_allclose(
            X_BaseTip[:3, 3], X_BaseHand[:3, 3] + 0.1577 * X_BaseHand[:3, 2], atol=1e-12
        )


@pytest.mark.parametrize("arm", kinematics.ARMS)
def test_hand_camera_frame_is_the_opencv_optical_frame(arm):
    """z out of the hand along the optical axis, x = -y_hand (image right), y = x_hand (down)."""
    hand = kinematics.baxter_chain(arm, tip="hand")
    camera = kinematics.baxter_chain(arm, tip="hand_camera")
    tip = kinematics.baxter_chain(arm)
    rng = np.random.default_rng(1)
    for _ in range(10):
        q = rng.uniform(hand.lower, hand.upper)
        R_hand, X_BaseCamera = hand.fk(q)[:3, :3], camera.fk(q)
        R = X_BaseCamera[:3, :3]
        np.testing.assert_allclose(R[:, 2], R_hand[:, 2], atol=1e-12)
        np.testing.assert_allclose(R[:, 0], -R_hand[:, 1], atol=1e-12)
        np.testing.assert_allclose(R[:, 1], R_hand[:, 0], atol=1e-12)
        assert np.linalg.det(R) == pytest.approx(1.0)
        # The fingertips are in front of the camera, a little above the image centre.
        p_CameraTip = R.T @ (tip.fk(q)[:3, 3] - X_BaseCamera[:3, 3])
        np.testing.assert_allclose(p_CameraTip, [0.012, -0.03825, 0.1577 - 0.015355], atol=1e-12)


def test_camera_looks_straight_down_in_a_top_down_pose():
    arm = kinematics.baxter_chain("right")
    camera = kinematics.baxter_chain("right", tip="hand_camera")
    result = kinematics.IkSolver(arm).solve_top_down(
        [0.6, -0.3, 0.0], math.pi / 6, arm.mid_configuration()
    )
    assert result.ok, result.message
    np.testing.assert_allclose(camera.fk(result.q)[:3, 2], [0, 0, -1], atol=1e-5)


def test_finger_chains_are_prismatic_along_the_gripper_y():
    finger = kinematics.baxter_chain("left", tip="gripper_l_finger")
    assert finger.num_joints == 8
    assert finger.joint_names[-1] == "left_gripper_l_finger_joint"
    assert finger.lower[-1] == 0.0
    assert finger.upper[-1] == pytest.approx(0.020833)
    q = np.zeros(8)
    closed = finger.fk(q)
    q[-1] = 0.02
    np.testing.assert_allclose(
        finger.fk(q)[:3, 3] - closed[:3, 3], 0.02 * closed[:3, 1], atol=1e-12
    )


def test_baxter_chains_are_shared_and_checked():
    assert kinematics.baxter_chain("left") is kinematics.baxter_chain("left")
    with pytest.raises(ValueError, match="arm: expected one of"):
        kinematics.baxter_chain("middle")
    with pytest.raises(cogbaxter.CogbaxterError, match="no link named 'left_elbow'"):
        kinematics.baxter_chain("left", tip="elbow")
    with pytest.raises(cogbaxter.CogbaxterError, match="is not below"):
        kinematics.baxter_chain("left", tip="gripper", base="right_hand")
