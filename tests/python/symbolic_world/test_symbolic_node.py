"""The symbolic world as N0, and tower runs under the formalism's update.

The oracle for the runs is a second implementation: the agent driven by a bare hand-written
loop (human, percepts, reaction, world step), which is how these runs were scheduled before
they went through the hierarchy. Both must give the same timeline, the same finishing times
and the same world.
"""

import random
from pathlib import Path

import pytest

from cogbaxter.hierarchy import ActiveHierarchy, LanguageError, update
from cogbaxter.scenarios.symbolic_run import (
    piles,
    run_towers,
    scattered_layout,
    tower_hierarchy,
    tower_task,
)
from cogbaxter.symbolic_world import Event, Human, SymbolicWorld, WorldConfig
from cogbaxter.symbolic_world.node import SymbolicEnvironment, percepts, symbolic_world_node
from cogbaxter.tr import Agent, load_file
from cogbaxter.tr.naming import fact_to_term, term_to_action
from cogbaxter.tr.node import PerceptFilter
from cogbaxter.tr.terms import format_term

PROGRAMS = Path(__file__).resolve().parents[3] / "python/cogbaxter/data/programs"
TOWERS = (("t1", "LAB", "right"), ("t2", "COT", "left"))


def setting(seed):
    blocks = [b for _, letters, _ in TOWERS for b in letters] + ["X", "Y"]
    world = SymbolicWorld(
        scattered_layout(blocks, random.Random(seed)), WorldConfig(failure_rate=0.05), seed=seed
    )
    goals = [(letters, f"{arm}_table") for _, letters, arm in TOWERS]
    return world, Human(rate=0.3, until=25.0, seed=seed, goals=goals)


def tasks():
    return [tower_task(name, letters, f"{arm}_table", arm) for name, letters, arm in TOWERS]


def hand_loop(program, world, human, dt=0.25):
    """The reference schedule: (time, task, chain, actions) per chain change; done times."""
    agent = Agent(program)
    for task in tasks():
        agent.start_task(task.call, task.name)
    timeline, done = [], {}
    while world.time <= 600:
        human.act(world)
        facts = [f for f in world.percepts() if program.declares_percept(f[0], len(f) - 1)]
        agent.set_percepts([fact_to_term(f) for f in facts])
        reaction = agent.react(world.time)
        for name in sorted(reaction.rechained):
            chain = tuple(str(f) for f in agent.chain(name))
            timeline.append((world.time, name, chain, tuple(map(format_term, agent.actions[name]))))
        for task in tasks():
            chain = agent.chain(task.name)
            if (
                task.name not in done
                and not agent.actions[task.name]
                and chain[0].rule == 1
                and world.tower_built(*task.tower)
            ):
                done[task.name] = world.time
        if len(done) == len(TOWERS) and not reaction.action_set:
            break
        world.step(dt, [term_to_action(a) for a in reaction.action_set])
    return timeline, done, world.time


@pytest.mark.parametrize("seed", range(6))
def test_a_tower_run_under_update_is_the_hand_loop_it_replaces(seed):
    program = load_file(PROGRAMS / "two_arm_towers.qlg")
    world, human = setting(seed)
    expected_timeline, expected_done, expected_time = hand_loop(program, world, human)
    expected_piles = piles(world)
    world, human = setting(seed)
    run = run_towers(program, world, tasks(), human=human)
    got = [(e.time, e.task, e.chain, e.actions) for e in run.timeline]
    assert got == expected_timeline
    assert run.done == expected_done and len(run.done) == len(TOWERS)
    assert run.time == expected_time
    assert run.piles == expected_piles


def test_the_world_node_carries_out_its_task_parameters_then_lets_the_human_act():
    world = SymbolicWorld({"left_table": [["A"]]}, WorldConfig(duration=0.5))
    human = Human([Event(0.0, "add", "B", "shared_table"), Event(0.5, "add", "C", "right_table")])
    environment = SymbolicEnvironment(world, human, dt=0.5)
    assert world.table_of("B") == "shared_table"  # what is due at time 0 happens at once
    node = symbolic_world_node(environment)
    policy = node.policy_for(frozenset({("pickup", "left", "A", "left_table")}))
    actions = policy.act(environment)
    assert actions == {("pickup", "left", "A", "left_table")}
    assert node.action_update(actions, environment) is environment  # advanced in place
    assert world.arms["left"].holding == "A" and world.time == 0.5
    assert world.table_of("C") == "right_table"
    assert node.policy_for(frozenset()) == node.initial_policy
    assert node.initial_policy.act(environment) == frozenset()
    assert ("holding", "left", "A") in percepts(environment)


def test_contradictory_actions_are_a_language_error_of_the_world_node():
    environment = SymbolicEnvironment(SymbolicWorld({"left_table": [["A"], ["B"]]}))
    node = symbolic_world_node(environment)
    both = frozenset({("pickup", "left", "A", "left_table"), ("pickup", "left", "B", "left_table")})
    with pytest.raises(LanguageError, match="node 'world': arm 'left' asked to do"):
        node.action_update(both, environment)
    with pytest.raises(ValueError, match="dt must be positive and finite"):
        SymbolicEnvironment(SymbolicWorld({}), dt=float("nan"))


def test_the_tr_node_sees_only_the_percepts_its_program_declares():
    program = load_file(PROGRAMS / "two_arm_towers.qlg")
    world = SymbolicWorld({"left_table": [["A", "B"]]})
    facts = percepts(SymbolicEnvironment(world))
    assert ("over_home", "left") in facts
    kept = PerceptFilter(program)(facts)
    assert kept == {("on_table", "A", "left_table"), ("on", "B", "A")}
    assert all(PerceptFilter(program).accepts(fact) for fact in kept)
    assert not PerceptFilter(program).accepts(("over_home", "left"))


def test_one_update_of_the_tower_hierarchy_senses_reacts_and_steps():
    program = load_file(PROGRAMS / "two_arm_towers.qlg")
    world = SymbolicWorld({"right_table": [["A"]]})
    task = tower_task("t1", "A", "left_table", "left")
    x = ActiveHierarchy.initial(tower_hierarchy(program, SymbolicEnvironment(world), [task]))
    x = update(x)
    assert x["world"].actions == {("pickup", "right", "A", "right_table")}
    assert world.time == 0.25 and x.belief("tr").time == 0.0
