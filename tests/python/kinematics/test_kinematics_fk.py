"""Forward kinematics and the Jacobian through the Python API.

Mirrors tests/cpp/kinematics/test_chain.cc (batch equals single, link poses, Jacobian).
"""

import numpy as np
import pytest

from cogbaxter import kinematics


@pytest.fixture(scope="module")
def arm():
    return kinematics.baxter_chain("right")


def random_configurations(chain, count, seed=0):
    return np.random.default_rng(seed).uniform(
        chain.lower, chain.upper, size=(count, chain.num_joints)
    )


def test_fk_is_a_rigid_transform(arm):
    for q in random_configurations(arm, 20):
        X = arm.fk(q)
        assert X.shape == (4, 4)
        assert X.dtype == np.float64
        np.testing.assert_allclose(X[:3, :3].T @ X[:3, :3], np.eye(3), atol=1e-12)
        np.testing.assert_array_equal(X[3], [0, 0, 0, 1])


def test_batch_equals_single(arm):
    q = random_configurations(arm, 257)
    batch = arm.fk_batch(q)
    assert batch.shape == (257, 4, 4)
    for i in range(len(q)):
        np.testing.assert_allclose(batch[i], arm.fk(q[i]), atol=1e-15, rtol=0)


def test_batch_writes_into_out_and_accepts_empty_input(arm):
    q = random_configurations(arm, 10)
    out = np.full((10, 4, 4), np.nan)
    assert arm.fk_batch(q, out=out) is out
    np.testing.assert_array_equal(out, arm.fk_batch(q))
    assert arm.fk_batch(np.zeros((0, 7))).shape == (0, 4, 4)


def test_lists_are_accepted(arm):
    np.testing.assert_array_equal(arm.fk([0.0] * 7), arm.fk(np.zeros(7)))
    np.testing.assert_array_equal(arm.fk_batch([[0.0] * 7]), arm.fk_batch(np.zeros((1, 7))))


def test_link_poses_run_from_the_torso_to_the_tip(arm):
    q = random_configurations(arm, 1)[0]
    poses = arm.link_poses(q)
    assert poses.shape == (len(arm.link_names), 4, 4)
    assert arm.link_names[0] == "torso"
    np.testing.assert_allclose(poses[-1], arm.fk(q), atol=1e-14)
    wrist = kinematics.baxter_chain("right", tip="wrist")
    np.testing.assert_allclose(poses[arm.link_index("right_wrist")], wrist.fk(q), atol=1e-14)
    camera = kinematics.baxter_chain("right", tip="hand_camera")
    np.testing.assert_allclose(
        camera.link_poses(q)[camera.link_index("right_hand")], poses[arm.link_index("right_hand")]
    )


def test_jacobian_matches_finite_differences(arm):
    h = 1e-6
    for q in random_configurations(arm, 10, seed=3):
        J = arm.jacobian(q)
        assert J.shape == (6, 7)
        for j in range(7):
            step = np.zeros(7)
            step[j] = h
            Xp, Xm = arm.fk(q + step), arm.fk(q - step)
            v = (Xp[:3, 3] - Xm[:3, 3]) / (2 * h)
            dR = Xp[:3, :3] @ Xm[:3, :3].T
            w = np.array([dR[2, 1] - dR[1, 2], dR[0, 2] - dR[2, 0], dR[1, 0] - dR[0, 1]]) / (4 * h)
            np.testing.assert_allclose(J[:3, j], v, atol=1e-7)
            np.testing.assert_allclose(J[3:, j], w, atol=1e-7)
