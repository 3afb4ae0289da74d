"""The symbolic blocks world: durative actions, reach, percepts, failures and the human."""

import pytest

from cogbaxter.symbolic_world import Event, Human, PerceptNames, SymbolicWorld, WorldConfig


def make_world(**config):
    return SymbolicWorld(
        {"left_table": [["A", "B"]], "shared_table": [["C"]], "right_table": [["D"]]},
        WorldConfig(**config),
    )


def test_percepts_describe_the_piles_the_hands_and_the_arms():
    world = make_world()
    assert sorted(world.percepts()) == sorted(
        [
            ("on_table", "A", "left_table"),
            ("on", "B", "A"),
            ("on_table", "C", "shared_table"),
            ("on_table", "D", "right_table"),
            ("over_home", "left"),
            ("over_home", "right"),
        ]
    )
    named = SymbolicWorld(
        {"left_table": [["A"]]}, WorldConfig(names=PerceptNames(on_table="at", over_home=None))
    )
    assert named.percepts() == [("at", "A", "left_table")]


def test_an_action_takes_effect_only_after_its_duration_while_it_is_requested():
    world = make_world(duration=1.0)
    pickup = ("pickup", "left", "B", "left_table")
    assert world.step(0.5, [pickup]) == []
    assert world.arms["left"].holding is None
    (done,) = world.step(0.5, [pickup])
    assert done.succeeded and world.arms["left"].holding == "B"
    assert ("holding", "left", "B") in world.percepts()
    assert world.step(5.0, [pickup]) == []  # completed: nothing more to do
    world.step(0.5, [("put_on_table", "left", "shared_table")])
    assert ("over_home", "left") not in world.percepts()
    world.step(0.4, [])  # abandoned before completion
    world.step(1.0, [("put_on_block", "left", "C", "shared_table")])
    assert world.support["B"] == ("block", "C")


def test_preconditions_are_checked_when_an_action_completes():
    world = make_world()
    (covered,) = world.step(1.0, [("pickup", "left", "A", "left_table")])
    assert not covered.succeeded and "not a clear block" in covered.reason
    (far,) = world.step(1.0, [("pickup", "left", "D", "right_table")])
    assert not far.succeeded and "cannot reach" in far.reason
    (elsewhere,) = world.step(1.0, [("pickup", "right", "C", "right_table")])
    assert not elsewhere.succeeded and "not on right_table" in elsewhere.reason
    (empty,) = world.step(1.0, [("put_on_table", "right", "right_table")])
    assert not empty.succeeded


def test_failed_actions_are_retried_and_failures_can_be_random():
    world = SymbolicWorld({"shared_table": [["C"]]}, WorldConfig(failure_rate=0.5), seed=3)
    results = []
    while world.arms["right"].holding is None:
        (outcome,) = world.step(1.0, [("pickup", "right", "C", "shared_table")])
        results.append(outcome.succeeded)
    assert results[-1] and False in results
    assert all(not ok for ok in results[:-1])


def test_bad_actions_and_layouts_are_rejected():
    world = make_world()
    with pytest.raises(ValueError, match="unknown action"):
        world.step(1.0, [("fly", "left", "table")])
    with pytest.raises(ValueError, match="at once"):
        world.step(
            1.0, [("put_on_table", "left", "left_table"), ("put_on_table", "left", "shared_table")]
        )
    with pytest.raises(ValueError, match="appears twice"):
        SymbolicWorld({"left_table": [["A"], ["A"]]})
    with pytest.raises(ValueError, match="unknown table"):
        SymbolicWorld({"kitchen": [["A"]]})
    with pytest.raises(ValueError, match="failure_rate"):
        WorldConfig(failure_rate=1.5)


def test_clashes_over_the_shared_table_are_counted():
    world = SymbolicWorld({"shared_table": [["A"], ["B"]]})
    world.step(
        0.5, [("pickup", "left", "A", "shared_table"), ("pickup", "right", "B", "shared_table")]
    )
    assert world.clashes == 1


def test_towers_and_piles():
    world = make_world()
    assert world.tower_built("BA", "left_table")
    assert not world.tower_built("AB", "left_table")
    assert world.pile("A") == ["B", "A"]
    assert world.stacked_from_bottom("BA", "left_table") == 2
    assert world.stacked_from_bottom("XA", "left_table") == 1


def test_the_human_follows_a_script_and_acts_at_random():
    world = make_world()
    human = Human(
        [
            Event(1.0, "move", "B", "shared_table"),
            Event(2.0, "add", "E", "C"),
            Event(3.0, "remove", "D"),
            Event(3.5, "move", "A", "A"),
        ]
    )
    world.step(1.0, [])
    assert human.act(world) == [Event(1.0, "move", "B", "shared_table")]
    world.step(3.0, [])
    assert [e.kind for e in human.act(world)] == ["add", "remove"]  # the last is impossible
    assert world.support["E"] == ("block", "C") and "D" not in world.support
    randomly = Human(rate=2.0, until=10.0, seed=5, tables=["left_table"])
    busy = make_world()
    for _ in range(40):
        busy.step(0.25, [])
        randomly.act(busy)
    assert randomly.log and all(e.time <= 10.0 for e in randomly.log)
    assert busy.support["C"] == ("table", "shared_table")  # outside its tables
    helper = Human(rate=1.0, until=100.0, seed=1, goals=[("AB", "left_table")], help_ratio=1.0)
    helped = SymbolicWorld({"shared_table": [["A"], ["B"]]})
    while len(helper.log) < 2:
        helped.step(0.5, [])
        helper.act(helped)
    assert helper.log[0].block == "B" and helper.log[1].block == "A"
    assert helped.tower_built("AB", "left_table")
