"""The camera model from Python (mirrors tests/cpp/vision/test_camera.cc), argument checks."""

from __future__ import annotations

import math

import numpy as np
import pytest

from cogbaxter import vision


def test_baxter_intrinsics_and_field_of_view(camera: vision.CameraModel) -> None:
    assert (camera.width, camera.height) == (640, 400)
    assert camera.fx == pytest.approx(403.15, abs=0.01)
    assert camera.cx == pytest.approx(331.31, abs=0.01)
    assert camera.intrinsic_matrix.shape == (3, 3)
    horizontal, vertical = camera.field_of_view
    assert math.degrees(horizontal) == pytest.approx(77.3, abs=0.5)
    assert math.degrees(vertical) == pytest.approx(52.6, abs=0.5)
    assert len(camera.distortion) == 5
    assert "640x400" in repr(camera)


@pytest.mark.parametrize("mode", [(320, 200), (640, 400), (1280, 800)])
def test_projection_round_trip(mode: tuple[int, int]) -> None:
    camera = vision.CameraModel.baxter_hand(*mode)
    rng = np.random.default_rng(1)
    pixels = rng.uniform((0, 0), (camera.width - 1, camera.height - 1), (500, 2))
    depth = rng.uniform(0.1, 2.0, 500)
    points = camera.back_project(pixels, depth)
    assert points[:, 2] == pytest.approx(depth)
    np.testing.assert_allclose(camera.project(points), pixels, atol=1e-7)
    rays = camera.rays(pixels)
    np.testing.assert_allclose(np.linalg.norm(rays, axis=1), 1.0)
    np.testing.assert_allclose(camera.distort(camera.undistort(pixels)), pixels, atol=1e-7)


def test_single_points_and_invisible_points(camera: vision.CameraModel) -> None:
    assert camera.project(np.array([0.0, 0.0, 1.0])).shape == (2,)
    assert camera.project([0.0, 0.0, 1.0]) == pytest.approx([camera.cx, camera.cy])
    out = camera.project(np.array([[0.0, 0.0, -1.0], [5.0, 0.0, 1.0]]))
    assert np.isnan(out).all()  # behind, and outside the modelled field
    assert camera.back_project([camera.cx, camera.cy], 2.0) == pytest.approx([0.0, 0.0, 2.0])


def test_windows_and_scaling(camera: vision.CameraModel) -> None:
    window = camera.window(160, 100, 320, 200)
    assert window.cx == pytest.approx(camera.cx - 160)
    assert window.fx == camera.fx
    assert vision.CameraModel.baxter_hand(320, 200).cx == pytest.approx(window.cx)
    half = camera.scaled(0.5)
    assert (half.width, half.fx) == (320, pytest.approx(camera.fx / 2))


def test_bad_arguments_raise(camera: vision.CameraModel) -> None:
    with pytest.raises(ValueError, match="not a Baxter hand-camera mode"):
        vision.CameraModel.baxter_hand(800, 600)
    with pytest.raises(ValueError, match="focal lengths"):
        vision.CameraModel(640, 400, -1.0, 400.0, 320.0, 200.0)
    with pytest.raises(ValueError, match="not invertible"):
        vision.CameraModel(640, 400, 200.0, 200.0, 320.0, 200.0, (-0.5, 0.0, 0.0, 0.0, 0.0))
    with pytest.raises(TypeError, match="float64"):
        camera.project(np.zeros((2, 3), np.float32))
    with pytest.raises(ValueError, match=r"expected shape \(N, 3\)"):
        camera.project(np.zeros((2, 4)))
    with pytest.raises(ValueError, match="C-contiguous"):
        camera.project(np.zeros((3, 4))[:, :3])
    with pytest.raises(ValueError, match="NaN"):
        camera.project([[0.0, math.nan, 1.0]])
    with pytest.raises(ValueError, match="one depth per pixel"):
        camera.back_project(np.zeros((3, 2)), np.ones(2))
    with pytest.raises(TypeError):
        camera.project("not points")


def test_look_at_builds_an_optical_frame() -> None:
    X = vision.look_at((0.0, 0.0, 1.0), (1.0, 0.0, 1.0), up=(0.0, 0.0, 1.0))
    np.testing.assert_allclose(X[:3, 2], [1.0, 0.0, 0.0], atol=1e-12)  # optical axis
    np.testing.assert_allclose(X[:3, 1], [0.0, 0.0, -1.0], atol=1e-12)  # image y is down
    np.testing.assert_allclose(X[:3, :3] @ X[:3, :3].T, np.eye(3), atol=1e-12)
    with pytest.raises(ValueError, match="parallel"):
        vision.look_at((0.0, 0.0, 1.0), (0.0, 0.0, 0.0), up=(0.0, 0.0, 1.0))
