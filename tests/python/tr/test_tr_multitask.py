"""Multi-tasking: tel_atomic procedures, resources, FIFO waiting, introspection."""

import pytest

from cogbaxter.tr import Agent, format_term, load

PROGRAM = """\
def arm ::= left | right
def job ::= j1 | j2 | j3 | j4
def resource == arm
tel_percept done(job), abandon(job), crowded()
tel_action work(arm, job), work2(arm, arm, job)

tel_start do(job, arm)
do(J, A) {
    done(J) ~> ()
    abandon(J) ~> ()
    true ~> use(A, J)
}

tel_start do_both(job, arm, arm)
do_both(J, A, B) {
    done(J) ~> ()
    true ~> use_both(A, B, J)
}

tel_atomic use(arm, job)
use(A, J) {
    done(J) ~> ()
    true ~> work(A, J)
}

tel_atomic use_both(arm, arm, job)
use_both(A, B, J) {
    done(J) ~> ()
    true ~> work2(A, B, J)
}

tel_start holder(job)
holder(J) {
    resources(Other, [left]) & Other \\= J ~> ()
    true ~> ()
}
"""


@pytest.fixture
def agent():
    return Agent(load(PROGRAM, "tasks.qlg"))


def actions(reaction):
    return {task: [format_term(a) for a in acts] for task, acts in reaction.actions.items()}


def test_a_task_waits_with_no_actions_until_its_resources_are_free(agent):
    agent.start_task("do(j1, left)", "t1")
    agent.start_task("do(j2, left)", "t2")
    reaction = agent.react(0.0)
    assert actions(reaction) == {"t1": ["work(left, j1)"], "t2": []}
    assert agent.resources.running == (("t1", ("left",)),)
    assert agent.resources.waiting == (("t2", ("left",)),)
    assert [str(f) for f in agent.chain("t2")][-1] == "use(left, j2) waiting for resources"
    assert agent.resources.holder("left") == "t1"
    agent.set_percepts(["done(j1)"])
    reaction = agent.react(1.0)
    # t1 leaves its tel_atomic call and t2 gets the arm in the same reaction.
    assert actions(reaction) == {"t1": [], "t2": ["work(left, j2)"]}
    assert agent.resources.running == (("t2", ("left",)),)


def test_tasks_with_disjoint_resources_run_together(agent):
    agent.start_task("do(j1, left)", "t1")
    agent.start_task("do(j2, right)", "t2")
    reaction = agent.react(0.0)
    assert actions(reaction) == {"t1": ["work(left, j1)"], "t2": ["work(right, j2)"]}


def test_waiting_is_fifo_without_queue_jumping(agent):
    agent.start_task("do(j1, left)", "t1")
    agent.react(0.0)
    agent.start_task("do_both(j2, left, right)", "t2")  # waits: left is taken
    agent.react(1.0)
    agent.start_task("do(j3, right)", "t3")  # right is free, but t2 was first
    reaction = agent.react(2.0)
    assert actions(reaction)["t3"] == []
    assert [task for task, _ in agent.resources.waiting] == ["t2", "t3"]
    agent.set_percepts(["done(j1)"])
    reaction = agent.react(3.0)
    assert actions(reaction) == {"t1": [], "t2": ["work2(left, right, j2)"], "t3": []}
    agent.set_percepts(["done(j1)", "done(j2)"])
    reaction = agent.react(4.0)
    assert actions(reaction)["t3"] == ["work(right, j3)"]


def test_leaving_a_tel_atomic_call_frees_its_resources(agent):
    agent.start_task("do(j1, left)", "t1")
    agent.start_task("do(j2, left)", "t2")
    agent.react(0.0)
    agent.set_percepts(["abandon(j1)"])  # t1's top rule changes: its call ends
    reaction = agent.react(1.0)
    assert actions(reaction) == {"t1": [], "t2": ["work(left, j2)"]}


def test_killing_a_task_frees_its_resources(agent):
    agent.start_task("do(j1, left)", "t1")
    agent.start_task("do(j2, left)", "t2")
    agent.react(0.0)
    agent.kill_task("t1")
    reaction = agent.react(1.0)
    assert actions(reaction) == {"t2": ["work(left, j2)"]}
    assert reaction.stopped == {("work", "left", "j1")}


def test_resource_introspection_relations(agent):
    agent.start_task("do(j1, left)", "t1")
    agent.start_task("do(j2, left)", "t2")
    agent.react(0.0)
    (active,) = agent.query("get_active_resources(L)")
    (waiting,) = agent.query("get_waiting_resources(L)")
    assert format_term(active["L"]) == "[res_(t1, [left])]"
    assert format_term(waiting["L"]) == "[res_(t2, [left])]"
    assert [format_term(s["T"]) for s in agent.query("resources(T, R)")] == ["t1"]


def test_guards_can_read_the_resource_state(agent):
    agent.start_task("holder(j3)", "h")
    agent.react(0.0)
    assert [f.rule for f in agent.chain("h")] == [2]
    agent.start_task("do(j1, left)", "t1")
    agent.react(1.0)
    # h was evaluated before t1 took the arm in that round; like every task it sees the
    # new resource state at the next re-evaluation, even if what changed is unrelated.
    assert [f.rule for f in agent.chain("h")] == [2]
    agent.set_percepts(["crowded()"])
    agent.react(2.0)
    assert [f.rule for f in agent.chain("h")] == [1]


def test_only_tel_start_procedures_start_tasks_when_resources_are_shared(agent):
    with pytest.raises(ValueError, match="not declared tel_start"):
        agent.start_task("use(left, j1)")


def test_a_program_defined_overlap_replaces_the_default():
    text = (
        PROGRAM
        + """
overlapping_resources(R1, R2) <= X in R1 & X in R2
overlapping_resources(_, _) <= crowded()
"""
    )
    agent = Agent(load(text, "overlap.qlg"))
    agent.start_task("do(j1, left)", "t1")
    agent.start_task("do(j2, right)", "t2")
    assert actions(agent.react(0.0)) == {"t1": ["work(left, j1)"], "t2": ["work(right, j2)"]}
    agent.kill_task("t2")
    agent.set_percepts(["crowded()"])
    agent.react(1.0)
    agent.start_task("do(j3, right)", "t3")
    assert actions(agent.react(2.0))["t3"] == []  # overlaps by the program's rule


def test_without_declared_resources_tel_atomic_calls_exclude_each_other():
    text = PROGRAM.replace("def resource == arm\n", "").replace(
        "tel_start holder(job)\nholder(J) {\n    resources(Other, [left]) & Other \\= J ~> ()\n"
        "    true ~> ()\n}\n",
        "",
    )
    agent = Agent(load(text, "noresources.qlg"))
    agent.start_task("do(j1, left)", "t1")
    agent.start_task("do(j2, right)", "t2")
    assert actions(agent.react(0.0)) == {"t1": ["work(left, j1)"], "t2": []}
    assert agent.resources.running == (("t1", ("all__",)),)
