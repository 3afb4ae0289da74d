"""The golden TeleoR traces are intact: well-formed, consistent, and reproducible by the world.

The traces were recorded with the reference TeleoR agent (see README.md); replaying them against
cogbaxter's interpreter is the interpreter's own test. These tests only guard the data: the
agreed format, every referenced program present, every term balanced and ground, action sets
consistent with the per-task sets, and the percepts exactly what the committed blocks world
produces from the recorded actions.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from oracle_tools.record import trace_text
from oracle_tools.runs import RUNS
from oracle_tools.terms import (
    Atom,
    Compound,
    PList,
    Term,
    TermSyntaxError,
    Var,
    parse_term,
    to_pedro,
    to_teleor,
)
from oracle_tools.world import BlocksWorld, ScriptError, WorldSpec

HERE = Path(__file__).resolve().parent
TRACES = sorted(HERE.glob("*.json"))
REQUIRED = {"program", "tasks", "steps"}
STEP_KEYS = {"time", "percepts", "actions", "by_task", "chains", "resources", "event"}


def _load(path: Path) -> dict:
    return json.loads(path.read_text())


def _ground(term: Term) -> bool:
    if isinstance(term, Var):
        return False
    if isinstance(term, Compound):
        return all(_ground(a) for a in term.args)
    if isinstance(term, PList):
        return all(_ground(a) for a in term.items) and (term.tail is None or _ground(term.tail))
    return True


def _ground_compound(text: str, where: str) -> Term:
    try:
        term = parse_term(text)
    except TermSyntaxError as err:
        pytest.fail(f"{where}: {text!r} is not a balanced term ({err})")
    assert isinstance(term, Compound | Atom), f"{where}: {text!r} is not an atom or compound"
    assert _ground(term), f"{where}: {text!r} is not ground"
    assert to_teleor(term) == text, f"{where}: {text!r} is not in canonical form"
    return term


def test_every_run_has_a_trace_and_every_trace_a_run():
    names = {spec.name for spec in RUNS}
    assert len(names) == len(RUNS), "run names must be unique"
    assert {p.stem for p in TRACES} == names


def test_at_least_three_runs_per_program():
    per_program: dict[str, int] = {}
    for spec in RUNS:
        per_program[spec.program] = per_program.get(spec.program, 0) + 1
    assert per_program and min(per_program.values()) >= 3, per_program


@pytest.mark.parametrize("path", TRACES, ids=lambda p: p.stem)
def test_trace_format(path: Path):
    trace = _load(path)
    assert path.read_text() == trace_text(trace), "not in the canonical layout"
    assert trace.keys() >= REQUIRED
    program = HERE / trace["program"]
    assert program.is_file() and program.parent == HERE, f"missing program {program.name}"
    tasks = trace["tasks"]
    assert tasks and all(isinstance(t, str) for t in tasks)
    for call in tasks:
        _ground_compound(call, f"{path.name}: task")
    names = trace.get("task_names", [])
    assert len(names) == len(tasks) == len(set(names))
    steps = trace["steps"]
    assert 10 <= sum("event" not in s for s in steps) <= 60
    assert steps[0]["time"] == 0.0 and "event" not in steps[0]
    previous_time = -1.0
    for i, step in enumerate(steps):
        where = f"{path.name} step {i}"
        assert {"time", "percepts", "actions"} <= step.keys() <= STEP_KEYS, where
        assert isinstance(step["time"], float) and step["time"] > previous_time, where
        previous_time = step["time"]
        for text in step["percepts"]:
            _ground_compound(text, where)
        assert step["percepts"] == sorted(set(step["percepts"])), f"{where}: percept order"
        for text in step["actions"]:
            _ground_compound(text, where)
        assert step["actions"] == sorted(set(step["actions"])), f"{where}: action order"
        by_task = step["by_task"]
        assert list(by_task) == names, where
        union = sorted({a for acts in by_task.values() for a in acts})
        assert union == step["actions"], f"{where}: actions are not the union of by_task"
        for task, chain in step.get("chains", {}).items():
            assert task in names and chain and all(isinstance(x, str) for x in chain), where
        if "resources" in step:
            assert set(step["resources"]) == {"running", "waiting"}, where
            for group in step["resources"].values():
                for task, held in group.items():
                    assert task in names, where
                    for r in held:
                        _ground_compound(r, where)
        if "event" in step:
            assert step["event"] == "timeout" and trace.get("paced"), where
            assert step["percepts"] == steps[i - 1]["percepts"], f"{where}: percepts changed"


@pytest.mark.parametrize("spec", RUNS, ids=lambda s: s.name)
def test_world_reproduces_recorded_percepts(spec):
    """Replaying the recorded action sets through the world gives the recorded percepts."""
    trace = _load(HERE / f"{spec.name}.json")
    assert trace["world"] == spec.world.to_json()
    assert trace["program"] == spec.program
    assert trace["tasks"] == [call for _, call in spec.tasks]
    world = BlocksWorld(spec.world)
    in_force: list[str] = []
    for i, step in enumerate(trace["steps"]):
        if "event" not in step and i > 0:
            world.advance(in_force)
        assert step["percepts"] == world.percepts(), f"step {i}"
        in_force = step["actions"]
    assert world.clashes == 0


def test_terms_round_trip_between_teleor_and_pedro_syntax():
    term = parse_term("f(g(), [a, b,..T], 'x y', \"s\", -2, 1.5)")
    assert to_teleor(term) == "f(g(), [a, b,..T], 'x y', \"s\", -2, 1.5)"
    assert to_pedro(term) == "f(g, [a, b|T], 'x y', \"s\", -2, 1.5)"
    address = parse_term("percepts:agent@'127.0.0.1'")
    assert to_pedro(address) == "percepts:agent@'127.0.0.1'"
    assert to_pedro(parse_term("(a - b) - c")) == "a - b - c"
    assert to_pedro(parse_term("a - (b - c)")) == "a - (b - c)"


@pytest.mark.parametrize(
    ("text", "column"),
    [("on(a, b", 8), ("on(a, b))", 9), ("[a, b", 6), ("f(,)", 3), ("on(a b)", 6), ("", 1)],
)
def test_unbalanced_terms_are_rejected_with_their_column(text: str, column: int):
    with pytest.raises(TermSyntaxError, match=f"column {column}:"):
        parse_term(text)


def _two_arm_world(**kw) -> BlocksWorld:
    spec = WorldSpec(
        vocabulary="arms",
        reach={"left": ["left_table", "shared_table"], "right": ["right_table", "shared_table"]},
        initial={"left_table": [["a", "b"]], "right_table": [["c"]]},
        **kw,
    )
    return BlocksWorld(spec)


def test_an_action_takes_effect_after_its_duration_and_only_if_possible():
    world = _two_arm_world(duration=2)
    world.advance(["pickup(left, b)"])
    assert "holding(left, b)" not in world.percepts()
    world.advance(["pickup(left, b)"])
    assert "holding(left, b)" in world.percepts()
    world.advance(["pickup(right, c)", "put_on_table(left, b, right_table)"])
    world.advance(["pickup(right, c)", "put_on_table(left, b, right_table)"])
    assert world.percepts() == ["holding(left, b)", "holding(right, c)", "on_table(a, left_table)"]


def test_an_interrupted_action_starts_again():
    world = _two_arm_world(duration=2)
    world.advance(["pickup(left, b)"])
    world.advance([])
    world.advance(["pickup(left, b)"])
    assert "holding(left, b)" not in world.percepts()


def test_two_commands_for_one_arm_are_a_clash():
    world = _two_arm_world(duration=1)
    world.advance(["pickup(left, b)", "pickup(left, a)"])
    assert world.clashes == 1
    assert "holding(left, b)" not in world.percepts()


def test_the_human_script_is_applied_at_its_step_and_checked():
    world = _two_arm_world(script=({"at": 1, "move": "b", "to": "block:c"},))
    world.advance([])
    assert "on(b, c)" in world.percepts()
    bad = _two_arm_world(script=({"at": 1, "move": "a", "to": "table:right_table"},))
    with pytest.raises(ScriptError, match="script event 0"):
        bad.advance([])
    with pytest.raises(ScriptError, match="not an action"):
        _two_arm_world().advance(["stack(left, a)"])
