"""The world's geometry: Baxter's bodies from the URDF posed at the true joint angles, what the
hand camera sees past the gripper, and the calibration draw."""

import numpy as np
import pytest
from world_helpers import CHEAP_CAMERA, drive, ik_top_down, make_world

from cogbaxter.baxter import layout
from cogbaxter.baxter.robot import baxter_geometry
from cogbaxter.baxter.scene import FLOOR
from cogbaxter.kinematics import baxter_chain
from cogbaxter.spatial import BodyKind
from cogbaxter.vision import Renderer
from cogbaxter.world.calibration import draw_offsets, grasp_configurations
from cogbaxter.world.scenario import CalibrationSettings


def test_arm_bodies_ride_on_the_true_joint_angles():
    world = make_world(camera=CHEAP_CAMERA, calibration=CalibrationSettings(miss=(0.01, 0.02)))
    drive(world, {"left": ik_top_down(world, "left", (0.55, 0.3, 0.0))}, settle=0.1)
    chain = baxter_chain("left")
    links = chain.link_poses(world.truth.joints("left"))
    snapshot = world.scene.snapshot()
    for body in baxter_geometry().arms["left"]:
        expected = links[chain.link_index(body.link)] @ body.X_LinkBody
        row = snapshot.ids.index(body.id)
        np.testing.assert_allclose(snapshot.pose[row], expected, atol=1e-5)
        assert snapshot.kind[row] == BodyKind.ROBOT
    # The fingertips hang on their spring at the true tip, not where the model says.
    np.testing.assert_allclose(
        world.truth.X_BaseGripper("left")[:3, 3],
        chain.fk(world.truth.joints("left"))[:3, 3],
        atol=1e-3,
    )
    assert snapshot.kind[snapshot.ids.index(FLOOR)] == BodyKind.TABLE
    assert world.truth.supports() == {}  # nothing rests on anything without blocks


def test_the_hand_camera_sees_past_the_palm_and_between_the_fingers():
    """The palm sits beside the camera (WORLD_GRIPPER's long fingers): from home, the camera
    sees its own table top over most of the image."""
    world = make_world()
    capture = world.truth.last_capture("left")
    renderer = Renderer(world.camera_model("left"))
    renderer.render(capture.X_BaseCamera, capture.boxes)
    faces = renderer.face_ids()
    boxes = np.where(faces >= 0, faces // 6, -1)
    ids = capture.ids
    share = {
        name: float(np.mean(boxes == ids.index(name)))
        for name in (
            "left_table",
            "left_gripper_palm",
            "left_gripper_l_finger",
            "left_gripper_r_finger",
        )
    }
    assert share["left_table"] > 0.3
    assert share["left_gripper_palm"] < 0.1
    assert 0.01 < share["left_gripper_l_finger"] < 0.1


def test_a_calibration_range_too_narrow_to_meet_is_an_error():
    q = grasp_configurations("left", layout.reachable_tables("left"), layout.HOMES["left"])
    with pytest.raises(ValueError, match="widen the range"):
        draw_offsets("left", q, (0.015, 0.0151), np.random.default_rng(0))
    np.testing.assert_array_equal(draw_offsets("left", q, (0, 0), np.random.default_rng(0)), 0)
