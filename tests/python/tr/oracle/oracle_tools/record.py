"""Record golden traces: run a program on the reference agent against the scripted world.

Usage (the reference must already be built; the paths point at its launcher and server)::

    python -m oracle_tools.record --teleor PATH/teleor --pedro PATH/pedro [--only NAME ...]
        [--check]

Each run writes ``<name>.json`` beside the programs. ``--check`` records every run twice and
fails unless both recordings are identical.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from .agent import AgentError, Reaction, ReferenceAgent, ReferencePaths
from .runs import RUNS, RunSpec
from .world import BlocksWorld

__all__ = ["ORACLE_DIR", "record_run", "trace_text"]

ORACLE_DIR = Path(__file__).resolve().parent.parent
REFERENCE = "Qu-Prolog 10.10, Pedro 1.14, QuLog/TeleoR 1.0"
# Grid onto which the arrival of a timer-driven evaluation is snapped, and the largest
# deviation from it that is accepted: timers in the test programs fall on multiples of 0.25 s,
# and the reference's own latency is a few milliseconds.
TIME_GRID = 0.25
TIME_TOLERANCE = 0.08


def _union(by_task: dict[str, list[str]]) -> list[str]:
    return sorted({a for acts in by_task.values() for a in acts})


def _step(
    time_s: float, percepts: list[str], agent: ReferenceAgent, reaction: Reaction, tasks: list[str]
) -> dict[str, Any]:
    by_task = {t: list(agent.actions_by_task.get(t, [])) for t in tasks}
    step: dict[str, Any] = {
        "time": round(time_s, 6),
        "percepts": list(percepts),
        "actions": _union(by_task),
        "by_task": by_task,
    }
    if reaction.chains:
        step["chains"] = {t: reaction.chains[t] for t in sorted(reaction.chains)}
    if reaction.resources is not None:
        step["resources"] = reaction.resources
    return step


def _snap(elapsed: float) -> float:
    snapped = round(round(elapsed / TIME_GRID) * TIME_GRID, 6)
    if abs(snapped - elapsed) > TIME_TOLERANCE:
        raise AgentError(
            f"a timer fired at {elapsed:.4f} s, {abs(snapped - elapsed) * 1000:.1f} ms off the "
            f"{TIME_GRID} s grid: the machine is too loaded to record timed programs"
        )
    return snapped


def _react(agent: ReferenceAgent, changed: bool, quiet: float) -> Reaction:
    """Wait for the agent to process one percept message and to finish reacting to it."""
    reaction = Reaction()
    deadline = time.monotonic() + 10
    seen_ack = False
    while not seen_ack or (changed and not (reaction.cycles or reaction.evaluations)):
        kind = agent.receive(max(0.0, deadline - time.monotonic()), reaction)
        if kind is None:
            raise AgentError(f"no reaction to a percept message:\n{agent.output()}")
        seen_ack = seen_ack or kind == "percepts"
    agent.settle(reaction, quiet)
    if "timeout" in reaction.cycles:
        raise AgentError("a timer fired while the agent reacted to percepts (ambiguous step)")
    return reaction


def record_run(spec: RunSpec, paths: ReferencePaths, port: int, quiet: float = 0.2) -> dict:
    """Run one recording.

    Args:
        spec: the run.
        paths: the reference binaries.
        port: a free loopback port for the Pedro server.
        quiet: seconds of silence taken as the end of a reaction.

    Returns:
        The trace, as JSON data.

    Raises:
        AgentError: the reference misbehaved or timing was too irregular to record.
    """
    world = BlocksWorld(spec.world)
    task_names = [name for name, _ in spec.tasks]
    steps: list[dict[str, Any]] = []
    with ReferenceAgent(paths, ORACLE_DIR / spec.program, port=port) as agent:
        percepts = world.percepts()
        agent.start(percepts, spec.tasks)
        reaction = Reaction()
        while not reaction.cycles:
            if agent.receive(10.0, reaction) is None:
                raise AgentError(f"the tasks never started:\n{agent.output()}")
        agent.settle(reaction, quiet)
        assert reaction.first_cycle_at is not None
        origin = reaction.first_cycle_at
        steps.append(_step(0.0, percepts, agent, reaction, task_names))
        for k in range(1, spec.steps):
            if spec.paced:
                due = origin + k * spec.period
                while True:
                    timer = Reaction()
                    left = due - time.perf_counter()
                    if left <= 0 or agent.receive(left, timer) is None:
                        break
                    if "timeout" not in timer.cycles:
                        continue  # a late log line; nothing changed
                    agent.settle(timer, quiet)
                    assert timer.first_cycle_at is not None
                    if time.perf_counter() > due - TIME_TOLERANCE:
                        raise AgentError(f"a timer fired too close to step {k}")
                    at = _snap(timer.first_cycle_at - origin)
                    step = _step(at, percepts, agent, timer, task_names)
                    step["event"] = "timeout"
                    steps.append(step)
            world.advance(_union(agent.actions_by_task))
            new = world.percepts()
            sent = agent.send_percepts(new)
            if spec.paced and abs(sent - (origin + k * spec.period)) > TIME_TOLERANCE:
                raise AgentError(f"step {k} was sent {sent - origin:.4f} s after the origin")
            reaction = _react(agent, new != percepts, quiet)
            percepts = new
            steps.append(_step(k * spec.period, percepts, agent, reaction, task_names))
        if world.clashes:
            raise AgentError(f"{spec.name}: {world.clashes} arm clashes (two commands at once)")
    return {
        "program": spec.program,
        "tasks": [call for _, call in spec.tasks],
        "task_names": task_names,
        "reference": REFERENCE,
        "convention": "all",
        "period": spec.period,
        "paced": spec.paced,
        "world": spec.world.to_json(),
        "description": spec.description,
        "steps": steps,
    }


def trace_text(trace: dict) -> str:
    """The canonical file text of a trace: one header key or one step per line."""
    head = [f" {json.dumps(k)}: {json.dumps(v)}" for k, v in trace.items() if k != "steps"]
    steps = ",\n".join("  " + json.dumps(s) for s in trace["steps"])
    return "{\n" + ",\n".join(head) + ',\n "steps": [\n' + steps + "\n ]\n}\n"


def main(argv: Sequence[str] | None = None) -> int:
    """Command-line entry point; returns the exit status."""
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--teleor", type=Path, required=True, help="the teleor launcher")
    parser.add_argument("--pedro", type=Path, required=True, help="the pedro server")
    parser.add_argument("--port", type=int, default=0, help="loopback port (0: any free)")
    parser.add_argument("--only", nargs="*", default=None, help="run names to record")
    parser.add_argument("--check", action="store_true", help="record twice, require equality")
    parser.add_argument("--quiet", type=float, default=0.2, help="seconds of silence")
    args = parser.parse_args(argv)
    paths = ReferencePaths(teleor=args.teleor, pedro=args.pedro)
    wanted = set(args.only) if args.only else None
    failures = 0
    for spec in RUNS:
        if wanted is not None and spec.name not in wanted:
            continue
        try:
            trace = record_run(spec, paths, args.port, args.quiet)
            text = trace_text(trace)
            if args.check:
                again = trace_text(record_run(spec, paths, args.port, args.quiet))
                if again != text:
                    raise AgentError(f"{spec.name}: two recordings differ")
        except AgentError as err:
            print(f"FAILED {spec.name}: {err}", file=sys.stderr)
            failures += 1
            continue
        (ORACLE_DIR / f"{spec.name}.json").write_text(text)
        print(f"recorded {spec.name}: {len(trace['steps'])} steps")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
