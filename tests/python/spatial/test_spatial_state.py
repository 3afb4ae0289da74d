"""Scene.save_state / restore_state: a scene's mutable state as a value (cpp/spatial/state.h)."""

from __future__ import annotations

import numpy as np
import pytest
from spatial_helpers import BLOCK, GRASP_HEIGHT, HOVER, add_tower, at, table_scene, top_down

from cogbaxter import CogbaxterError
from cogbaxter.spatial import GripperState, Scene


def poses(scene: Scene) -> dict[str, np.ndarray]:
    return {b: scene.pose(b) for b in scene.block_ids()}


def test_restore_puts_back_poses_velocities_and_the_block_set() -> None:
    scene = table_scene()
    add_tower(scene, "AB", 0.0, 0.0)
    scene.add_block("C", at(0.2, 0.0, 0.3))  # falling
    scene.step(20)
    state = scene.save_state()
    before = poses(scene)
    assert state.block_ids() == ["A", "B", "C"] and len(state) == 3
    scene.step(60)  # C lands
    scene.remove("A")
    scene.add_block("D", at(-0.2, 0.0, BLOCK / 2))
    scene.restore_state(state)
    assert set(scene.block_ids()) == {"A", "B", "C"}
    assert scene.time == pytest.approx(state.time)
    for b, X in before.items():
        np.testing.assert_allclose(scene.pose(b), X, atol=1e-6)
    # C is still in the air and still falling: its velocity came back too.
    z0 = scene.pose("C")[2, 3]
    scene.step(1)
    assert scene.pose("C")[2, 3] < z0 - 1e-4


def test_stepping_after_a_restore_does_not_depend_on_the_scene_history() -> None:
    first, second = table_scene(), table_scene()
    add_tower(first, "ABC", 0.0, 0.0)
    first.add_block("D", at(0.2, 0.0, 0.25, 0.3))  # falling beside the tower
    first.step(10)
    state = first.save_state()
    first.step(200)  # the first scene's own history: contacts cached, D landed
    first.restore_state(state)
    second.restore_state(state)  # a scene that never held these blocks
    first.step(240)
    second.step(240)
    # Bullet orders contact pairs by its own history, so the two agree to rounding, not bits.
    for b in "ABCD":
        np.testing.assert_allclose(first.pose(b), second.pose(b), atol=1e-4)
    assert first.pose("D")[2, 3] == pytest.approx(BLOCK / 2, abs=0.002)


def test_a_restored_tower_stands_and_sleeping_blocks_stay_asleep() -> None:
    scene = table_scene()
    add_tower(scene, "ABCD", 0.0, 0.0)
    scene.step(240 * 4)
    assert not scene.is_awake("D")
    state = scene.save_state()
    other = table_scene()
    other.restore_state(state)
    assert not other.is_awake("D")
    other.step(240 * 2)
    for b in "ABCD":
        np.testing.assert_allclose(other.pose(b)[:3, 3], scene.pose(b)[:3, 3], atol=0.005)


def test_a_grip_is_restored() -> None:
    scene = table_scene()
    scene.add_block("A", at(0.0, 0.0, BLOCK / 2))
    scene.add_gripper("left", top_down(0.0, 0.0, HOVER))
    scene.set_gripper_pose("left", top_down(0.0, 0.0, GRASP_HEIGHT))
    scene.step(120)
    scene.command_gripper("left", close=True)
    scene.step(96)
    assert scene.gripper("left").state == GripperState.HOLDING
    state = scene.save_state()
    scene.command_gripper("left", close=False)
    scene.step(60)
    assert scene.gripper("left").state != GripperState.HOLDING
    scene.restore_state(state)
    assert scene.gripper("left").held == "A"
    scene.set_gripper_pose("left", top_down(0.0, 0.0, HOVER))
    scene.step(120)
    assert scene.gripper("left").held == "A"
    assert scene.pose("A")[2, 3] > BLOCK  # lifted with the hand


def test_tables_added_since_are_removed_and_removed_ones_come_back() -> None:
    scene = table_scene()
    state = scene.save_state()
    scene.add_table("pin", at(0.3, 0.0, 0.01), size=[0.04, 0.04, 0.02])
    scene.restore_state(state)
    assert not scene.has("pin")
    scene.add_table("pin", at(0.3, 0.0, 0.01), size=[0.04, 0.04, 0.02])
    with_pin = scene.save_state()
    scene.remove("pin")
    scene.restore_state(with_pin)
    np.testing.assert_allclose(scene.pose("pin")[:3, 3], [0.3, 0.0, 0.01], atol=1e-7)


def test_a_state_that_does_not_fit_is_refused_and_changes_nothing() -> None:
    with_gripper = table_scene()
    with_gripper.add_gripper("left", top_down(0.0, 0.0, HOVER))
    state = with_gripper.save_state()
    plain = table_scene()
    plain.add_block("A", at(0.0, 0.0, BLOCK / 2))
    with pytest.raises(CogbaxterError, match="gripper"):
        plain.restore_state(state)
    assert plain.block_ids() == ["A"]
    with pytest.raises(TypeError):
        plain.restore_state("not a state")  # type: ignore[arg-type]
