"""The hand cameras: frames from the true camera pose, the scene's visibility queries against
what the renderer draws, rate, latency, modes, noise and brightness."""

import numpy as np
import pytest
from world_helpers import EDGE, drive, hold, ik_top_down, make_world

from cogbaxter.baxter import layout
from cogbaxter.baxter.records import CameraFrame
from cogbaxter.spatial import ViewStatus
from cogbaxter.vision import Renderer
from cogbaxter.world.cameras import CameraSettings
from cogbaxter.world.human import EventKind, HumanEvent, HumanSettings
from cogbaxter.world.scenario import CalibrationSettings, Stack

PAPER_STACKS = (
    Stack("left_table", "A", position=(0.36, 0.66), yaw=0.3),
    Stack("left_table", "LO", position=(0.45, 0.80), yaw=0.0),
    Stack("left_table", "C", position=(0.46, 0.64), yaw=0.9),
    Stack("right_table", "T", position=(0.40, -0.72), yaw=0.2),
    Stack("shared_table", "B", position=(0.56, 0.10), yaw=0.0),
)
CAMERA = CameraSettings(mode=(640, 400), rate=20.0, noise=0.0)


def sample_points(world):
    """Points on surfaces: every block's top face (centre and four inner points) and a grid
    over every table top, with the id of the body each lies on."""
    points, owners = [], []
    for letter in world.truth.blocks():
        X = world.truth.block_pose(letter)
        for u, v in [(0, 0), (0.015, 0.015), (-0.015, 0.015), (0.015, -0.015), (-0.015, -0.015)]:
            points.append(X[:3, :3] @ np.array([u, v, EDGE / 2]) + X[:3, 3])
            owners.append(letter)
    for table in layout.TABLES.values():
        for x, y in table.grid(0.03, 0.01):
            points.append(np.array([x, y, table.top_centre[2]]))
            owners.append(table.name)
    return np.array(points), owners


def box_at(box_of_pixel, uv, radius=2):
    """The box every pixel within ``radius`` of ``uv`` shows, or None at a silhouette edge
    (anti-aliasing and rounding make edges ambiguous by a pixel)."""
    u, v = round(uv[0]), round(uv[1])
    patch = box_of_pixel[v - radius : v + radius + 1, u - radius : u + radius + 1]
    values = set(patch.ravel().tolist())
    return values.pop() if len(values) == 1 else None


def test_the_scenes_visibility_queries_match_the_rendered_frames():
    """The spatial scene's frustum and occlusion answers for points on every surface,
    checked pixel by pixel against the renderer's face ids, with a hand and the gripper's
    fingers in view (the camera looks along the fingers: grazing lines of sight)."""
    hand = HumanEvent(0.0, EventKind.HAND, arm="left", duration=2.0)
    world = make_world(*PAPER_STACKS, camera=CAMERA, human=HumanSettings(script=(hand,)))
    counts = dict.fromkeys(ViewStatus, 0)
    occluders, mismatches, compared = set(), [], 0
    for seconds in (0.1, 0.9):  # the hand coming in, then over the optical axis
        hold(world, seconds)
        capture = world.truth.last_capture("left")
        assert capture.time == pytest.approx(world.time)
        np.testing.assert_allclose(capture.X_BaseCamera, world.truth.X_BaseCamera("left"))
        model = world.camera_model("left")
        renderer = Renderer(model)
        renderer.render(capture.X_BaseCamera, capture.boxes)
        faces = renderer.face_ids()
        box_of_pixel = np.where(faces >= 0, faces // 6, -1)
        ids = capture.ids
        points, owners = sample_points(world)
        seen = world.truth.visibility_of(points, "left")
        status, occluder = seen.status, seen.occluder
        X_CameraBase = np.linalg.inv(capture.X_BaseCamera)
        p_Camera = points @ X_CameraBase[:3, :3].T + X_CameraBase[:3, 3]
        pixels = model.project(p_Camera)
        for k, code in enumerate(status):
            s = ViewStatus(code)
            uv = pixels[k]
            inside = (
                bool(np.all(np.isfinite(uv)))
                and 3 <= uv[0] <= model.width - 4
                and (3 <= uv[1] <= model.height - 4)
            )
            if s is ViewStatus.OUTSIDE:
                # The query is a pinhole's; the lens bends rays near the border a little.
                near_border = bool(np.all(np.isfinite(uv))) and (
                    -8 <= uv[0] <= model.width + 8 and -8 <= uv[1] <= model.height + 8
                )
                assert not inside or near_border, (owners[k], uv)
                counts[s] += 1
                continue
            if not inside:
                continue
            drawn = box_at(box_of_pixel, uv)
            if drawn is None:
                continue
            counts[s] += 1
            compared += 1
            if (ids[drawn] == owners[k]) != (s is ViewStatus.VISIBLE):
                mismatches.append((owners[k], s.name, ids[drawn], occluder[k], uv.round(1)))
            if s is ViewStatus.OCCLUDED:
                occluders.add(occluder[k])
    assert not mismatches, mismatches
    assert compared > 200
    assert counts[ViewStatus.VISIBLE] > 100
    assert counts[ViewStatus.OCCLUDED] > 20
    assert counts[ViewStatus.OUTSIDE] > 100
    assert {"human_hand_1", "L", "left_gripper_l_finger"} <= occluders


def test_frames_are_rendered_from_the_true_camera_pose():
    world = make_world(
        *PAPER_STACKS, camera=CAMERA, calibration=CalibrationSettings(miss=(0.01, 0.02), seed=4)
    )
    hold(world, 0.2)
    frame = world.frame("left")
    capture = world.truth.last_capture("left")
    arm = world.simulated_arm("left")
    np.testing.assert_allclose(
        capture.X_BaseCamera, arm.camera_chain.fk(world.truth.joints("left"))
    )
    # The model's camera pose (from the encoders) is off by the calibration error.
    X_model = arm.camera_chain.fk(world.truth.encoder_joints("left"))
    assert np.linalg.norm(X_model[:3, 3] - capture.X_BaseCamera[:3, 3]) > 0.005
    same = Renderer(world.camera_model("left")).render(capture.X_BaseCamera, capture.boxes)
    np.testing.assert_array_equal(frame.image, same)
    assert not frame.image.flags.writeable
    assert frame.camera is world.camera_model("left")


def test_frames_arrive_at_the_camera_rate_after_the_latency():
    camera = CameraSettings(mode=(320, 200), rate=10.0, latency=0.1, noise=0.0)
    world = make_world(camera=camera)
    assert world.frame("left") is None  # the first exposure (t = 0) is not delivered yet
    assert not any(isinstance(o, CameraFrame) for o in world.observations("left"))
    sequences = []
    for _ in range(12):
        world.step()
        frame = world.frame("left")
        if frame is None:
            sequences.append(None)
            continue
        assert world.time - frame.capture_time == pytest.approx(0.1, abs=1e-9) or (
            world.time - frame.capture_time == pytest.approx(0.15, abs=1e-9)
        )
        sequences.append(frame.sequence)
    # 20 Hz cycles, 10 Hz frames, 0.1 s late: the frame exposed at 0 arrives at 0.1 s and
    # every frame is sensed for two cycles.
    assert sequences == [None, 0, 0, 1, 1, 2, 2, 3, 3, 4, 4, 5]
    assert world.frame("right").sequence == 5


def test_latency_jitter_delays_frames_but_never_reorders_them():
    camera = CameraSettings(mode=(320, 200), rate=20.0, latency=0.05, latency_jitter=0.1, noise=0.0)
    world = make_world(camera=camera)
    last, ages = -1, []
    for _ in range(80):
        world.step()
        frame = world.frame("left")
        if frame is not None:
            assert frame.sequence >= last
            last = frame.sequence
            ages.append(world.time - frame.capture_time)
    assert min(ages) >= 0.05 - 1e-9
    assert max(ages) <= 0.15 + 0.05 + 1e-9
    assert len(set(np.round(ages, 6))) > 1


@pytest.mark.parametrize(("mode", "color"), [((320, 200), False), ((1280, 800), True)])
def test_camera_modes_and_colour(mode, color):
    world = make_world(camera=CameraSettings(mode=mode, rate=20.0, color=color))
    world.step()
    image = world.frame("right").image
    w, h = mode
    assert image.shape == ((h, w, 3) if color else (h, w))
    assert image.dtype == np.uint8
    assert world.camera_model("right").width == w


def test_sensor_noise_differs_frame_to_frame_and_brightness_scales_the_image():
    noisy = CameraSettings(mode=(320, 200), rate=20.0, noise=3.0)
    world = make_world(*PAPER_STACKS, camera=noisy)
    world.step()
    a = world.frame("left").image.astype(float)
    world.step()
    b = world.frame("left").image.astype(float)
    difference = (a - b)[40:, :]  # below the fingers, where nothing moved
    assert np.std(difference) == pytest.approx(3.0 * np.sqrt(2), rel=0.25)
    dim = make_world(
        *PAPER_STACKS, camera=CameraSettings(mode=(320, 200), rate=20.0, noise=3.0, brightness=0.5)
    )
    dim.step()
    ratio = dim.frame("left").image.mean() / world.frame("left").image.mean()
    assert 0.4 < ratio < 0.65


def test_the_arm_camera_sees_a_block_it_hovers_over():
    world = make_world(*PAPER_STACKS, camera=CAMERA)
    p = world.truth.block_pose("B")[:3, 3]
    drive(world, {"left": ik_top_down(world, "left", (p[0], p[1] + 0.0, p[2] + 0.25))})
    seen = world.truth.visibility_of(p[None] + [0, 0, EDGE / 2], "left")
    assert seen.status[0] == ViewStatus.VISIBLE
    u, v = seen.uv[0]
    image = world.frame("left").image
    # The label's dark ring and light paper: the block's face is far from flat grey.
    patch = image[int(v) - 12 : int(v) + 12, int(u) - 12 : int(u) + 12]
    assert patch.max() - patch.min() > 80


def test_a_kept_frame_never_changes_and_dropped_frames_free_their_buffers():
    world = make_world(*PAPER_STACKS, camera=CameraSettings(mode=(320, 200), rate=20.0, noise=2.0))
    kept = []
    for _ in range(5):
        world.step()
        frame = world.frame("left")
        kept.append((frame, frame.image.copy()))
    for _ in range(20):
        world.step()
    for frame, pixels in kept:
        np.testing.assert_array_equal(frame.image, pixels)
    camera = world.cameras["left"]
    assert len(camera._buffers) >= 5
    kept.clear()
    before = len(camera._buffers)
    for _ in range(20):
        world.step()
    assert len(camera._buffers) == before  # recycled, not grown
