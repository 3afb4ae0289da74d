"""Stacking, grasping and effort through the Python binding (mirrors tests/cpp/spatial)."""

import numpy as np
import pytest
from spatial_helpers import (
    BLOCK,
    GRASP_HEIGHT,
    HOVER,
    add_tower,
    at,
    move_gripper,
    pick,
    seconds,
    table_scene,
    top_down,
)

from cogbaxter.spatial import GripperState


@pytest.mark.parametrize("mass", [0.1, 0.5])
def test_six_block_tower_stands_a_minute(mass):
    """Mirrors Scene.SixBlockTowerStandsSixtySecondsWithinOneCentimetre."""
    scene = table_scene()
    add_tower(scene, "ABCDEF", 0.1, -0.1, mass)
    start = {b: scene.pose(b)[:3, 3].copy() for b in scene.block_ids()}
    drift = 0.0
    for _ in range(60):
        scene.step(seconds(scene, 1.0))
        drift = max(drift, *(np.linalg.norm(scene.pose(b)[:3, 3] - p) for b, p in start.items()))
    assert drift < 0.01
    assert not any(scene.is_awake(b) for b in scene.block_ids())
    assert scene.time == pytest.approx(60.0)


def test_tower_supports_chain_down_to_the_table():
    """Mirrors Scene.TowerReportsWhatRestsOnWhat."""
    scene = table_scene()
    add_tower(scene, "ABC", 0, 0)
    scene.step(seconds(scene, 1.0))
    on = {s.upper: s.lower for s in scene.supports()}
    assert on == {"A": "table", "B": "A", "C": "B"}
    assert all(s.normal[2] > 0.95 for s in scene.supports())


def test_dropped_block_lands_and_settles():
    """Mirrors Scene.DroppedBlockLandsAndSettlesUpright."""
    scene = table_scene()
    scene.add_block("A", at(0.2, 0.1, 0.3, yaw=0.4))
    scene.step(seconds(scene, 4.0))
    X = scene.pose("A")
    assert X[2, 3] == pytest.approx(BLOCK / 2, abs=1e-3)
    assert X[2, 2] > 0.999
    assert not scene.is_awake("A")


def test_aligned_grasp_lifts_the_block():
    """Mirrors GripperTest.AlignedGraspHoldsAndLifts."""
    scene = table_scene()
    scene.add_block("A", at(0.3, 0, BLOCK / 2))
    scene.step(seconds(scene, 0.5))
    pick(scene, 0.3, 0.0)
    reading = scene.gripper("left")
    assert reading.state == GripperState.HOLDING
    assert reading.held == "A"
    assert reading.gap == pytest.approx(BLOCK, abs=1e-3)
    assert scene.pose("A")[2, 3] == pytest.approx(HOVER + BLOCK / 2 - GRASP_HEIGHT, abs=3e-3)


def test_two_centimetres_off_grasps_nothing():
    """Mirrors GripperTest.TwoCentimetresOffAlongTheClosingAxisGraspsNothing."""
    scene = table_scene()
    scene.add_block("A", at(0.3, 0, BLOCK / 2))
    scene.step(seconds(scene, 0.5))
    pick(scene, 0.3, 0.02)
    reading = scene.gripper("left")
    assert reading.state != GripperState.HOLDING
    assert reading.held is None
    scene.step(seconds(scene, 2.0))
    assert scene.pose("A")[2, 3] < BLOCK


def test_opening_releases_the_block_onto_the_table():
    """Mirrors GripperTest.OpeningReleasesTheBlockToFallAndSettle."""
    scene = table_scene()
    scene.add_block("A", at(0.3, 0, BLOCK / 2))
    scene.step(seconds(scene, 0.5))
    pick(scene, 0.3, 0.0)
    move_gripper(scene, "left", top_down(0.0, 0.0, 0.12), 0.8)
    scene.step(seconds(scene, 0.5))
    scene.command_gripper("left", close=False)
    scene.step(seconds(scene, 3.0))
    assert scene.gripper("left").state == GripperState.OPEN
    assert scene.pose("A")[:3, 3] == pytest.approx([0.0, 0.0, BLOCK / 2], abs=0.01)
    assert [(s.upper, s.lower) for s in scene.supports()] == [("A", "table")]


def test_effort_is_zero_in_free_air_and_rises_on_contact():
    """Mirrors GripperTest.EffortIsZeroInFreeAirAndRisesOnContact."""
    scene = table_scene()
    scene.add_block("A", at(0.3, 0, BLOCK / 2))
    scene.step(seconds(scene, 0.5))
    pick(scene, 0.3, 0.0)
    scene.step(seconds(scene, 0.2))
    effort = scene.gripper("left").effort
    assert effort.shape == (3,)
    assert np.linalg.norm(effort) < 0.05
    readings = []
    for z in np.arange(0.03, GRASP_HEIGHT - 0.005, -0.002):
        move_gripper(scene, "left", top_down(0.3, 0, z), 0.05)
        readings.append((z, scene.gripper("left").effort[2]))
    before = [f for z, f in readings if z > GRASP_HEIGHT + 0.003]
    after = [f for z, f in readings if z < GRASP_HEIGHT - 0.003]
    assert max(abs(f) for f in before) < 0.05
    assert min(after) > 1.0
    # The mount yields about 3 N per millimetre pressed past contact.
    assert readings[-1][1] > 10.0
