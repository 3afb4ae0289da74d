"""Symbolic-world throughput: TR cycles per second over complete multi-tower runs.

Each run: the two-arm program builds four towers from 16 blocks scattered over the three
tables while a human interferes for the first 20 s (seeded), 0.25 s per cycle, until every
tower stands. A cycle is one update of the tower hierarchy (the symbolic world N0 under the
TR node, as ``towers-symbolic`` runs it): the world's percepts up to the TR node, a
reaction, the action set down to the world, one world step. Two baselines run in the same
process: the recorded action sets replayed through a fresh world with the same human (it
costs everything but the TR interpreter; the ratio says how much of the loop the interpreter
is), and the same agent driven by a bare loop with no formalism around it (the difference
per cycle is what the hierarchy's update costs).

    .venv/bin/python bench/tr_throughput.py [--quick]
"""

from __future__ import annotations

import argparse
import random
import statistics
import time
from pathlib import Path
from typing import Any

from cogbaxter.hierarchy import ActiveHierarchy, Observer, Policy, update
from cogbaxter.scenarios.symbolic_run import scattered_layout, tower_hierarchy, tower_task
from cogbaxter.symbolic_world import Human, SymbolicWorld
from cogbaxter.symbolic_world.node import SymbolicEnvironment
from cogbaxter.tr import Agent, load_file
from cogbaxter.tr.naming import fact_to_term, term_to_action
from cogbaxter.tr.node import PerceptFilter

PROGRAM = Path(__file__).resolve().parents[1] / "python/cogbaxter/data/programs/two_arm_towers.qlg"
TOWERS = (
    ("t1", "ABCD", "left"),
    ("t2", "EFGH", "left"),
    ("t3", "IJKL", "right"),
    ("t4", "MNOP", "right"),
)
DT = 0.25


def setting(seed: int) -> tuple[SymbolicWorld, Human]:
    blocks = [b for _, letters, _ in TOWERS for b in letters]
    world = SymbolicWorld(scattered_layout(blocks, random.Random(seed)), seed=seed)
    goals = [(letters, f"{arm}_table") for _, letters, arm in TOWERS]
    return world, Human(rate=0.2, until=20.0, seed=seed, goals=goals)


class _Sent(Observer):
    """Keeps the action set the world was tasked with in every cycle."""

    def __init__(self) -> None:
        self.sent: list[list[tuple[str, ...]]] = []

    def on_action(
        self,
        node: str,
        task_parameters: frozenset[Any],
        policy: Policy[Any, Any],
        actions: frozenset[Any],
        belief: Any,
    ) -> None:
        if node == "world":
            self.sent.append(list(actions))


def built(world: SymbolicWorld) -> bool:
    return all(world.tower_built(letters, f"{arm}_table") for _, letters, arm in TOWERS)


def tasks() -> list[Any]:
    return [tower_task(name, letters, f"{arm}_table", arm) for name, letters, arm in TOWERS]


def with_tr(program: Any, seed: int) -> tuple[int, float, list[list[tuple[str, ...]]]]:
    """Runs the hierarchy to completion; returns cycles, seconds and every cycle's actions."""
    world, human = setting(seed)
    start = time.perf_counter()
    x = ActiveHierarchy.initial(
        tower_hierarchy(program, SymbolicEnvironment(world, human, DT), tasks())
    )
    observer = _Sent()
    while world.time < 1000.0:
        x = update(x, observer)
        if not observer.sent[-1] and built(world):
            break
    return len(observer.sent), time.perf_counter() - start, observer.sent


def bare_loop(program: Any, seed: int) -> tuple[int, float]:
    """The same closed loop written by hand around the agent: cycles and seconds."""
    world, human = setting(seed)
    start = time.perf_counter()
    agent = Agent(program)
    for task in tasks():
        agent.start_task(task.call, task.name)
    declared = PerceptFilter(program)
    cycles = 0
    human.act(world)
    while world.time < 1000.0:
        agent.set_percepts([fact_to_term(f) for f in sorted(declared(world.percepts()))])
        actions = [term_to_action(a) for a in agent.react(world.time).action_set]
        cycles += 1
        world.step(DT, actions)
        human.act(world)
        if not actions and built(world):
            break
    return cycles, time.perf_counter() - start


def without_tr(program: Any, seed: int, sent: list[list[tuple[str, ...]]]) -> float:
    world, human = setting(seed)
    declared = PerceptFilter(program)
    start = time.perf_counter()
    human.act(world)
    for actions in sent:
        [fact_to_term(f) for f in sorted(declared(world.percepts()))]
        world.step(DT, actions)
        human.act(world)
    return time.perf_counter() - start


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="a short smoke run")
    parser.add_argument("--runs", type=int, default=12)
    args = parser.parse_args()
    runs = 2 if args.quick else args.runs
    program = load_file(PROGRAM)
    rates, ratios, cycles_total, simulated = [], [], 0, []
    bare_rates, overheads, costs = [], [], []
    for seed in range(runs):
        cycles, seconds, sent = with_tr(program, seed)
        baseline = without_tr(program, seed, sent)
        bare_cycles, bare_seconds = bare_loop(program, seed)
        rates.append(cycles / seconds)
        ratios.append(seconds / baseline)
        bare_rates.append(bare_cycles / bare_seconds)
        overheads.append((seconds / cycles) / (bare_seconds / bare_cycles))
        costs.append(1e6 * (seconds / cycles - bare_seconds / bare_cycles))
        cycles_total += cycles
        simulated.append(cycles * DT)
    rates.sort()
    bare_rates.sort()
    costs.sort()
    print(
        f"{runs} complete runs: four towers, two arms, 16 blocks, human for 20 s; "
        f"{cycles_total} cycles, {statistics.median(simulated):.0f} simulated s per run "
        f"(median)"
    )
    print(
        f"  the tower hierarchy under update: median {statistics.median(rates):.0f} cycles/s "
        f"(spread {rates[0]:.0f} - {rates[-1]:.0f})"
    )
    print(
        f"  the same agent in a bare hand-written loop (baseline): median "
        f"{statistics.median(bare_rates):.0f} cycles/s (spread {bare_rates[0]:.0f} - "
        f"{bare_rates[-1]:.0f}); update / bare loop, time per cycle = "
        f"{statistics.median(overheads):.2f}x, {statistics.median(costs):+.0f} us per cycle "
        f"(spread {costs[0]:+.0f} - {costs[-1]:+.0f})"
    )
    print(
        f"  the same loop replaying the recorded actions without TR (baseline): "
        f"loop with TR / baseline = {statistics.median(ratios):.1f}x"
    )
    print(
        f"  real-time factor at 20 Hz (the hierarchy's camera rate): "
        f"{statistics.median(rates) / 20:.0f}x"
    )


if __name__ == "__main__":
    main()
