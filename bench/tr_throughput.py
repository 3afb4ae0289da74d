"""Symbolic-world throughput: TR cycles per second over complete multi-tower runs.

Each run: the two-arm program builds four towers from 16 blocks scattered over the three
tables while a human interferes for the first 20 s (seeded), 0.25 s per cycle, until every
tower stands. A cycle is the whole closed loop: the world's percepts to the agent, a
reaction, the action set back to the world, one world step. The same-run baseline replays
the recorded action sets through a fresh world with the same human, so it costs everything
but the TR interpreter; the ratio says how much of the loop the interpreter is.

    .venv/bin/python bench/tr_throughput.py [--quick]
"""

from __future__ import annotations

import argparse
import random
import statistics
import time
from pathlib import Path

from cogbaxter.scenarios.symbolic_run import tower_task
from cogbaxter.scenarios.towers_symbolic import scattered_layout
from cogbaxter.tr import Agent, load_file
from cogbaxter.tr.naming import fact_to_term, term_to_action
from cogbaxter.world.symbolic import Human, SymbolicWorld

PROGRAM = Path(__file__).resolve().parents[1] / "python/cogbaxter/tr/programs/two_arm_towers.qlg"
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


def with_tr(program: object, seed: int) -> tuple[int, float, list[list[tuple[str, ...]]]]:
    """Runs to completion; returns cycles, seconds and the action set of every cycle."""
    world, human = setting(seed)
    agent = Agent(program)  # type: ignore[arg-type]
    for name, letters, arm in TOWERS:
        agent.start_task(tower_task(name, letters, f"{arm}_table", arm).call, name)
    sent: list[list[tuple[str, ...]]] = []
    start = time.perf_counter()
    while world.time < 1000.0:
        human.act(world)
        agent.set_percepts([fact_to_term(f) for f in world.percepts() if f[0] != "over_home"])
        reaction = agent.react(world.time)
        actions = [term_to_action(a) for a in reaction.action_set]
        sent.append(actions)
        if not actions and all(
            world.tower_built(letters, f"{arm}_table") for _, letters, arm in TOWERS
        ):
            break
        world.step(DT, actions)
    return len(sent), time.perf_counter() - start, sent


def without_tr(seed: int, sent: list[list[tuple[str, ...]]]) -> float:
    world, human = setting(seed)
    start = time.perf_counter()
    for actions in sent:
        human.act(world)
        [fact_to_term(f) for f in world.percepts() if f[0] != "over_home"]
        world.step(DT, actions)
    return time.perf_counter() - start


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="a short smoke run")
    parser.add_argument("--runs", type=int, default=12)
    args = parser.parse_args()
    runs = 2 if args.quick else args.runs
    program = load_file(PROGRAM)
    rates, ratios, cycles_total, simulated = [], [], 0, []
    for seed in range(runs):
        cycles, seconds, sent = with_tr(program, seed)
        baseline = without_tr(seed, sent)
        rates.append(cycles / seconds)
        ratios.append(seconds / baseline)
        cycles_total += cycles
        simulated.append(cycles * DT)
    rates.sort()
    print(
        f"{runs} complete runs: four towers, two arms, 16 blocks, human for 20 s; "
        f"{cycles_total} cycles, {statistics.median(simulated):.0f} simulated s per run "
        f"(median)"
    )
    print(
        f"  closed loop with the TR agent: median {statistics.median(rates):.0f} cycles/s "
        f"(spread {rates[0]:.0f} - {rates[-1]:.0f})"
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
