"""Baxter's body as scene bodies (from the URDF), the box-overlap test blocks are placed with,
and the scene builder the world and the nodes share."""

import math

import numpy as np
import pytest

from cogbaxter.baxter import layout
from cogbaxter.baxter.placement import box_overlaps, gripper_envelope, yaw_pose
from cogbaxter.baxter.robot import WORLD_GRIPPER, baxter_geometry, rpy_matrix
from cogbaxter.baxter.scene import FLOOR, build_scene
from cogbaxter.kinematics import baxter_chain
from cogbaxter.spatial import BodyKind, Shape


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


def test_build_scene_holds_the_tables_the_robot_and_its_grippers_posed_at_the_joints():
    joints = {arm: np.array(home.joints) for arm, home in layout.HOMES.items()}
    joints["left"] = joints["left"] + 0.05  # not the home: the bodies must follow the joints
    built = build_scene(layout.TABLES.values(), joints)
    snapshot = built.scene.snapshot()
    assert snapshot.ids[0] == FLOOR  # the renderer slices the floor off by position
    tables = [
        i for i, kind in zip(snapshot.ids, snapshot.kind, strict=True) if kind == BodyKind.TABLE
    ]
    assert tables == [FLOOR, *layout.TABLES]
    assert built.scene.block_ids() == []  # no blocks: what is on the tables is not its business
    for arm in ("left", "right"):
        # Each link body where forward kinematics (an independent computation) puts it.
        chain = baxter_chain(arm)
        links = chain.link_poses(joints[arm])
        for body in baxter_geometry().arms[arm]:
            row = snapshot.ids.index(body.id)
            expected = links[chain.link_index(body.link)] @ body.X_LinkBody
            np.testing.assert_allclose(snapshot.pose[row], expected, atol=1e-6)
        # The gripper hangs at the fingertip frame of those joints.
        np.testing.assert_allclose(
            built.scene.gripper(arm).X_WorldGripper[:3, 3], chain.fk(joints[arm])[:3, 3], atol=1e-6
        )
    with pytest.raises(ValueError, match="expected the arms"):
        build_scene(layout.TABLES.values(), {"left": joints["left"]})
