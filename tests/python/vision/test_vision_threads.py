"""Vision objects used from several Python threads: serialised or shared, never corrupted.

Each test holds a reproducer of a failure the bindings once had: a detector or renderer shared
between threads crashed or drew wrong frames, and a renderer read the caller's scene arrays
again after checking them, so a thread changing them meanwhile crashed it. Every result is
compared with the same call made by one thread alone (the oracle).
"""

from __future__ import annotations

import threading
import time
from collections.abc import Callable

import numpy as np
from conftest import down_camera, on_table, table_scene

from cogbaxter import vision

SECONDS = 0.6  # each hammering loop; the old failures showed within a few hundred frames


def letters_scene(letters: str) -> vision.BoxScene:
    builder = table_scene()
    for i, letter in enumerate(letters):
        builder.add_block(
            letter, on_table(0.68 + 0.07 * (i % 3), -0.05 + 0.1 * (i // 3), yaw=0.2 * i)
        )
    return builder.build()


def run_threads(workers: list[Callable[[], None]]) -> None:
    errors: list[BaseException] = []

    def guarded(work: Callable[[], None]) -> None:
        try:
            work()
        except BaseException as e:  # reported below, in the test's thread
            errors.append(e)

    threads = [threading.Thread(target=guarded, args=(w,)) for w in workers]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    if errors:
        raise errors[0]


def frames(renderer: vision.Renderer) -> list[np.ndarray]:
    scenes = [letters_scene("ABC"), letters_scene("LTO"), letters_scene("CAB")]
    return [renderer.render(down_camera(y=0.01 * i), s).copy() for i, s in enumerate(scenes)]


def summary(detections: list[vision.Detection]) -> list[tuple[str | None, tuple[float, ...]]]:
    return [(d.letter, tuple(np.round(d.p_CameraBlock, 9))) for d in detections]


def test_one_detector_shared_by_threads_gives_each_thread_its_own_answer(
    renderer: vision.Renderer, camera: vision.CameraModel
) -> None:
    images = frames(renderer)
    shared = vision.Detector(camera)
    expected = [summary(vision.Detector(camera).detect(image)) for image in images]
    assert all(expected)
    deadline = time.monotonic() + SECONDS

    def work(k: int) -> Callable[[], None]:
        def loop() -> None:
            while time.monotonic() < deadline:
                assert summary(shared.detect(images[k])) == expected[k]
                counts, _ = shared.statistics()
                assert counts["candidates"] >= 0

        return loop

    run_threads([work(k) for k in range(3)])


def test_detectors_over_one_model_run_in_parallel_with_the_same_answers(
    renderer: vision.Renderer, camera: vision.CameraModel
) -> None:
    images = frames(renderer)
    model = vision.DetectorModel(camera)
    expected = [summary(model.detector().detect(image)) for image in images]
    deadline = time.monotonic() + SECONDS

    def work(k: int) -> Callable[[], None]:
        detector = model.detector()

        def loop() -> None:
            while time.monotonic() < deadline:
                assert summary(detector.detect(images[k])) == expected[k]

        return loop

    run_threads([work(k) for k in range(3)])
    assert model.detector().model is model


def test_one_renderer_shared_by_threads_draws_every_frame_right(
    camera: vision.CameraModel,
) -> None:
    shared = vision.Renderer(camera)
    scenes = [letters_scene("ABC"), letters_scene("LTO")]
    poses = [down_camera(), down_camera(y=0.03)]
    expected = [
        vision.Renderer(camera).render(p, s).copy() for p, s in zip(poses, scenes, strict=True)
    ]
    deadline = time.monotonic() + SECONDS

    def work(k: int) -> Callable[[], None]:
        def loop() -> None:
            while time.monotonic() < deadline:
                assert np.array_equal(shared.render(poses[k], scenes[k]), expected[k])
                assert shared.face_ids().shape == expected[k].shape

        return loop

    run_threads([work(k) for k in range(2)])


def test_scene_arrays_changed_by_another_thread_during_a_render_are_never_half_read(
    camera: vision.CameraModel,
) -> None:
    # Another thread flips the glyph on a block's top face between two drawable letters and an
    # undrawable code point, and the block's kind between valid and invalid values, as fast as
    # it can (single-element stores: numpy may release the GIL inside larger assignments, which
    # would make a mixed but valid state). Each frame must be the frame of one consistent
    # state, or a clean ValueError for a state with a bad value.
    renderer = vision.Renderer(camera)
    scene = letters_scene("A")
    block, top = 1, int(vision.Face.PLUS_Z)
    X = down_camera()
    good = {}
    for letter in "AB":
        scene.glyphs[block, top] = ord(letter)
        good[letter] = renderer.render(X, scene).copy()
    assert not np.array_equal(good["A"], good["B"])
    states: list[Callable[[], None]] = [
        lambda: scene.glyphs.__setitem__((block, top), ord("A")),
        lambda: scene.glyphs.__setitem__((block, top), ord("B")),
        lambda: scene.glyphs.__setitem__((block, top), 0x7FFFFFFF),
        lambda: scene.kind.__setitem__(block, 99),
        lambda: scene.kind.__setitem__(block, int(vision.BoxKind.BLOCK)),
        lambda: scene.glyphs.__setitem__((block, top), ord("A")),
    ]
    stop = threading.Event()
    rendered = {"frames": 0, "refused": 0}

    def mutate() -> None:
        i = 0
        while not stop.is_set():
            states[i % len(states)]()
            i += 1

    def draw() -> None:
        deadline = time.monotonic() + 2 * SECONDS
        try:
            while time.monotonic() < deadline:
                try:
                    frame = renderer.render(X, scene)
                except ValueError as e:
                    assert "glyphs[" in str(e) or "kind[" in str(e)
                    rendered["refused"] += 1
                    continue
                assert any(np.array_equal(frame, g) for g in good.values())
                rendered["frames"] += 1
        finally:
            stop.set()

    run_threads([mutate, draw])
    assert rendered["frames"] > 0
