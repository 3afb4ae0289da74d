"""The human: every kind of event has its intended effect, impossible ones are skipped and
logged, blocks are never put into another body, and random behaviour is seeded."""

import numpy as np
import pytest
from world_helpers import CHEAP_CAMERA, EDGE, TABLE_TOP, drive, hold, ik_top_down, make_world

from cogbaxter.baxter.placement import box_overlaps
from cogbaxter.baxter.records import GripperCommand, JointTargets
from cogbaxter.spatial import BodyKind, ViewStatus
from cogbaxter.world.cameras import CameraSettings
from cogbaxter.world.human import EventKind, HumanEvent, HumanSettings
from cogbaxter.world.scenario import Stack

STACKS = (
    Stack("right_table", "AB", position=(0.40, -0.70), yaw=0.0),
    Stack("shared_table", "C", position=(0.58, 0.05), yaw=0.3),
    Stack("left_table", "D", position=(0.40, 0.70), yaw=0.0),
)


def scripted(*events, stacks=STACKS, camera=CHEAP_CAMERA, **settings):
    return make_world(*stacks, camera=camera, human=HumanSettings(script=events, **settings))


def applied(world, kind):
    return [e for e in world.truth.events if e.kind is kind and e.applied]


def test_put_helps_a_block_onto_a_stack_and_onto_a_table_spot():
    world = scripted(
        HumanEvent(0.5, EventKind.PUT, block="C", onto="D"),
        HumanEvent(1.0, EventKind.PUT, block="A", onto="shared_table", position=(0.55, -0.1)),
    )
    hold(world, 2.5)
    assert world.truth.supports()["C"] == "D"
    assert world.truth.supports()["A"] == "shared_table"
    np.testing.assert_allclose(world.truth.block_pose("A")[:2, 3], (0.55, -0.1), atol=0.003)
    assert [e.details for e in applied(world, EventKind.PUT)] == [
        "put C on D",
        "put A on shared_table",
    ]


def test_a_random_put_with_goals_brings_the_next_block_of_a_tower():
    world = make_world(
        Stack("right_table", "B", position=(0.40, -0.70)),
        Stack("left_table", "A", position=(0.40, 0.70)),
        Stack("shared_table", "L", position=(0.58, 0.0)),
        camera=CHEAP_CAMERA,
        human=HumanSettings(rates={EventKind.PUT: 2.0}, goals=(("LAB", "right_table"),), seed=3),
    )
    hold(world, 5.0)
    puts = applied(world, EventKind.PUT)
    assert [e.block for e in puts] == ["A", "L"]
    assert world.truth.piles()["right_table"] == ["LAB"]
    # Once the tower stands, a helpful human has nothing left to do.
    later = [e for e in world.truth.events if e.time > puts[-1].time]
    assert later and all(not e.applied for e in later)


def test_take_removes_the_top_of_a_tower_to_a_table():
    world = scripted(HumanEvent(0.5, EventKind.TAKE, onto="left_table"))
    hold(world, 1.5)
    (entry,) = applied(world, EventKind.TAKE)
    assert entry.block == "A"
    assert world.truth.supports()["A"] == "left_table"
    assert world.truth.supports()["B"] == "right_table"
    assert "A" not in world.truth.supports().values()


def test_move_puts_a_block_elsewhere():
    world = scripted(HumanEvent(0.5, EventKind.MOVE, block="D", onto="A"))
    hold(world, 1.5)
    assert world.truth.piles()["right_table"] == ["DAB"]
    assert "left_table" not in world.truth.piles()


def test_remove_and_add_including_a_letter_outside_the_alphabet():
    world = scripted(
        HumanEvent(0.5, EventKind.REMOVE, block="C"),
        HumanEvent(1.0, EventKind.ADD, block="X", onto="shared_table", position=(0.58, 0.0)),
        HumanEvent(1.5, EventKind.ADD, block="Q", onto="X"),
        camera=CameraSettings(mode=(640, 400), rate=20.0, noise=0.0),
    )
    hold(world, 2.5)
    assert "C" not in world.truth.blocks()
    assert world.truth.piles()["shared_table"] == ["QX"]
    # The home camera of neither arm covers the shared table; look from above it.
    drive(world, {"left": ik_top_down(world, "left", (0.58, 0.08, 0.15))})
    top = world.truth.block_pose("Q")[:3, 3] + [0, 0, EDGE / 2]
    assert world.truth.visibility_of(top[None], "left").status[0] == ViewStatus.VISIBLE


def test_a_hand_passes_in_front_of_the_camera_for_a_while_without_moving_anything():
    world = scripted(HumanEvent(0.5, EventKind.HAND, arm="right", duration=1.0))
    before = world.truth.block_positions()
    table_points = np.array(
        [[0.40 + dx, -0.725 + dy, TABLE_TOP] for dx in (-0.05, 0, 0.05) for dy in (-0.05, 0, 0.05)]
    )
    hidden = []
    for _ in range(round(2.0 / world.cycle_period)):
        world.step()
        hands = [
            b
            for b, k in zip(world.scene.snapshot().ids, world.scene.snapshot().kind, strict=True)
            if k == BodyKind.HAND
        ]
        seen = world.truth.visibility_of(table_points, "right")
        by_hand = sum(o.startswith("human_hand") for o in seen.occluder)
        hidden.append((world.time, len(hands), by_hand))
    during = [h for t, n, h in hidden if 0.8 <= t <= 1.2]
    assert all(n == 1 for t, n, _ in hidden if 0.55 <= t < 1.5)
    assert all(n == 0 for t, n, _ in hidden if t >= 1.5)
    assert min(during) == len(table_points)  # over the optical axis: the table's centre hidden
    assert all(h == 0 for t, _, h in hidden if t < 0.5 or t >= 1.5)
    for letter, p in world.truth.block_positions().items():
        np.testing.assert_allclose(p, before[letter], atol=1e-3)
    (entry,) = applied(world, EventKind.HAND)
    assert "right camera" in entry.details


def test_dim_lowers_the_brightness_for_a_while():
    world = scripted(
        HumanEvent(0.5, EventKind.DIM, brightness=0.4, duration=1.0),
        camera=CameraSettings(mode=(320, 200), rate=20.0, noise=0.0),
    )
    means = []
    for _ in range(40):
        world.step()
        means.append(
            (
                world.time,
                world.frame("left").image.mean(),
                world.truth.last_capture("left").brightness,
            )
        )
    normal = [m for t, m, _ in means if t < 0.5]
    dim = [m for t, m, b in means if 0.5 <= t < 1.5]
    after = [m for t, m, _ in means if t >= 1.5]
    assert all(b == pytest.approx(0.4) for t, _, b in means if 0.5 <= t < 1.5)
    assert max(dim) < 0.55 * min(normal)
    assert min(after) == pytest.approx(max(normal), rel=0.02)


def grasp_d(world):
    p = world.truth.block_pose("D")[:3, 3]
    drive(world, {"left": ik_top_down(world, "left", (p[0], p[1], -0.05))})
    drive(world, {"left": ik_top_down(world, "left", (p[0], p[1], TABLE_TOP + 0.012))})
    q = world.truth.target("left")
    hold(world, 0.6, [JointTargets.of("left", q), GripperCommand("left", True)])
    assert world.truth.gripper("left").held == "D"
    return q


def test_events_that_cannot_apply_are_skipped_and_logged():
    world = scripted(
        HumanEvent(0.2, EventKind.MOVE, block="B", onto="shared_table"),  # A is on B
        HumanEvent(0.3, EventKind.PUT, block="C", onto="B"),  # B is not clear
        HumanEvent(0.4, EventKind.ADD, block="C", onto="left_table"),  # C exists
        HumanEvent(0.5, EventKind.REMOVE, block="Z"),  # no Z
        HumanEvent(0.6, EventKind.PUT, block="C", onto="C"),  # onto itself
        HumanEvent(0.7, EventKind.TAKE, block="C"),  # C is on a table, not a tower
        HumanEvent(0.8, EventKind.ADD, block="q", onto="left_table"),  # not a block's name
        HumanEvent(0.9, EventKind.MOVE, block="C", onto="left_table", position=(0.9, 0.7)),
        HumanEvent(5.0, EventKind.REMOVE, block="D"),  # held by the left gripper by then
        HumanEvent(5.1, EventKind.PUT, block="C", onto="D"),  # in the gripper: no
    )
    hold(world, 1.0)
    grasp_d(world)
    hold(
        world,
        5.5 - world.time,
        [JointTargets.of("left", world.truth.target("left")), GripperCommand("left", True)],
    )
    skipped = [(e.kind, e.details) for e in world.truth.events if not e.applied]
    assert skipped == [
        (EventKind.MOVE, "skipped: A is on B"),
        (EventKind.PUT, "skipped: B is not clear"),
        (EventKind.ADD, "skipped: there is a block C already"),
        (EventKind.REMOVE, "skipped: there is no block Z"),
        (EventKind.PUT, "skipped: cannot put C on itself"),
        (EventKind.TAKE, "skipped: C is not on a tower"),
        (EventKind.ADD, "skipped: a block is named by one capital letter, not 'q'"),
        (EventKind.MOVE, "skipped: (0.9, 0.7) is not on left_table"),
        (EventKind.REMOVE, "skipped: D is held by the left gripper"),
        (EventKind.PUT, "skipped: D is held by the left gripper"),
    ]
    assert world.truth.gripper("left").held == "D"
    assert all(e.scripted for e in world.truth.events)


def test_a_spot_taken_by_a_gripper_is_not_used():
    world = scripted(
        HumanEvent(5.0, EventKind.PUT, block="C", onto="left_table", position=(0.40, 0.70))
    )
    world.truth.scene.remove("D")
    drive(world, {"left": ik_top_down(world, "left", (0.40, 0.70, TABLE_TOP + 0.03))})
    hold(world, 5.2 - world.time, [JointTargets.of("left", world.truth.target("left"))])
    (entry,) = world.truth.events
    assert not entry.applied and entry.details == "skipped: no free space there"


def overlapping_pairs(world, shrink=0.002):
    snapshot = world.scene.snapshot()
    ids = list(snapshot.ids)
    blocks = [i for i, k in enumerate(snapshot.kind) if k == BodyKind.BLOCK]
    pairs = []
    for i in blocks:
        others = [j for j in range(len(ids)) if j != i and snapshot.kind[j] != BodyKind.HAND]
        size = snapshot.size[i] - shrink
        hit = box_overlaps(
            snapshot.pose[i],
            size,
            snapshot.pose[others],
            np.maximum(snapshot.size[others] - shrink, 1e-4),
        )
        pairs += [(ids[i], ids[others[k]]) for k in np.nonzero(hit)[0]]
    return pairs


def test_a_busy_random_human_never_puts_a_block_into_another_body():
    rates = dict.fromkeys(EventKind, 0.4)
    rates.update({EventKind.REMOVE: 0.1, EventKind.ADD: 0.3, EventKind.TAKE: 0.8})
    world = make_world(
        *STACKS,
        Stack("left_table", "EF", position=(0.45, 0.80)),
        Stack("shared_table", "GH", position=(0.52, -0.1)),
        camera=CHEAP_CAMERA,
        human=HumanSettings(rates=rates, seed=11, add_letters="XYZ"),
    )
    targets = [ik_top_down(world, "left", (0.40, 0.70, TABLE_TOP + h)) for h in (0.05, 0.25)]
    for k in range(16):
        # The left arm keeps going down to its table and up, so spots there come and go.
        hold(world, 0.5, [JointTargets.of("left", targets[k % 2])])
        pairs = [p for p in overlapping_pairs(world) if "left_gripper" not in p[1]]
        assert not pairs, (world.time, pairs, world.truth.events[-3:])
    kinds = {e.kind for e in world.truth.events if e.applied}
    assert kinds == set(EventKind), kinds
    assert not any(e.scripted for e in world.truth.events)
    assert all(e.time <= world.time for e in world.truth.events)


def test_the_random_human_is_seeded():
    def run(seed):
        world = make_world(
            *STACKS,
            camera=CHEAP_CAMERA,
            human=HumanSettings(rates=dict.fromkeys(EventKind, 0.5), seed=seed),
        )
        hold(world, 4.0)
        return [(round(e.time, 6), e.kind, e.details) for e in world.truth.events]

    first = run(5)
    assert run(5) == first
    assert run(6) != first
    assert 6 <= len(first) <= 30  # 3.5 events/s over 4 s, Poisson


def test_random_events_stop_at_until():
    world = make_world(
        *STACKS,
        camera=CHEAP_CAMERA,
        human=HumanSettings(rates={EventKind.HAND: 5.0}, until=1.0, seed=2),
    )
    hold(world, 3.0)
    times = [e.time for e in world.truth.events]
    assert times and max(times) <= 1.0 + world.cycle_period
