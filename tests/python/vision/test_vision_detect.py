"""The block detector on rendered scenes with known ground truth, and its argument checks.

The geometry (corner order, pose of a known block) is also checked in C++ by
tests/cpp/vision/test_detector.cc; here the Python API and the behaviours of the issue:
letters, unknown symbols, occlusion, neighbours, stacks, side faces, empty frames, bad input.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from conftest import BLOCK, TABLE_TOP, down_camera, in_camera, on_table, table_scene

from cogbaxter import vision


def render(
    renderer: vision.Renderer, scene: vision.BoxScene, X: np.ndarray, **light: float
) -> np.ndarray:
    lighting = vision.Lighting(noise_sigma=light.pop("noise", 3.0), seed=1, **light)
    return renderer.render(X, scene, lighting).copy()


def nearest(detections: list[vision.Detection], p: np.ndarray) -> vision.Detection:
    return min(detections, key=lambda d: float(np.linalg.norm(d.p_CameraBlock - p)))


@pytest.mark.parametrize("yaw", [0.0, 0.4, math.pi / 2, 2.6, -1.9])
def test_letters_and_poses_at_any_yaw(
    renderer: vision.Renderer, detector: vision.Detector, yaw: float
) -> None:
    builder = table_scene()
    poses = {}
    for i, letter in enumerate("ABCLTO"):
        poses[letter] = on_table(0.68 + 0.08 * (i % 3), -0.06 + 0.12 * (i // 3), yaw=yaw + 0.1 * i)
        builder.add_block(letter, poses[letter])
    X = down_camera()
    detections = detector.detect(render(renderer, builder.build(), X))
    assert sorted(d.letter for d in detections) == sorted("ABCLTO")
    for d in detections:
        truth = in_camera(X, poses[d.letter])
        assert np.linalg.norm(d.p_CameraBlock - truth) < 0.003
        # Yaw: the block's turn about the vertical, seen by a camera looking down whose image
        # up is world +x, modulo a quarter turn.
        expected = -(yaw + 0.1 * "ABCLTO".index(d.letter))
        error = (d.yaw - expected + math.pi / 4) % (math.pi / 2) - math.pi / 4
        assert abs(error) < math.radians(1.0)
        assert -math.pi / 4 <= d.yaw < math.pi / 4
        assert d.score > 0.9 and d.best_letter == d.letter and not d.unknown
        assert d.corners.shape == (4, 2) and d.X_CameraFace.shape == (4, 4)


def test_unknown_symbols_come_back_unknown_with_a_score(
    renderer: vision.Renderer, detector: vision.Detector
) -> None:
    builder = table_scene()
    for i, symbol in enumerate("XKG7Q"):
        builder.add_block(
            symbol, on_table(0.69 + 0.08 * (i % 3), -0.06 + 0.12 * (i // 3), yaw=0.2 * i)
        )
    detections = detector.detect(render(renderer, builder.build(), down_camera(height=0.4)))
    assert len(detections) == 5
    for d in detections:
        assert d.letter is None and d.unknown
        assert d.best_letter in "ABCLTO"
        assert -1.0 <= d.score <= 1.0


def test_configurable_alphabet(camera: vision.CameraModel, renderer: vision.Renderer) -> None:
    builder = table_scene()
    builder.add_block("7", on_table(0.72, 0.0))
    builder.add_block("A", on_table(0.80, 0.0))
    image = render(renderer, builder.build(), down_camera())
    digits = vision.Detector(camera, alphabet="0123457")
    assert sorted(str(d.letter) for d in digits.detect(image)) == ["7", "None"]


def test_partly_occluded_faces_are_not_reported(
    renderer: vision.Renderer, detector: vision.Detector
) -> None:
    builder = table_scene()
    builder.add_block("A", on_table(0.75, 0.0))
    builder.add_block("B", on_table(0.75, 0.12))
    # A hand over half of A's top face, a few centimetres above it.
    builder.add_box(
        vision.pose_xyz_yaw((0.75, -0.045, TABLE_TOP + 0.12)),
        (0.12, 0.08, 0.02),
        (224, 172, 140),
        vision.BoxKind.HAND,
    )
    detections = detector.detect(render(renderer, builder.build(), down_camera(y=0.05)))
    assert [d.letter for d in detections] == ["B"]
    counts, rejections = detector.statistics()
    assert counts["candidates"] >= 1
    assert all(reason in counts for reason, _, _ in rejections)


def test_a_glyph_inside_a_found_ring_is_not_refined(
    renderer: vision.Renderer, detector: vision.Detector
) -> None:
    """Close up, B's glyph outline simplifies to a quadrilateral: it is set aside as the
    found label's glyph (one ``glyph`` rejection at the label's centre), not refined."""
    builder = table_scene()
    builder.add_block("B", on_table(0.75, 0.0, yaw=0.2))
    detections = detector.detect(render(renderer, builder.build(), down_camera(height=0.3)))
    assert [d.letter for d in detections] == ["B"]
    counts, rejections = detector.statistics()
    assert counts["glyph"] == 1 and counts["occluded"] == 0
    [(_, x, y)] = [r for r in rejections if r[0] == "glyph"]
    assert np.linalg.norm(np.array([x, y]) - detections[0].corners.mean(axis=0)) < 2.0


def test_touching_neighbours_are_separated(
    renderer: vision.Renderer, detector: vision.Detector
) -> None:
    builder = table_scene()
    for i, letter in enumerate("ABC"):
        builder.add_block(letter, on_table(0.75, (i - 1) * BLOCK))  # face to face
    X = down_camera(height=0.45)
    detections = detector.detect(render(renderer, builder.build(), X))
    assert sorted(d.letter for d in detections) == ["A", "B", "C"]


def test_stacked_blocks_seen_from_above(
    renderer: vision.Renderer, detector: vision.Detector
) -> None:
    builder = table_scene()
    builder.add_block("A", on_table(0.75, 0.0))
    top = on_table(0.75, 0.0, level=1, yaw=0.3)
    builder.add_block("B", top)
    X = down_camera()
    detections = detector.detect(render(renderer, builder.build(), X))
    # B's top face; A is hidden under it (its side faces are seen edge-on).
    assert [d.letter for d in detections] == ["B"]
    assert np.linalg.norm(detections[0].p_CameraBlock - in_camera(X, top)) < 0.003


def test_side_faces_are_not_extra_blocks(
    renderer: vision.Renderer, detector: vision.Detector
) -> None:
    # An oblique camera sees two or three faces of each block, all labelled: one detection each.
    builder = table_scene()
    poses = [on_table(0.70, -0.08, yaw=0.2), on_table(0.78, 0.07, yaw=-0.5)]
    for letter, pose in zip("LT", poses, strict=True):
        builder.add_block(letter, pose)
    X = vision.look_at((0.45, -0.25, TABLE_TOP + 0.3), (0.75, 0.0, TABLE_TOP), up=(0, 0, 1))
    detections = detector.detect(render(renderer, builder.build(), X))
    assert sorted(d.letter for d in detections) == ["L", "T"]
    for d in detections:
        pose = poses["LT".index(d.letter)]
        assert np.linalg.norm(d.p_CameraBlock - in_camera(X, pose)) < 0.005


def test_empty_frames_return_nothing(renderer: vision.Renderer, detector: vision.Detector) -> None:
    image = render(renderer, table_scene().build(), down_camera(), noise=8.0)
    assert detector.detect(image) == []
    assert detector.statistics()[0]["candidates"] == 0


def test_colour_frames_and_poor_light(
    camera: vision.CameraModel, detector: vision.Detector
) -> None:
    builder = table_scene()
    builder.add_block("O", on_table(0.75, 0.0, yaw=0.7))
    colour = vision.Renderer(camera, color=True)
    image = render(colour, builder.build(), down_camera(), brightness=0.4, noise=6.0)
    assert [d.letter for d in detector.detect(image)] == ["O"]


def test_up_direction_is_accepted(renderer: vision.Renderer, detector: vision.Detector) -> None:
    builder = table_scene()
    builder.add_block("C", on_table(0.75, 0.0))
    X = down_camera()
    up = X[:3, :3].T @ np.array([0.0, 0.0, 1.0])
    assert [d.letter for d in detector.detect(render(renderer, builder.build(), X), up)] == ["C"]
    with pytest.raises(ValueError, match="up_Camera"):
        detector.detect(render(renderer, builder.build(), X), [0.0, 0.0, 0.0])


def test_bad_images_raise(detector: vision.Detector) -> None:
    with pytest.raises(ValueError, match=r"expected an image of shape \(400, 640\)"):
        detector.detect(np.zeros((0, 0), np.uint8))
    with pytest.raises(ValueError, match="expected an image"):
        detector.detect(np.zeros((400, 640, 4), np.uint8))
    with pytest.raises(ValueError, match="expected an image"):
        detector.detect(np.zeros((200, 320), np.uint8))
    with pytest.raises(TypeError, match="uint8"):
        detector.detect(np.zeros((400, 640), np.float32))
    with pytest.raises(ValueError, match="C-contiguous"):
        detector.detect(np.zeros((400, 1280), np.uint8)[:, ::2])
    with pytest.raises(TypeError):
        detector.detect(None)


def test_bad_detector_settings_raise(camera: vision.CameraModel) -> None:
    with pytest.raises(ValueError, match="look alike under a quarter turn"):
        vision.Detector(camera, alphabet="69")
    with pytest.raises(ValueError, match="twice"):
        vision.Detector(camera, alphabet="AA")
    with pytest.raises(ValueError, match="printable ASCII"):
        vision.Detector(camera, alphabet="Aé")
    with pytest.raises(ValueError, match="empty"):
        vision.Detector(camera, alphabet="")
    with pytest.raises(ValueError, match="block_size"):
        vision.Detector(camera, block_size=0.0)
    with pytest.raises(ValueError, match="decimation"):
        vision.Detector(camera, decimation=3)
