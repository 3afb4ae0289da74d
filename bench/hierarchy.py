"""The process model's own overhead: Update cycles per second, and the cost per node.

Two hierarchies: the parking example, and a synthetic layered hierarchy of trivial nodes
(default 50 nodes: N₀ plus 7 layers of 7, each node sensing two nodes of the layer below).
The baseline, timed in the same run, calls exactly the same node, sensing and task parameter
functions in the same order from a hand-written loop, with no framework: the difference is
what the formalism adds (graph bookkeeping, active-node values, membership checks).

    .venv/bin/python bench/hierarchy.py [--quick]
"""

from __future__ import annotations

import argparse
import statistics
import time
from collections.abc import Callable
from typing import Any

from cogbaxter.examples.parking import ParkingSettings, parking_hierarchy
from cogbaxter.hierarchy import (
    ActiveHierarchy,
    CognitiveHierarchy,
    CognitiveNode,
    Connection,
    Policy,
    update,
)


def layered(layers: int, width: int) -> CognitiveHierarchy:
    """N₀ under ``layers`` layers of ``width`` trivial nodes, each sensing two nodes below."""
    act = Policy("act", lambda s: frozenset({1}))

    def node(name: str) -> CognitiveNode:
        return CognitiveNode(
            name=name,
            initial_belief=0,
            initial_policy=act,
            observation_update=lambda o, s: s,
            action_update=lambda a, s: s,
        )

    nodes = [node("world")]
    connections = []
    below = ["world"]
    for layer in range(layers):
        names = [f"n{layer}.{k}" for k in range(width)]
        nodes += [node(n) for n in names]
        for k, name in enumerate(names):
            for lower in {below[k % len(below)], below[(k + 1) % len(below)]}:
                connections.append(Connection(lower, name, lambda s: frozenset({s}), frozenset))
        below = names
    return CognitiveHierarchy(nodes, "world", connections)


def direct_cycle(h: CognitiveHierarchy) -> Callable[[list[Any], list[Any]], None]:
    """One cycle of the same functions, called by hand: the no-framework baseline."""
    order = h.sensing_order
    plan = [(i, h.nodes[i], h.lower[i], h.upper[i]) for i in order]

    def cycle(beliefs: list[Any], actions: list[Any]) -> None:
        for i, node, lower, _ in plan:
            if lower:
                observations: frozenset[Any] = frozenset()
                for j, phi in lower:
                    if phi is not None:
                        observations |= phi(beliefs[j])
                beliefs[i] = node.observation_update(observations, beliefs[i])
        for i, node, _, upper in reversed(plan):
            task_parameters: frozenset[Any] = frozenset()
            for j, psi in upper:
                if psi is not None:
                    task_parameters |= psi(actions[j])
            policy = node.select_policy(task_parameters) if upper else node.initial_policy
            actions[i] = policy(beliefs[i])
            beliefs[i] = node.action_update(actions[i], beliefs[i])

    return cycle


def time_per_cycle(step: Callable[[], None], cycles: int, repeats: int) -> list[float]:
    """Seconds per cycle, one figure per repeat."""
    figures = []
    for _ in range(repeats):
        start = time.perf_counter()
        for _ in range(cycles):
            step()
        figures.append((time.perf_counter() - start) / cycles)
    return figures


def measure(name: str, h: CognitiveHierarchy, cycles: int, repeats: int) -> None:
    state = {"x": ActiveHierarchy.initial(h)}

    def framework() -> None:
        state["x"] = update(state["x"])

    beliefs = [n.initial_belief for n in h.nodes]
    actions: list[Any] = [frozenset()] * len(h.nodes)
    cycle = direct_cycle(h)
    framework_times, direct_times = [], []
    for _ in range(repeats):  # interleaved, so both see the same machine load
        framework_times += time_per_cycle(framework, cycles, 1)
        direct_times += time_per_cycle(lambda: cycle(beliefs, actions), cycles, 1)
    n = len(h.nodes)
    f, d = statistics.median(framework_times), statistics.median(direct_times)
    # The overhead is a small difference of two noisy times: the median of the paired
    # differences (each pair run back to back, under the same load) is the steadier figure.
    overhead = statistics.median(a - b for a, b in zip(framework_times, direct_times, strict=True))

    def spread(xs: list[float]) -> str:
        q = statistics.quantiles(xs, n=10)
        return f"p10-p90 {q[0] * 1e6:.1f}-{q[-1] * 1e6:.1f} µs"

    print(f"{name} ({n} nodes, {len(h.connections)} connections, median of {repeats} x {cycles})")
    print(
        f"  Update:             {f * 1e6:9.1f} µs/cycle  {1 / f:9.0f} cycles/s  "
        f"({spread(framework_times)})"
    )
    print(
        f"  baseline (no framework): {d * 1e6:4.1f} µs/cycle  {1 / d:9.0f} cycles/s  "
        f"({spread(direct_times)})"
    )
    print(
        f"  framework overhead: {overhead / n * 1e6:9.2f} µs per node per cycle "
        f"(target < 5), Update/baseline = {f / d:.2f}x"
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--quick", action="store_true", help="a short smoke run")
    parser.add_argument("--layers", type=int, default=7)
    parser.add_argument("--width", type=int, default=7)
    args = parser.parse_args()
    repeats, cycles = (5, 50) if args.quick else (41, 200)
    measure("parking", parking_hierarchy(ParkingSettings()), cycles, repeats)
    measure(
        f"layered {args.layers}x{args.width}", layered(args.layers, args.width), cycles, repeats
    )


if __name__ == "__main__":
    main()
