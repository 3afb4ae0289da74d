"""The Spatial node's sensing update on hand-made reports: create, move, delete, permanence,
held blocks, unseen supports, unknown symbols, two cameras."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import pytest
from synthetic_reports import EDGE, HOME_CAMERA, holding, on_table, report, seen

from cogbaxter.baxter.layout import TABLE_TOP_Z
from cogbaxter.nodes.records import ControllerReport, Pick
from cogbaxter.nodes.spatial import MindsEye, SpatialBelief, SpatialConfig
from cogbaxter.nodes.spatial.sensing import sense
from cogbaxter.spatial import GripperState

PERIOD = 0.05


@pytest.fixture(scope="module")
def ws() -> MindsEye:
    return MindsEye(SpatialConfig())


def run(
    ws: MindsEye,
    belief: SpatialBelief,
    reports: Callable[[float], list[ControllerReport]],
    seconds: float,
    t0: float | None = None,
) -> SpatialBelief:
    start = belief.time if t0 is None else t0
    for k in range(1, round(seconds / PERIOD) + 1):
        belief = sense(ws, reports(start + k * PERIOD), belief)
    return belief


def fresh(ws: MindsEye) -> SpatialBelief:
    return SpatialBelief(ws.initial_state())


def test_a_reported_block_is_created_dropped_onto_its_support_and_abstracted(ws) -> None:
    p = on_table("left_table", 0.02, -0.03)
    lifted = (p[0], p[1], p[2] + 0.004)  # the camera's estimate, 4 mm high
    b = run(ws, fresh(ws), lambda t: [report("left", t, (seen("A", lifted, t),))], 0.5)
    assert set(b.poses) == {"A"}
    assert b.poses["A"].position[2] == pytest.approx(TABLE_TOP_Z + EDGE / 2, abs=0.002)
    assert b.facts == {("on_table", "A", "left_table")}


def test_a_block_far_from_its_belief_is_moved_a_near_one_is_not(ws) -> None:
    p = on_table("left_table")
    b = run(ws, fresh(ws), lambda t: [report("left", t, (seen("A", p, t),))], 0.3)
    near = (p[0] + 0.015, p[1], p[2])
    b = run(ws, b, lambda t: [report("left", t, (seen("A", near, t),))], 0.3)
    assert b.poses["A"].position[0] == pytest.approx(p[0], abs=0.003)
    far = (p[0] + 0.08, p[1] - 0.05, p[2])
    b = run(ws, b, lambda t: [report("left", t, (seen("A", far, t),))], 0.3)
    assert b.poses["A"].position[:2] == pytest.approx(far[:2], abs=0.003)


def test_a_block_the_camera_should_see_is_deleted_after_the_persistence_time(ws) -> None:
    p = on_table("left_table")
    b = run(ws, fresh(ws), lambda t: [report("left", t, (seen("A", p, t),))], 0.3)
    gone_at = b.time
    times = []
    for k in range(1, 21):
        t = gone_at + k * PERIOD
        b = sense(ws, [report("left", t)], b)
        if "A" in b.poses:
            times.append(t)
    # Unreported from the first empty frame: deleted once 0.5 s have passed since, not before.
    assert max(times) - (gone_at + PERIOD) == pytest.approx(0.45, abs=1e-6)
    assert "A" not in b.poses and "A" not in b.blocks


def test_a_hand_passing_in_view_deletes_nothing(ws) -> None:
    p = on_table("left_table")
    b = run(ws, fresh(ws), lambda t: [report("left", t, (seen("A", p, t),))], 0.3)
    b = run(ws, b, lambda t: [report("left", t)], 0.35)  # hidden for 0.35 s
    b = run(ws, b, lambda t: [report("left", t, (seen("A", p, t),))], 0.1)
    b = run(ws, b, lambda t: [report("left", t)], 0.35)
    assert "A" in b.poses


def test_object_permanence_out_of_view_and_under_a_block_for_minutes(ws) -> None:
    c = on_table("right_table")
    b0, a = on_table("left_table"), on_table("left_table", level=1)
    b = run(
        ws,
        fresh(ws),
        lambda t: [
            report("left", t, (seen("B", b0, t),)),
            report("right", t, (seen("C", c, t),)),
        ],
        0.3,
    )
    # The right camera now looks at the shared table; A is put on B, hiding B's top.
    away = HOME_CAMERA["right"].copy()
    away[:3, 3] += (0.18, 0.72, 0.0)
    b = run(
        ws,
        b,
        lambda t: [
            report("left", t, (seen("A", a, t),)),
            report("right", t, X_camera=away),
        ],
        120.0,
    )
    assert set(b.poses) == {"A", "B", "C"}
    assert b.facts == {
        ("on", "A", "B"),
        ("on_table", "B", "left_table"),
        ("on_table", "C", "right_table"),
    }


def test_a_held_block_follows_the_gripper_and_a_release_above_a_stack_lands_on_it(ws) -> None:
    a, b0 = on_table("left_table", dx=-0.08), on_table("left_table", dx=0.06)
    blocks = lambda t: (seen("A", a, t), seen("B", b0, t))  # noqa: E731
    belief = run(ws, fresh(ws), lambda t: [report("left", t, blocks(t))], 0.3)
    pick = Pick("left", "A", belief.poses["A"].position, 0.0)
    grasp_tip = (a[0], a[1], a[2] - 0.012)
    belief = sense(
        ws,
        [holding("left", belief.time + PERIOD, grasp_tip, pick)],
        belief,
    )
    assert ("holding", "left", "A") in belief.facts
    above = (b0[0] + 0.004, b0[1], b0[2] + EDGE + 0.02 - 0.012)  # 2 cm above B's top
    belief = run(
        ws,
        belief,
        lambda t: [
            report(
                "left", t, camera=False, fingertip=above, gripper=GripperState.HOLDING, goal=pick
            )
        ],
        0.2,
    )
    assert belief.poses["A"].position[2] == pytest.approx(b0[2] + EDGE + 0.02, abs=0.002)
    belief = run(
        ws,
        belief,
        lambda t: [report("left", t, camera=False, fingertip=above, goal=pick)],
        1.0,
    )
    assert belief.facts == {("on", "A", "B"), ("on_table", "B", "left_table")}
    assert belief.poses["A"].position[2] == pytest.approx(b0[2] + EDGE, abs=0.003)


def test_an_unseen_support_is_inferred_as_a_hidden_block(ws) -> None:
    a = on_table("left_table", level=1)
    b = run(ws, fresh(ws), lambda t: [report("left", t, (seen("A", a, t),))], 1.0)
    hidden = [k for k, r in b.blocks.items() if r.hidden]
    assert len(hidden) == 1
    h = hidden[0]
    assert b.poses["A"].position[2] == pytest.approx(a[2], abs=0.003)  # it did not fall
    assert b.facts == {("on_obstacle", "A", h), ("obstacle", h, "left_table")}
    # Seen at last (A lifted away by someone): B takes the hidden block's place.
    b = run(ws, b, lambda t: [report("left", t, (seen("B", on_table("left_table"), t),))], 1.0)
    assert set(b.poses) == {"B"}


def test_a_block_over_an_unexplained_gap_is_pinned(ws) -> None:
    p = on_table("left_table")
    floating = (p[0], p[1], p[2] + 0.025)
    b = run(ws, fresh(ws), lambda t: [report("left", t, (seen("A", floating, t),))], 2.0)
    assert b.blocks["A"].pin is not None
    assert b.poses["A"].position[2] == pytest.approx(floating[2], abs=0.003)
    assert not any(r.hidden for r in b.blocks.values())


def test_unknown_symbols_become_one_obstacle_each(ws) -> None:
    p = on_table("left_table", dx=0.05)
    q = on_table("left_table", dx=-0.08)

    def reports(t: float) -> list[ControllerReport]:
        jitter = 0.01 if round(t / PERIOD) % 2 else 0.0
        return [
            report(
                "left",
                t,
                (
                    seen("?3", (p[0] + jitter, p[1], p[2]), t, known=False),
                    seen("?4", q, t, known=False),
                ),
            )
        ]

    b = run(ws, fresh(ws), reports, 1.0)
    obstacles = sorted(f for f in b.facts if f[0] == "obstacle")
    assert len(obstacles) == 2 and all(f[2] == "left_table" for f in obstacles)
    assert all(not r.known for r in b.blocks.values()) and len(b.blocks) == 2


def test_two_cameras_with_different_biases_are_fused_without_oscillating(ws) -> None:
    p = on_table("shared_table")
    q = (p[0] + 0.03, p[1] - 0.02, p[2])  # the right camera's bias: 3.6 cm off
    left_view, right_view = HOME_CAMERA["left"].copy(), HOME_CAMERA["right"].copy()
    left_view[:3, 3] += (0.18, -0.72, 0.0)
    right_view[:3, 3] += (0.18, 0.72, 0.0)

    def reports(t: float) -> list[ControllerReport]:
        return [
            report("left", t, (seen("C", p, t),), X_camera=left_view),
            report("right", t, (seen("C", q, t),), X_camera=right_view),
        ]

    b = fresh(ws)
    track = []
    for k in range(1, 101):
        b = sense(ws, reports(k * PERIOD), b)
        track.append(b.poses["C"].position)
    steps = np.linalg.norm(np.diff(np.array(track), axis=0), axis=1)
    assert set(b.poses) == {"C"}
    assert int(np.sum(steps > 0.01)) == 0


def test_a_belief_kept_from_earlier_is_a_value_its_scene_comes_back(ws) -> None:
    p = on_table("left_table")
    earlier = run(ws, fresh(ws), lambda t: [report("left", t, (seen("A", p, t),))], 0.3)
    far = (p[0] + 0.1, p[1], p[2])
    later = run(ws, earlier, lambda t: [report("left", t, (seen("A", far, t),))], 0.3)
    assert later.poses["A"].position[0] == pytest.approx(far[0], abs=0.003)
    # Updating the earlier belief again starts from its own scene, not the later one's.
    again = sense(ws, [report("left", earlier.time + PERIOD, (seen("A", p, 0.0),))], earlier)
    assert again.poses["A"].position[0] == pytest.approx(p[0], abs=0.003)
    assert earlier.poses["A"].position[0] == pytest.approx(p[0], abs=0.003)


def test_an_unknown_symbol_seen_by_both_cameras_is_one_obstacle(ws) -> None:
    p = on_table("shared_table")
    q = (p[0] + 0.04, p[1] - 0.02, p[2])  # 4.5 cm apart: beyond the one-camera radius
    r = (p[0] - 0.09, p[1], p[2])  # a second unknown block beside it
    left_view, right_view = HOME_CAMERA["left"].copy(), HOME_CAMERA["right"].copy()
    left_view[:3, 3] += (0.18, -0.72, 0.0)
    right_view[:3, 3] += (0.18, 0.72, 0.0)

    def reports(t: float) -> list[ControllerReport]:
        return [
            report(
                "left",
                t,
                (seen("?1", p, t, known=False), seen("?2", r, t, known=False)),
                X_camera=left_view,
            ),
            report(
                "right",
                t,
                (seen("?7", q, t, known=False), seen("?8", r2, t, known=False)),
                X_camera=right_view,
            ),
        ]

    r2 = (r[0] + 0.04, r[1] - 0.02, r[2])
    b = run(ws, fresh(ws), reports, 1.0)
    ids = set(b.blocks)
    b = run(ws, b, reports, 2.0)
    assert set(b.blocks) == ids and len(ids) == 2  # never deleted, never duplicated
    assert sorted(f[0] for f in b.facts) == ["obstacle", "obstacle"]


def test_a_blank_view_is_no_evidence_until_it_has_lasted_the_blind_limit(ws) -> None:
    a, c = on_table("left_table", dx=-0.06), on_table("left_table", dx=0.06)
    b = run(ws, fresh(ws), lambda t: [report("left", t, (seen("A", a, t), seen("C", c, t)))], 0.3)
    start = b.time
    b = run(ws, b, lambda t: [report("left", t)], 2.9)  # a hand over the lens for 2.9 s
    assert set(b.poses) == {"A", "C"}
    b = run(ws, b, lambda t: [report("left", t)], 0.75)  # still nothing: both were taken
    assert set(b.poses) == set()
    assert b.time - start == pytest.approx(3.65)


def test_a_block_deleted_under_a_pausing_hand_is_recalled_when_something_stands_on_it(ws) -> None:
    p = on_table("left_table")
    b = run(ws, fresh(ws), lambda t: [report("left", t, (seen("L", p, t),))], 0.3)
    b = run(ws, b, lambda t: [report("left", t)], 0.8)  # a hand pauses over L: deleted
    assert "L" not in b.poses
    top = (p[0], p[1], p[2] + EDGE)
    b = run(ws, b, lambda t: [report("left", t, (seen("T", top, t),))], 0.5)  # T put on it
    assert b.facts == {("on", "T", "L"), ("on_table", "L", "left_table")}
    assert b.blocks["L"].hidden  # inferred, not seen: a sighting elsewhere moves it
