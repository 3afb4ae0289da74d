"""Reaction time of the TR interpreter after a one-fact belief change.

Three tower-building tasks (two on the left arm, one on the right) run the two-arm program
over 16 blocks scattered on the three tables. The closed loop runs until the towers are
part built; from that snapshot each sample removes one percept fact (every fact in turn)
and times ``update_percepts`` + ``react``: the time from a percept update to the new action
sets. Measured twice: a full re-evaluation of every task's call chain (``incremental=False``,
what the reference implementation does) and the default, which skips tasks that read
nothing that changed. The same-run baseline is hand-written Python computing, from the same
facts, the part of each tower already in place and the block each tower needs next.

The second part repeats the reference implementation's own latency measurement (see
``tests/python/tr/oracle/README.md``): its two-arm program with three tasks on the
sixteen-block scene of the ``two_arm_towers.sixteen`` trace, alternating between the scene's
first two percept sets (block b on the shared table, then held by the right arm), each of
which changes a task's action.

    .venv/bin/python bench/tr_reaction.py [--quick]
"""

from __future__ import annotations

import argparse
import json
import random
import statistics
import time
from pathlib import Path

from cogbaxter.scenarios.symbolic_run import scattered_layout, tower_task
from cogbaxter.symbolic_world import SymbolicWorld
from cogbaxter.tr import Agent, load_file
from cogbaxter.tr.naming import fact_to_term, term_to_action

ROOT = Path(__file__).resolve().parents[1]
PROGRAM = ROOT / "python/cogbaxter/data/programs/two_arm_towers.qlg"
ORACLE = ROOT / "tests/python/tr/oracle"
REFERENCE_SCENE_MS = {"updates": 0.99, "all": 3.36}  # oracle README, this machine
TOWERS = (("t1", "ABCDE", "left"), ("t2", "FGHIJ", "left"), ("t3", "KLMNOP", "right"))
REFERENCE_MS = 0.8  # TeleoR, percept update to next action message over Pedro (REFERENCE.md)
TARGET_MS = 0.5


def python_decision(facts: list[tuple[str, ...]]) -> list[tuple[int, str | None]]:
    """For each tower: how many blocks stand in place from the bottom, and the next block."""
    on = {f[1]: f[2] for f in facts if f[0] == "on"}
    on_table = {f[1]: f[2] for f in facts if f[0] == "on_table"}
    covered = set(on.values())
    decisions = []
    for _, letters, arm in TOWERS:
        table = f"{arm}_table"
        blocks = [b.lower() for b in letters]
        placed = 0
        below = None
        for block in reversed(blocks):
            if (below is None and on_table.get(block) == table) or (
                below is not None and on.get(block) == below
            ):
                placed += 1
                below = block
            else:
                break
        following = blocks[len(blocks) - placed - 1] if placed < len(blocks) else None
        decisions.append((placed, following if following not in covered else None))
    return decisions


def mid_run(program: object, seed: int, cycles: int) -> tuple[Agent, SymbolicWorld]:
    tasks = [tower_task(name, letters, f"{arm}_table", arm) for name, letters, arm in TOWERS]
    blocks = [b for _, letters, _ in TOWERS for b in letters]
    world = SymbolicWorld(scattered_layout(blocks, random.Random(seed)))
    agent = Agent(program)  # type: ignore[arg-type]
    for task in tasks:
        agent.start_task(task.call, task.name)
    for _ in range(cycles):
        agent.set_percepts([fact_to_term(f) for f in world.percepts() if f[0] != "over_home"])
        reaction = agent.react(world.time)
        world.step(0.25, [term_to_action(a) for a in reaction.action_set])
    return agent, world


def measure(
    program: object, agent: Agent, world: SymbolicWorld, incremental: bool, repeats: int
) -> list[float]:
    facts = [fact_to_term(f) for f in world.percepts() if f[0] != "over_home"]
    agent.set_percepts(facts)
    agent.react(world.time)
    snapshot = agent.state.copy()
    timer = Agent(program, state=snapshot.copy(), incremental=incremental)  # type: ignore[arg-type]
    times = []
    now = world.time + 0.25
    for _ in range(repeats):
        for fact in facts:
            timer.state = snapshot.copy()
            start = time.perf_counter()
            timer.update_percepts(remove=[fact])
            timer.react(now)
            times.append(time.perf_counter() - start)
    return times


def reference_scene(incremental: bool, repeats: int) -> list[float]:
    """Times the alternation the reference was measured on, with its program and scene."""
    trace = json.loads((ORACLE / "two_arm_towers.sixteen.json").read_text())
    program = load_file(ORACLE / trace["program"])
    agent = Agent(program, incremental=incremental)
    for call, name in zip(trace["tasks"], trace["task_names"], strict=True):
        agent.start_task(call, name)
    first, second = (trace["steps"][i]["percepts"] for i in (0, 1))
    agent.set_percepts(first)
    agent.react(0.0)
    times = []
    now = 0.0
    for index in range(repeats):
        now += 1.0
        start = time.perf_counter()
        agent.set_percepts(second if index % 2 == 0 else first)
        reaction = agent.react(now)
        times.append(time.perf_counter() - start)
        assert reaction.changed, "each percept change changes a task's actions"
    return times


def summary(times: list[float]) -> str:
    ordered = sorted(times)
    quartile = len(ordered) // 4
    return (
        f"median {statistics.median(ordered) * 1e3:.3f} ms "
        f"(25-75% {ordered[quartile] * 1e3:.3f} - {ordered[-quartile - 1] * 1e3:.3f} ms, "
        f"max {ordered[-1] * 1e3:.3f} ms)"
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="a short smoke run")
    parser.add_argument("--repeats", type=int, default=40)
    parser.add_argument("--seed", type=int, default=7)
    args = parser.parse_args()
    repeats = 3 if args.quick else args.repeats
    program = load_file(PROGRAM)
    agent, world = mid_run(program, args.seed, cycles=40)
    chains = {name: [str(f) for f in agent.chain(name)] for name in agent.task_names}
    full = measure(program, agent, world, incremental=False, repeats=repeats)
    fast = measure(program, agent, world, incremental=True, repeats=repeats)
    facts = [f for f in world.percepts() if f[0] != "over_home"]
    baseline = []
    for _ in range(repeats * len(facts)):
        start = time.perf_counter()
        python_decision(facts)
        baseline.append(time.perf_counter() - start)
    print(
        f"three tasks, two arms, 16 blocks, t = {world.time:.2f} s into the run; "
        f"{len(facts)} one-fact changes x {repeats}"
    )
    for name, chain in chains.items():
        print(f"  {name}: {' > '.join(chain)}")
    full_median = statistics.median(full)
    print(f"  full re-evaluation:    {summary(full)}")
    print(f"  incremental (default): {summary(fast)}")
    print(
        f"  hand-written Python next-block decision (baseline): {summary(baseline)}; "
        f"full / baseline = {full_median / statistics.median(baseline):.1f}x, "
        f"incremental / baseline = "
        f"{statistics.median(fast) / statistics.median(baseline):.1f}x"
    )
    print(
        f"  target median <= {TARGET_MS} ms for a full re-evaluation: "
        + ("met" if full_median * 1e3 <= TARGET_MS else "NOT met")
        + f"; reference TeleoR: about {REFERENCE_MS} ms from percept update to action"
    )
    if not ORACLE.exists():
        return
    count = 20 if args.quick else 400
    scene_full = reference_scene(incremental=False, repeats=count)
    scene_fast = reference_scene(incremental=True, repeats=count)
    print(
        f"reference scene (two_arm_towers.sixteen, the oracle's program), {count} "
        "alternations, full percept sets"
    )
    print(f"  full re-evaluation:    {summary(scene_full)}")
    print(f"  incremental (default): {summary(scene_fast)}")
    print(
        "  the reference TeleoR measured on this machine, percept message to first action "
        f"message over Pedro: {REFERENCE_SCENE_MS['updates']} ms with 'updates', "
        f"{REFERENCE_SCENE_MS['all']} ms with 'all'; full / reference 'updates' = "
        f"{statistics.median(scene_full) * 1e3 / REFERENCE_SCENE_MS['updates']:.2f}"
    )


if __name__ == "__main__":
    main()
