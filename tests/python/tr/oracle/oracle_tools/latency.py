"""Measure the reference agent's reaction time: percept update in, next action message out.

Usage (the reference must already be built)::

    python -m oracle_tools.latency --teleor PATH/teleor --pedro PATH/pedro [--repeats 400]

The agent runs the two-arm program on the sixteen-block scene with its three tasks, logging off.
The driver alternates between two percept sets that differ in one block (held by the right arm,
or standing where it was picked from), each of which changes a task's action, and times each
change from just before the percept message is handed to Pedro to the arrival of the first
``actions`` message. The same run measures the Pedro transport floor: a message the driver
sends to itself through the server. Both conventions are measured: ``all`` (the full percept
set every time) and ``updates`` (only the forgotten and remembered facts).
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from collections.abc import Sequence
from pathlib import Path

from .agent import AgentError, Reaction, ReferenceAgent, ReferencePaths
from .record import ORACLE_DIR
from .runs import RUNS
from .world import BlocksWorld

__all__ = ["measure"]

SCENE = "two_arm_towers.sixteen"


def _percentile(values: list[float], q: float) -> float:
    ordered = sorted(values)
    return ordered[min(len(ordered) - 1, round(q * (len(ordered) - 1)))]


def _summary(values: list[float]) -> str:
    ms = [v * 1000 for v in values]
    return (
        f"median {statistics.median(ms):.3f} ms, p95 {_percentile(ms, 0.95):.3f} ms, "
        f"min {min(ms):.3f} ms, n {len(ms)}"
    )


def measure(
    paths: ReferencePaths, convention: str, repeats: int, warmup: int = 20
) -> tuple[list[float], list[float]]:
    """Time ``repeats`` reactions and as many transport round trips.

    Returns:
        (reaction times, self-message round trips), in seconds.

    Raises:
        AgentError: the agent did not answer a percept change with an action message.
    """
    spec = next(s for s in RUNS if s.name == SCENE)
    world = BlocksWorld(spec.world)
    first = world.percepts()
    world.advance(["pickup(right, b)"])
    second = world.percepts()
    if first == second:
        raise AgentError("the scene no longer starts with the right arm picking up b")
    reactions: list[float] = []
    floor: list[float] = []
    agent = ReferenceAgent(paths, ORACLE_DIR / spec.program, convention=convention, log=False)
    with agent:
        agent.start(first, spec.tasks)
        agent.settle(Reaction(), quiet=0.5)
        for i in range(warmup + repeats):
            reaction = Reaction()
            sent = agent.send_percepts(second if i % 2 == 0 else first)
            while not reaction.action_messages:
                if agent.receive(5.0, reaction) is None:
                    raise AgentError(f"no action message after percept change {i}")
            arrived = agent.last_message_time
            # Let the rest of the reaction (other tasks, resource changes) drain.
            agent.settle(reaction, quiet=0.03)
            round_trip = agent.echo()
            if i >= warmup:
                reactions.append(arrived - sent)
                floor.append(round_trip)
    return reactions, floor


def main(argv: Sequence[str] | None = None) -> int:
    """Command-line entry point; returns the exit status."""
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--teleor", type=Path, required=True, help="the teleor launcher")
    parser.add_argument("--pedro", type=Path, required=True, help="the pedro server")
    parser.add_argument("--repeats", type=int, default=400, help="timed reactions per convention")
    args = parser.parse_args(argv)
    paths = ReferencePaths(teleor=args.teleor, pedro=args.pedro)
    for convention in ("updates", "all"):
        start = time.perf_counter()
        reactions, floor = measure(paths, convention, args.repeats)
        ratio = statistics.median(reactions) / statistics.median(floor)
        print(f"{convention:8s} reaction: {_summary(reactions)}")
        print(f"{'':8s} Pedro self round trip (baseline): {_summary(floor)}")
        elapsed = time.perf_counter() - start
        print(f"{'':8s} reaction / baseline (medians): {ratio:.2f}x  ({elapsed:.0f} s)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
