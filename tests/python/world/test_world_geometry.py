"""The world's geometry: Baxter's bodies from the URDF posed at the true joint angles, the
box-overlap test the human and the scenarios place blocks with, and the calibration draw."""

import math

import numpy as np
import pytest
from world_helpers import CHEAP_CAMERA, drive, ik_top_down, make_world

from cogbaxter.kinematics import baxter_chain
from cogbaxter.spatial import BodyKind, Shape
from cogbaxter.vision import Renderer
from cogbaxter.world import layout
from cogbaxter.world.calibration import draw_offsets, grasp_configurations
from cogbaxter.world.placement import box_overlaps, gripper_envelope, yaw_pose
from cogbaxter.world.robot import WORLD_GRIPPER, baxter_geometry, rpy_matrix
from cogbaxter.world.scenario import CalibrationSettings
from cogbaxter.world.simulation import FLOOR


def test_the_robot_is_the_urdfs_primitives():
    geometry = baxter_geometry()
    for arm in ("left", "right"):
        links = {b.link for b in geometry.arms[arm]}
        assert links == {
            f"{arm}_{n}"
            for n in (
                "upper_shoulder",
                "lower_shoulder",
                "upper_elbow",
                "lower_elbow",
                "upper_forearm",
                "lower_forearm",
                "wrist",
                "hand",
            )
        }
        cylinders = [b for b in geometry.arms[arm] if b.shape is Shape.CYLINDER]
        assert all(b.size[0] == pytest.approx(0.12) for b in cylinders if "hand" not in b.id)
        assert all(b.color == (140, 20, 20) for b in cylinders if "shoulder" in b.id)
    assert {b.id for b, _ in geometry.static} == {"torso", "pedestal", "pedestal_1", "head"}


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


def random_pose(rng):
    R, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    X = np.eye(4)
    X[:3, :3] = R * np.sign(np.linalg.det(R))
    X[:3, 3] = rng.uniform(-0.1, 0.1, 3)
    return X


def test_box_overlap_agrees_with_sampling():
    rng = np.random.default_rng(0)
    unit = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)])
    for _ in range(300):
        A, B = random_pose(rng), random_pose(rng)
        a, b = rng.uniform(0.02, 0.12, 3), rng.uniform(0.02, 0.12, 3)
        overlap = box_overlaps(A, a, B[None], b[None])[0]
        samples = rng.uniform(-0.5, 0.5, (4000, 3)) * a
        p = np.vstack([samples, unit * a / 2]) @ A[:3, :3].T + A[:3, 3]
        in_b = np.all(np.abs((p - B[:3, 3]) @ B[:3, :3]) <= b / 2, axis=1)
        if in_b.any():
            assert overlap  # a point of A inside B: they overlap
    # Separated along an axis, touching, and overlapping boxes.
    X = yaw_pose(0, 0, 0, 0.3)
    cube = np.full(3, 0.05)
    assert not box_overlaps(X, cube, yaw_pose(0.06, 0, 0, 0.3)[None], cube[None])[0]
    assert box_overlaps(X, cube, yaw_pose(0.049, 0, 0, 0.3)[None], cube[None])[0]
    # Corner to corner, 45 degrees apart: close in x, yet apart.
    assert not box_overlaps(
        yaw_pose(0, 0, 0), cube, yaw_pose(0.0609, 0, 0, math.pi / 4)[None], cube[None]
    )[0]
    assert box_overlaps(
        yaw_pose(0, 0, 0), cube, yaw_pose(0.06, 0, 0, math.pi / 4)[None], cube[None]
    )[0]


def test_the_gripper_envelope_covers_palm_fingers_and_the_gap_between():
    X = np.diag([1.0, -1.0, -1.0, 1.0])  # pointing down at the origin
    pose, size = gripper_envelope(X, WORLD_GRIPPER)
    assert size == pytest.approx([0.05, 0.11, 0.1427])
    assert pose[:3, 3] == pytest.approx([0, 0, 0.1427 / 2])
    block_between_fingers = yaw_pose(0, 0, 0.03)
    assert box_overlaps(block_between_fingers, np.full(3, 0.05), pose[None], size[None])[0]


def test_urdf_rpy_is_fixed_axis():
    R = rpy_matrix(0.1, 0.2, 0.3)

    def rot(axis, angle):
        c, s = math.cos(angle), math.sin(angle)
        i, j = [(1, 2), (2, 0), (0, 1)][axis]
        M = np.eye(3)
        M[i, i] = M[j, j] = c
        M[i, j], M[j, i] = -s, s
        return M

    np.testing.assert_allclose(R, rot(2, 0.3) @ rot(1, 0.2) @ rot(0, 0.1), atol=1e-12)


def test_a_calibration_range_too_narrow_to_meet_is_an_error():
    q = grasp_configurations("left", layout.reachable_tables("left"), layout.HOMES["left"])
    with pytest.raises(ValueError, match="widen the range"):
        draw_offsets("left", q, (0.015, 0.0151), np.random.default_rng(0))
    np.testing.assert_array_equal(draw_offsets("left", q, (0, 0), np.random.default_rng(0)), 0)
