"""The renderer from Python: scenes as zero-copy arrays, buffers, lighting, views, bad input.

Mirrors tests/cpp/vision/test_renderer.cc where it overlaps (visibility, noise, checks).
"""

from __future__ import annotations

import numpy as np
import pytest
from conftest import BLOCK, TABLE_TOP, down_camera, on_table, table_scene

from cogbaxter import vision


def blocks_scene() -> vision.BoxScene:
    builder = table_scene()
    builder.add_block("A", on_table(0.75, 0.0, yaw=0.3))
    builder.add_block("B", on_table(0.70, 0.08))
    builder.add_box(
        vision.pose_xyz_yaw((0.8, -0.1, TABLE_TOP + 0.2)),
        (0.09, 0.2, 0.03),
        (224, 172, 140),
        vision.BoxKind.HAND,
    )
    return builder.build()


def test_grey_and_colour_frames(camera: vision.CameraModel) -> None:
    scene = blocks_scene()
    grey = vision.Renderer(camera).render(down_camera(), scene)
    colour = vision.Renderer(camera, color=True).render(down_camera(), scene)
    assert grey.shape == (400, 640) and grey.dtype == np.uint8
    assert colour.shape == (400, 640, 3)
    # The grey frame is the colour frame's luma.
    luma = colour.astype(float) @ np.array([0.299, 0.587, 0.114])
    assert np.abs(luma - grey).mean() < 1.0


def test_out_buffer_is_filled_in_place(renderer: vision.Renderer) -> None:
    out = np.zeros(renderer.shape, np.uint8)
    result = renderer.render(down_camera(), blocks_scene(), out=out)
    assert result is out or np.shares_memory(result, out)
    assert out.any()


def test_scene_arrays_are_used_in_place(renderer: vision.Renderer) -> None:
    scene = blocks_scene()
    before = renderer.render(down_camera(), scene).copy()
    scene.pose[1, 0, 3] += 0.05  # move block A: no rebuild, the renderer reads the array
    after = renderer.render(down_camera(), scene)
    assert (before != after).sum() > 500


def test_noise_is_seeded(renderer: vision.Renderer) -> None:
    lighting = vision.Lighting(noise_sigma=5.0, seed=3)
    a = renderer.render(down_camera(), blocks_scene(), lighting).copy()
    b = renderer.render(down_camera(), blocks_scene(), lighting).copy()
    c = renderer.render(down_camera(), blocks_scene(), lighting, seed=4)
    assert np.array_equal(a, b)
    assert not np.array_equal(a, c)


def test_brightness_and_blur(renderer: vision.Renderer) -> None:
    scene = blocks_scene()
    dim = renderer.render(down_camera(), scene, vision.Lighting(brightness=0.4)).astype(float)
    nominal = renderer.render(down_camera(), scene, vision.Lighting(brightness=0.8)).astype(float)
    assert nominal.mean() == pytest.approx(2 * dim.mean(), rel=0.02)
    sharp = renderer.render(down_camera(), scene).astype(float)
    blurred = renderer.render(down_camera(), scene, vision.Lighting(blur_sigma=2.0)).astype(float)
    assert np.abs(np.diff(blurred, axis=1)).mean() < 0.7 * np.abs(np.diff(sharp, axis=1)).mean()


def test_face_ids_give_ground_truth_visibility(renderer: vision.Renderer) -> None:
    scene = blocks_scene()
    renderer.render(down_camera(), scene)
    ids = renderer.face_ids()
    assert ids.shape == (400, 640) and ids.dtype == np.int32
    seen = {scene.face_of(int(i)) for i in np.unique(ids) if i >= 0}
    assert (0, vision.Face.PLUS_Z) in seen  # the table top
    assert (1, vision.Face.PLUS_Z) in seen  # block A's top
    assert (3, vision.Face.PLUS_Z) in seen  # the back of the hand, over the table


def test_third_person_view_of_the_workspace() -> None:
    # A wide camera behind and above the robot sees all three tables.
    wide = vision.CameraModel(960, 540, 500.0, 500.0, 479.5, 269.5)
    builder = vision.SceneBuilder()
    for y in (-1.0, 0.0, 1.0):
        builder.add_table(vision.pose_xyz_yaw((0.7, y, TABLE_TOP - 0.035)), (0.6, 0.7, 0.07))
    builder.add_block("C", on_table(0.7, 0.0))
    renderer = vision.Renderer(wide, color=True)
    renderer.render(vision.look_at((-1.5, 0.0, 1.2), (0.7, 0.0, TABLE_TOP)), builder.build())
    seen = {int(i) // 6 for i in np.unique(renderer.face_ids()) if i >= 0}
    assert seen == {0, 1, 2, 3}


def test_empty_scene_is_background(renderer: vision.Renderer) -> None:
    frame = renderer.render(down_camera(), vision.BoxScene.empty())
    assert (frame == frame[0, 0]).all()


def test_scene_builder_and_validation() -> None:
    builder = vision.SceneBuilder()
    builder.add_block("T", on_table(0.7, 0.0))
    scene = builder.build()
    assert len(scene) == 1
    assert scene.glyphs.tolist() == [[ord("T")] * 6]
    assert scene.kind.tolist() == [vision.BoxKind.BLOCK]
    scene.validate()
    with pytest.raises(ValueError, match="one character"):
        builder.add_block("TT", on_table(0.7, 0.0))
    bad = vision.BoxScene(
        scene.pose.copy(), scene.size.copy(), scene.color, scene.glyphs, scene.kind
    )
    bad.size[0, 2] = -BLOCK
    with pytest.raises(ValueError, match=r"size\[0, 2\]"):
        bad.validate()
    bad.pose[0, 3, 3] = 2.0
    with pytest.raises(ValueError, match=r"pose\[0\]"):
        bad.validate()
    both = vision.BoxScene.concatenate([scene, scene])
    assert len(both) == 2


def test_bad_render_arguments_raise(renderer: vision.Renderer) -> None:
    scene = blocks_scene()
    X = down_camera()
    with pytest.raises(ValueError, match="X_WorldCamera"):
        renderer.render(np.eye(3), scene)
    skewed = X.copy()
    skewed[0, 0] = 3.0
    with pytest.raises(ValueError, match="not a rotation"):
        renderer.render(skewed, scene)
    with pytest.raises(ValueError, match=r"out: expected an image of shape \(400, 640\)"):
        renderer.render(X, scene, out=np.zeros((400, 640, 3), np.uint8))
    with pytest.raises(TypeError, match="uint8"):
        renderer.render(X, scene, out=np.zeros((400, 640), np.float32))
    readonly = np.zeros((400, 640), np.uint8)
    readonly.setflags(write=False)
    with pytest.raises(ValueError, match="read-only"):
        renderer.render(X, scene, out=readonly)
    with pytest.raises(ValueError, match="noise_sigma"):
        renderer.render(X, scene, vision.Lighting(noise_sigma=100.0))
    with pytest.raises(ValueError, match="seed"):
        renderer.render(X, scene, seed=-1)
    wrong = vision.BoxScene(scene.pose, scene.size[:2], scene.color, scene.glyphs, scene.kind)
    with pytest.raises(ValueError, match=r"size: expected shape \(4, 3\)"):
        renderer.render(X, wrong)
    glyphs = scene.glyphs.copy()
    glyphs[1, 0] = 0x263A
    with pytest.raises(ValueError, match="cannot be printed"):
        renderer.render(X, vision.BoxScene(scene.pose, scene.size, scene.color, glyphs, scene.kind))
    with pytest.raises(TypeError, match="int32"):
        renderer.render(
            X,
            vision.BoxScene(
                scene.pose, scene.size, scene.color, scene.glyphs.astype(np.int64), scene.kind
            ),
        )
