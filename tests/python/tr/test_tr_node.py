"""The TR node in a cognitive hierarchy: world (N0) -> TR node -> a node that asks for towers."""

import functools
from pathlib import Path

import pytest

from cogbaxter.hierarchy import (
    ActiveHierarchy,
    CognitiveHierarchy,
    CognitiveNode,
    Connection,
    LanguageError,
    Policy,
    run,
    update,
)
from cogbaxter.symbolic_world import SymbolicWorld
from cogbaxter.symbolic_world.node import SymbolicEnvironment, symbolic_world_node
from cogbaxter.symbolic_world.node import percepts as symbolic_percepts
from cogbaxter.tr import load_file
from cogbaxter.tr.node import (
    PerceptFilter,
    RunningTasks,
    TaskRequest,
    TRBelief,
    robotic_actions,
    tr_node,
)

PROGRAM = Path(__file__).resolve().parents[3] / "python/cogbaxter/data/programs/two_arm_towers.qlg"
BLOCKS = ("A", "B", "C")
TABLES = {"left": ("left_table", "shared_table"), "right": ("right_table", "shared_table")}
DT = 0.25
T1 = TaskRequest("t1", "makeTower(left, [a, b], left_table)")
T2 = TaskRequest("t2", "makeTower(right, [c], right_table)")


def world_node(world):
    """N0: the symbolic world, stepped DT seconds per update."""
    return symbolic_world_node(SymbolicEnvironment(world, dt=DT))


def user_node(schedule):
    """Asks for towers: ``schedule`` maps a cycle count to the requests from then on."""
    wanted = {}
    for start in sorted(schedule):
        requests = schedule[start]
        wanted[start] = Policy(
            f"want {sorted(r.name for r in requests)}", lambda cycles, r=requests: r
        )
    policies = list(wanted.values())

    def choose(cycles):
        start = max(s for s in schedule if s <= cycles)
        return wanted[start](cycles)

    chooser = Policy("ask for towers", choose)
    return CognitiveNode(
        name="user",
        initial_belief=0,
        initial_policy=chooser,
        policies=[chooser, *policies],
        observation_update=lambda o, cycles: cycles + 1,
    )


@functools.cache
def declared():
    return PerceptFilter(load_file(PROGRAM))


def percepts(environment):
    return declared()(symbolic_percepts(environment))


def hierarchy(world, schedule):
    program = load_file(PROGRAM)
    tr = tr_node(program, requests=[T1, T2], period=DT)
    nodes = [world_node(world), tr, user_node(schedule)]
    return CognitiveHierarchy(
        nodes,
        "world",
        [
            Connection("world", "tr", percepts, robotic_actions),
            Connection("tr", "user", lambda belief: frozenset({len(belief.tasks)}), frozenset),
        ],
    )


def test_a_node_above_asks_for_towers_and_the_tr_node_builds_them():
    world = SymbolicWorld({"right_table": [["A"], ["C"]], "shared_table": [["B"]]})
    h = hierarchy(world, {0: frozenset({T1}), 20: frozenset({T1, T2})})
    x = run(ActiveHierarchy.initial(h), 160)
    belief = x.belief("tr")
    assert isinstance(belief, TRBelief)
    assert world.tower_built("AB", "left_table") and world.tower_built("C", "right_table")
    assert set(belief.tasks) == {"t1", "t2"}
    assert belief.actions_by_task() == {"t1": (), "t2": ()}
    assert not belief.state.errors
    assert x["tr"].policy.name == "run tasks(t1, t2)"
    assert RunningTasks(frozenset({T1, T2})) in x["tr"].actions
    assert not any(isinstance(a, RunningTasks) for a in x["world"].actions)


def test_a_task_no_longer_asked_for_is_killed():
    world = SymbolicWorld({"right_table": [["A"]], "shared_table": [["B"]], "left_table": [["C"]]})
    h = hierarchy(world, {0: frozenset({T1}), 4: frozenset({T2})})
    x = run(ActiveHierarchy.initial(h), 3)
    assert x.belief("tr").tasks == ("t1",)
    x = run(x, 2)
    assert x.belief("tr").tasks == ("t2",)


def test_updates_are_pure_for_the_tr_node():
    world = SymbolicWorld({"left_table": [["B"]], "shared_table": [["A"]]})
    h = hierarchy(world, {0: frozenset({T1})})
    x = run(ActiveHierarchy.initial(h), 2)
    before = x.belief("tr")
    snapshot = (dict(before.state.tasks), [f for f in before.state.beliefs.all_facts()])
    y = update(x)
    assert y.belief("tr") is not before
    assert (dict(before.state.tasks), list(before.state.beliefs.all_facts())) == snapshot
    assert y.belief("tr").time == pytest.approx(before.time + DT)


def test_unaccepted_requests_and_undeclared_percepts_are_language_errors():
    program = load_file(PROGRAM)
    node = tr_node(program, requests=[T1])
    with pytest.raises(LanguageError, match="not in its parameters"):
        node.select_policy(frozenset({TaskRequest("t9", "makeTower(left, [a], left_table)")}))
    assert ("over_home", "left") not in node.language.observations
    assert ("on", "A", "B") in node.language.observations
    with pytest.raises(ValueError, match="not a TR procedure"):
        tr_node(program, requests=[TaskRequest("x", "fly()")])


def test_a_top_tr_node_runs_its_initial_tasks():
    world = SymbolicWorld({"shared_table": [["A"], ["B"]]})
    program = load_file(PROGRAM)
    tr = tr_node(program, initial=[T1], period=DT)
    h = CognitiveHierarchy(
        [world_node(world), tr], "world", [Connection("world", "tr", percepts, robotic_actions)]
    )
    x = run(ActiveHierarchy.initial(h), 60)
    assert world.tower_built("AB", "left_table")
    assert x.belief("tr").time == pytest.approx(59 * DT)
