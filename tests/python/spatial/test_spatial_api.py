"""The binding's contract: numpy in and out, the box-scene arrays, errors, the GIL."""

import doctest
import threading

import numpy as np
import pytest
from spatial_helpers import BLOCK, add_tower, at, seconds, table_scene, top_down

import cogbaxter.spatial
from cogbaxter import CogbaxterError
from cogbaxter.spatial import (
    BodyKind,
    CameraIntrinsics,
    GripperSpec,
    Scene,
    SceneConfig,
    Shape,
    ViewStatus,
)


def test_module_docstring_example_runs():
    assert doctest.testmod(cogbaxter.spatial).failed == 0


def test_snapshot_follows_the_box_scene_contract():
    """Mirrors QueryTest.SnapshotHasEveryBodyAsABox."""
    scene = table_scene()
    add_tower(scene, "AB", 0, 0)
    scene.add_robot_body(
        "hand", at(0, 0.4, 0.3), size=[0.08, 0.1, 0.02], kind=BodyKind.HAND, solid=False
    )
    scene.add_block("Z", at(0.3, 0, BLOCK / 2), glyphs=[ord(c) for c in "ZZZZZ?"], color=(1, 2, 3))
    scene.add_gripper("left", top_down(0.3, 0.3, 0.3))
    scene.step(10)
    snap = scene.snapshot()
    n = len(snap)
    assert snap.ids[:5] == ["table", "A", "B", "hand", "Z"]
    assert n == 8
    for name, shape, dtype in [
        ("pose", (n, 4, 4), np.float64),
        ("size", (n, 3), np.float64),
        ("color", (n, 3), np.uint8),
        ("glyphs", (n, 6), np.int32),
        ("kind", (n,), np.int32),
    ]:
        array = getattr(snap, name)
        assert array.shape == shape, name
        assert array.dtype == dtype, name
        assert array.flags.c_contiguous, name
        assert not array.flags.writeable, name
    assert list(snap.kind) == [1, 0, 0, 3, 0, 2, 2, 2]
    assert list(snap.glyphs[1]) == [ord("A")] * 6
    assert list(snap.glyphs[4]) == [ord(c) for c in "ZZZZZ?"]
    assert list(snap.color[4]) == [1, 2, 3]
    np.testing.assert_allclose(snap.pose[2][:3, 3], [0, 0, 1.5 * BLOCK], atol=1e-3)
    np.testing.assert_allclose(snap.size[0], [1.2, 1.2, 0.05])
    # The arrays outlive the snapshot object and the scene.
    pose = snap.pose
    del snap, scene
    assert pose[0, 3, 3] == 1.0


def test_pose_is_a_fresh_array():
    scene = table_scene()
    scene.add_block("A", at(0.1, 0.2, BLOCK / 2))
    X = scene.pose("A")
    assert X.shape == (4, 4) and X.dtype == np.float64
    X[0, 3] = 9.0
    assert scene.pose("A")[0, 3] == pytest.approx(0.1)


def test_visibility_returns_arrays():
    """Mirrors QueryTest.CameraSeesTopFacesAndNotWhatTheyHide."""
    scene = table_scene()
    add_tower(scene, "AB", 0, 0)
    scene.step(seconds(scene, 0.5))
    X_WorldCamera = np.diag([1.0, -1.0, -1.0, 1.0])
    X_WorldCamera[:3, 3] = (0.1, 0, 0.5)
    intrinsics = CameraIntrinsics(fx=403.1, fy=403.9, cx=331.3, cy=205.8, width=640, height=400)
    points = np.array([[0, 0, 2 * BLOCK], [0, 0, BLOCK], [2.0, 0, 0]])
    seen = scene.visibility(X_WorldCamera, intrinsics, points)
    assert seen.status.dtype == np.int32
    assert list(seen.status) == [ViewStatus.VISIBLE, ViewStatus.OCCLUDED, ViewStatus.OUTSIDE]
    assert seen.occluder == ["", "B", ""]
    assert seen.uv.shape == (3, 2)
    assert seen.uv[0] == pytest.approx([331.3 - 403.1 * 0.1 / 0.4, 205.8], abs=0.05)
    through = scene.visibility(X_WorldCamera, intrinsics, points, ignore=["B"])
    assert through.status[1] == ViewStatus.VISIBLE


def test_ray_cast_reports_hit_and_miss():
    scene = table_scene()
    add_tower(scene, "AB", 0, 0)
    scene.step(10)
    hit = scene.ray_cast([0.005, 0, 1], [0.005, 0, -1])
    assert hit and hit.id == "B"
    assert hit.p_World[2] == pytest.approx(2 * BLOCK, abs=1e-3)
    assert scene.ray_cast([0.005, 0, 1], [0.005, 0, -1], ignore=["B"]).id == "A"
    miss = scene.ray_cast([0, 0, 1], [0, 0, 0.5])
    assert not miss and not miss.hit


def test_robot_bodies_take_batches_of_poses():
    scene = table_scene()
    scene.add_robot_body("upper", at(0, 0.5, 0.5), size=[0.12, 0.12, 0.3], shape=Shape.CYLINDER)
    scene.add_robot_body("lower", at(0, 0.5, 0.2), size=[0.1, 0.1, 0.3])
    poses = np.stack([at(0.1, 0.5, 0.5), at(0.1, 0.5, 0.2)])
    scene.set_robot_body_poses(["upper", "lower"], poses)
    assert scene.pose("upper")[0, 3] == pytest.approx(0.0)
    scene.step(24)
    assert scene.pose("lower")[0, 3] == pytest.approx(0.1)
    scene.set_robot_body_poses(["upper"], at(0.2, 0.5, 0.5)[None], teleport=True)
    assert scene.pose("upper")[0, 3] == pytest.approx(0.2)


def test_unknown_ids_raise_cogbaxter_error_naming_them():
    scene = table_scene()
    scene.add_block("A", at(0, 0, BLOCK / 2))
    with pytest.raises(CogbaxterError, match="'Q'"):
        scene.pose("Q")
    with pytest.raises(CogbaxterError, match="already exists"):
        scene.add_block("A", at(0, 0, 0.2))
    with pytest.raises(CogbaxterError, match="is a table, not a block"):
        scene.move_block("table", at(0, 0, 0.2))
    with pytest.raises(CogbaxterError, match="no gripper on arm 'right'"):
        scene.gripper("right")
    with pytest.raises(CogbaxterError):
        scene.ray_cast([0, 0, 1], [0, 0, 0], ignore=["nothing"])
    with pytest.raises(CogbaxterError):
        scene.set_robot_body_poses(["A"], at(0, 0, 0)[None])


@pytest.mark.parametrize(
    ("call", "error", "match"),
    [
        (lambda s: s.add_block("B", np.eye(3)), ValueError, r"X_WorldBlock: expected shape"),
        (lambda s: s.add_block("B", np.eye(4, dtype=np.float32)), TypeError, "float64"),
        (lambda s: s.add_block("B", np.eye(8)[::2, ::2]), ValueError, "C-contiguous"),
        (lambda s: s.add_block("B", np.full((4, 4), np.nan)), ValueError, "NaN"),
        (lambda s: s.add_block("B", "pose"), TypeError, "X_WorldBlock"),
        (lambda s: s.add_block("B", 2 * np.eye(4)), ValueError, "last row"),
        (lambda s: s.add_block("B", np.diag([1.0, 1, -1, 1])), ValueError, "reflection"),
        (lambda s: s.add_block("B", at(0, 0, 1), mass=0), ValueError, "mass"),
        (lambda s: s.add_block("B", at(0, 0, 1), color=(0, 0, 256)), ValueError, "0..255"),
        (lambda s: s.add_block("B", at(0, 0, 1), color=(0, 0)), ValueError, "3 integers"),
        (lambda s: s.add_block("B", at(0, 0, 1), glyphs=[65] * 5), ValueError, "6 integers"),
        (lambda s: s.add_block("B", at(0, 0, 1), glyphs=[65.0] * 6), TypeError, "integer"),
        (lambda s: s.add_block("B", at(0, 0, 1), glyphs=[2**70] * 6), ValueError, "range"),
        (lambda s: s.add_block("B", at(0, 0, 1), color="red"), TypeError, "sequence"),
        (lambda s: s.add_block("", at(0, 0, 1)), ValueError, "empty"),
        (lambda s: s.add_table("T", at(0, 0, 0), size=[1, 1, -1]), ValueError, "size"),
        (lambda s: s.step(-1), ValueError, "substeps"),
        (lambda s: s.ray_cast([0, 0], [0, 0, 1]), ValueError, "p_WorldFrom"),
        (lambda s: s.set_robot_body_poses(["a"], np.eye(4)), ValueError, r"\(N, 4, 4\)"),
        (
            lambda s: s.visibility(np.eye(4), CameraIntrinsics(1, 1, 0, 0, 10, 10), np.zeros(3)),
            ValueError,
            r"p_World: expected shape \(N, 3\)",
        ),
    ],
)
def test_bad_arguments_raise_clear_errors(call, error, match):
    scene = table_scene()
    with pytest.raises(error, match=match):
        call(scene)
    assert not scene.has("B")


def test_bad_settings_raise_value_errors():
    with pytest.raises(ValueError, match="substep_rate"):
        SceneConfig(substep_rate=0)
    with pytest.raises(ValueError, match="solver_iterations"):
        SceneConfig(solver_iterations=0)
    with pytest.raises(ValueError, match="fx"):
        CameraIntrinsics(fx=-1, fy=1, cx=0, cy=0, width=10, height=10)
    with pytest.raises(ValueError, match="palm"):
        GripperSpec(palm_size=[0.05, 0.05, 0.03])
    with pytest.raises(ValueError, match="mount_stiffness"):
        GripperSpec(mount_stiffness=0)


def test_step_releases_the_gil():
    scene = table_scene(sleeping=False)
    for i in range(5):
        add_tower(scene, "ABCDEFGHIJ"[2 * i : 2 * i + 2], 0.1 * i, 0)
    done = threading.Event()

    def run():
        scene.step(seconds(scene, 20.0))
        done.set()

    worker = threading.Thread(target=run)
    worker.start()
    spins = 0
    while not done.is_set():
        spins += 1
    worker.join()
    # With the GIL held for the whole step the main thread could not have run at all.
    assert spins > 1000


def test_calls_from_another_thread_wait_for_a_running_step():
    scene = table_scene()
    add_tower(scene, "AB", 0, 0)
    worker = threading.Thread(target=lambda: scene.step(seconds(scene, 5.0)))
    worker.start()
    poses = [scene.pose("B") for _ in range(50)]
    worker.join()
    assert all(np.isfinite(X).all() for X in poses)
    assert scene.time == pytest.approx(5.0)


def test_config_round_trips():
    config = SceneConfig(solver_iterations=20, sleeping=False)
    scene = Scene(config)
    assert scene.config.solver_iterations == 20
    assert scene.config.sleeping is False
    assert scene.substep == pytest.approx(1 / 240)


def test_scenes_step_in_parallel_threads_and_stay_deterministic():
    # The world and the Spatial node's mind's eye may step their scenes at the same time.
    def make():
        scene = table_scene(sleeping=False)
        for i in range(6):
            scene.add_block(f"b{i}", at(0.06 * i, 0, 0.1))
        scene.add_gripper("left", top_down(0.3, 0.3, 0.3))
        return scene

    scenes = [make() for _ in range(3)]
    workers = [threading.Thread(target=s.step, args=(960,)) for s in scenes]
    for w in workers:
        w.start()
    for w in workers:
        w.join()
    reference = make()
    reference.step(960)
    for scene in scenes:
        np.testing.assert_array_equal(scene.snapshot().pose, reference.snapshot().pose)
