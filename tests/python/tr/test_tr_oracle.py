"""Replays the reference TeleoR's golden traces through cogbaxter's interpreter.

Each trace in ``oracle/`` (recorded with Qu-Prolog 10.10 / QuLog-TeleoR 1.0, see its README)
gives a program, the tasks started at time 0, and for every step the full percept set and
the action set the reference executed after reacting. The replay is open loop: the same
program, the same tasks in the same order, the same percepts at the same (injected) times,
and at every step the interpreter must choose the same actions, task by task. Where the
trace records them it must also have the same call chains (rule numbers, fired / refired /
continued, waiting, timed-sequence step) and the same running and waiting tasks with their
resources, in queue order. The first divergence is reported with the step, its percepts, and
both sides' actions and chains.
"""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest

from cogbaxter.tr import Agent, format_term, load_file

ORACLE = Path(__file__).resolve().parent / "oracle"
TRACES = sorted(ORACLE.glob("*.json"))


def _chain_text(agent: Agent, task: str) -> list[str]:
    """Our chain in the reference's notation (without its action-list line)."""
    levels = []
    for firing in agent.chain(task):
        if firing.rule is None:
            levels.append(f"wait_choice({format_term(firing.call)})")
            continue
        levels.append(f"{format_term(firing.call)} - {firing.rule} {firing.status}")
        if firing.step is not None:
            levels.append(f"TS action {firing.step}")
    return levels


def _reference_chain(levels: list[str]) -> list[str]:
    """A recorded chain without its action list, timed-sequence lines reduced to the step."""
    found = []
    for level in levels[:-1]:
        step = re.search(r"\] TS action (\d+)", level)
        found.append(f"TS action {step.group(1)}" if step else level)
    return found


def _resources(agent: Agent) -> dict:
    state = agent.resources
    return {
        "running": {task: [format_term(r) for r in res] for task, res in state.running},
        "waiting": {task: [format_term(r) for r in res] for task, res in state.waiting},
    }


def _divergence(trace: dict, index: int, agent: Agent, by_task: dict) -> str:
    step = trace["steps"][index]
    lines = [
        f"{trace['program']} ({Path(trace['_file']).name}): first divergence at step "
        f"{index}, t={step['time']}{' (timeout)' if step.get('event') else ''}",
        f"  percepts: {', '.join(step['percepts'])}",
    ]
    for task in sorted(set(step["by_task"]) | set(by_task)):
        lines.append(f"  {task}: reference {step['by_task'].get(task)} / ours {by_task.get(task)}")
        if task in agent.task_names:
            lines.append(f"    our chain: {' | '.join(_chain_text(agent, task))}")
        reference_chain = step.get("chains", {}).get(task)
        if reference_chain:
            lines.append(f"    reference chain: {' | '.join(reference_chain)}")
    return "\n".join(lines)


@pytest.mark.parametrize("path", TRACES, ids=[path.stem for path in TRACES])
def test_the_interpreter_chooses_the_reference_actions_at_every_step(path):
    trace = json.loads(path.read_text())
    trace["_file"] = str(path)
    program = load_file(ORACLE / trace["program"], skip_unsupported=True)
    agent = Agent(program)
    for call, name in zip(trace["tasks"], trace["task_names"], strict=True):
        agent.start_task(call, name)
    assert trace["steps"], "a trace has steps"
    for index, step in enumerate(trace["steps"]):
        agent.set_percepts(step["percepts"])
        reaction = agent.react(step["time"])
        assert not reaction.errors, [str(e) for e in reaction.errors]
        by_task = {
            task: [format_term(a) for a in actions] for task, actions in reaction.actions.items()
        }
        union = sorted({format_term(a) for a in reaction.action_set})
        chains_agree = all(
            _reference_chain(levels) == _chain_text(agent, task)
            for task, levels in step.get("chains", {}).items()
        )
        if union != step["actions"] or by_task != step["by_task"] or not chains_agree:
            pytest.fail(_divergence(trace, index, agent, by_task))
        if "resources" in step:
            ours = _resources(agent)
            expected = step["resources"]
            assert ours == expected and list(ours["waiting"]) == list(expected["waiting"]), (
                f"{path.name} step {index}: resources {ours}, reference {expected}"
            )


def test_every_trace_is_replayed():
    assert len(TRACES) >= 15
