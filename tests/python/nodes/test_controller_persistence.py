"""Visual persistence (the paper's Section 4, "Results"): what passes in front of the camera
for a moment changes nothing; what stays changed for four frames does."""

import math

import numpy as np
import pytest
from controller_helpers import LEFT_BLOCKS, Run, make_world, names

from cogbaxter.baxter.records import ArmReading
from cogbaxter.nodes.controller import FULL, Sighting, Track, reported, update_tracks
from cogbaxter.nodes.controller.perception import joints_at
from cogbaxter.spatial import GripperState
from cogbaxter.world.human import EventKind, HumanEvent


def sighting(letter, x, y=0.0, yaw=0.0):
    return Sighting(letter, (x, y, -0.13), yaw, (0.0, 0.0, 0.4))


def test_a_new_block_reaches_full_persistence_on_its_fourth_frame_and_fades_one_per_frame():
    tracks, next_id = (), 1
    for k in range(1, 6):
        tracks, next_id = update_tracks(tracks, (sighting("A", 0.5),), 0.05 * k, next_id)
        assert tracks[0].p == min(k, FULL)
        assert [b.name for b in reported(tracks)] == (["A"] if k >= FULL else [])
    for k in range(3, -1, -1):
        tracks, next_id = update_tracks(tracks, (), 1.0, next_id)
        assert [t.p for t in tracks] == ([k] if k else [])
    assert tracks == ()


def test_disturbed_frames_lower_nothing_but_still_raise_what_they_show():
    tracks = (
        Track("A", True, (0.5, 0.0, -0.13), 0.0, 4, 0.0),
        Track("B", True, (0.6, 0.0, -0.13), 0.0, 2, 0.0),
    )
    after, _ = update_tracks(tracks, (sighting("B", 0.6),), 0.05, 1, disturbed=True)
    assert [(t.name, t.p) for t in after] == [("A", 4), ("B", 3)]


def test_unknown_symbols_get_ids_matched_by_position_and_a_far_sighting_starts_a_new_track():
    tracks, next_id = update_tracks((), (sighting(None, 0.5), sighting(None, 0.7)), 0.0, 1)
    assert sorted(t.name for t in tracks) == ["?1", "?2"]
    # Each unknown block keeps its id when seen again a few millimetres away.
    tracks, next_id = update_tracks(
        tracks, (sighting(None, 0.703), sighting(None, 0.498)), 0.05, next_id
    )
    by_x = {round(t.position[0], 1): t for t in tracks}
    assert (by_x[0.5].name, by_x[0.5].p) == ("?1", 2)
    assert (by_x[0.7].name, by_x[0.7].p) == ("?2", 2)
    # A letter seen 10 cm from its track: a second track; the first fades.
    a = Track("A", True, (0.5, 0.0, -0.13), 0.0, 4, 0.0)
    tracks, _ = update_tracks((a,), (sighting("A", 0.6),), 1.0, 3)
    assert sorted((t.position[0], t.p) for t in tracks) == [(0.5, 3), (0.6, 1)]


def test_joints_at_a_capture_time_are_interpolated_between_readings():
    def reading(t, q):
        return ArmReading("left", t, (q,) * 7, GripperState.OPEN, (0.0, 0.0, 0.0))

    history = (reading(0.0, 0.0), reading(0.05, 1.0), reading(0.10, 3.0))
    assert joints_at(history, 0.075) == pytest.approx((2.0,) * 7)
    assert joints_at(history, -1.0) == (0.0,) * 7
    assert joints_at(history, 5.0) == (3.0,) * 7
    with pytest.raises(ValueError, match="no readings"):
        joints_at((), 0.0)


def settled(run: Run, seconds: float = 1.0) -> set[str]:
    run.until(run.world.time + seconds)
    return names(run.report())


def test_a_hand_passing_for_half_a_second_removes_nothing():
    hand = HumanEvent(1.5, EventKind.HAND, arm="left", duration=0.5)
    run = Run(make_world(*LEFT_BLOCKS, events=(hand,)))
    assert settled(run, 1.5) == {"A", "B", "C"}
    sets, seen = [], []

    def record(r):
        sets.append(names(r.report()))
        seen.append(len(r.controller().view.sightings))

    run.until(3.0, record)
    assert all(s == {"A", "B", "C"} for s in sets), sets
    assert min(seen) == 0  # the hand did hide every block, for some frames
    assert sum(1 for s in seen if s < 3) >= 5


def frames_after(run: Run, t0: float) -> int:
    view = run.controller().view
    return 0 if view is None else max(0, math.floor((view.capture_time - t0) * 20 + 1e-6) + 1)


def test_a_block_put_in_view_enters_on_its_fourth_frame():
    t0 = 1.5
    add = HumanEvent(t0, EventKind.ADD, block="L", onto="left_table", position=(0.34, 0.83))
    run = Run(make_world(*LEFT_BLOCKS, events=(add,)))
    assert settled(run, 1.5) == {"A", "B", "C"}
    entered = None
    while entered is None and run.world.time < 3.0:
        run.step()
        if "L" in names(run.report()):
            entered = frames_after(run, t0)
    assert entered == 4
    truth = run.world.truth.block_pose("L")[:3, 3]
    seen = next(b for b in run.report().blocks if b.name == "L")
    assert np.linalg.norm(np.array(seen.position) - truth) < 0.03


def test_a_block_taken_away_in_view_leaves_within_four_frames():
    t0 = 1.5
    remove = HumanEvent(t0, EventKind.REMOVE, block="B")
    run = Run(make_world(*LEFT_BLOCKS, events=(remove,)))
    assert settled(run, 1.5) == {"A", "B", "C"}
    left = None
    while left is None and run.world.time < 3.0:
        run.step()
        if "B" not in names(run.report()):
            left = frames_after(run, t0)
    assert left is not None and 1 <= left <= 4
    assert settled(run) == {"A", "C"}


def test_a_person_stacking_a_block_in_view_changes_nothing_until_the_view_is_stable():
    """The person's arm passes in front of the camera while A goes onto B."""
    hand = HumanEvent(1.45, EventKind.HAND, arm="left", duration=0.5)
    put = HumanEvent(1.6, EventKind.PUT, block="A", onto="B")
    run = Run(make_world(*LEFT_BLOCKS, events=(hand, put)))
    assert settled(run, 1.45) == {"A", "B", "C"}
    before = {b.name: b.position for b in run.report().blocks}
    during, hidden = [], []

    def record(r):
        during.append({b.name: b.position for b in r.report().blocks})
        hidden.append(len(r.controller().view.sightings) < 3)

    run.until(1.95, record)
    assert sum(hidden) >= 4  # the person's arm hid the blocks for a while
    for seen in during:
        assert seen.keys() == before.keys()
        assert all(math.dist(seen[n], before[n]) < 0.005 for n in seen)
    assert run.world.truth.supports()["A"] == "B"
    after = settled(run, 1.0)
    seen = {b.name: b.position for b in run.report().blocks}
    assert "A" in after and "C" in after
    truth_b = run.world.truth.block_pose("B")[:3, 3]
    assert seen["A"][2] == pytest.approx(truth_b[2] + 0.05, abs=0.01)
    assert math.dist(seen["A"][:2], truth_b[:2]) < 0.03
