"""A TR agent driving the symbolic blocks world in closed loop, with a human interfering.

Each cycle: the human acts, the world's percepts go to the agent (only those the program
declares), the agent reacts at the world's time, and the world carries out the agent's
action set for one time step. The run records, per task, when its call chain changed (the
rule-firing timeline) and when its tower stood complete, plus what the resource queue
looked like, so tests can check the scheduling properties.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field

from cogbaxter.symbolic_world import Human, SymbolicWorld
from cogbaxter.tr.agent import Agent, ResourceState
from cogbaxter.tr.naming import blocks_term, fact_to_term, term_to_action
from cogbaxter.tr.program import Program
from cogbaxter.tr.terms import format_term


@dataclass(frozen=True)
class LoopTask:
    """A task to run: its name, its procedure call, and optionally the tower it builds.

    A task counts as done when the first rule (the goal) of its call fires with no action
    and, for a tower, the world shows the tower complete.

    Attributes:
        name: the task's name.
        call: the procedure call in TeleoR syntax.
        tower: the tower's blocks (world names, top first) and table, if it builds one.
    """

    name: str
    call: str
    tower: tuple[tuple[str, ...], str] | None = None


def tower_task(name: str, blocks: Sequence[str], table: str, arm: str | None = None) -> LoopTask:
    """The task building ``blocks`` (top first) on ``table``: ``makeTower(arm, [..], table)``
    for two-arm programs, ``makeTower([..])`` when ``arm`` is None."""
    listed = format_term(blocks_term(blocks))
    call = f"makeTower({listed})" if arm is None else f"makeTower({arm}, {listed}, {table})"
    return LoopTask(name, call, (tuple(blocks), table))


@dataclass(frozen=True)
class TimelineEntry:
    """A change of a task's call chain: the time, the chain and the task's actions."""

    time: float
    task: str
    chain: tuple[str, ...]
    actions: tuple[str, ...]


@dataclass
class TowerRun:
    """What happened in a run.

    Attributes:
        done: for each task, the time its tower first stood complete with the task idle.
        timeline: every change of a task's call chain.
        errors: tasks that ended with an error, as messages.
        cycles: reactions performed.
        time: simulated seconds at the end.
        wall: wall-clock seconds spent (agent and world).
        clashes: world steps in which both arms worked over the shared table.
        violations: scheduling-property violations seen (overlapping holders, queue jumps).
    """

    done: dict[str, float] = field(default_factory=dict)
    timeline: list[TimelineEntry] = field(default_factory=list)
    errors: list[str] = field(default_factory=list)
    cycles: int = 0
    time: float = 0.0
    wall: float = 0.0
    clashes: int = 0
    violations: list[str] = field(default_factory=list)

    @property
    def all_done(self) -> bool:
        """Whether every task finished."""
        return not self.errors and bool(self.done)


def scheduling_violations(
    before: ResourceState,
    after: ResourceState,
    overlap: Callable[[tuple[object, ...], tuple[object, ...]], bool],
) -> list[str]:
    """Checks one reaction against the scheduling rules.

    No two running tasks hold overlapping resources; a task that started running did not
    jump ahead of a task queued before it that still waits for an overlapping resource.
    """
    found = []
    running = list(after.running)
    for index, (task, resources) in enumerate(running):
        for other, others in running[index + 1 :]:
            if resources and others and overlap(resources, others):
                found.append(f"{task} and {other} both hold {resources} / {others}")
    was_running = {task for task, _ in before.running}
    queue_before = [task for task, _ in before.waiting]
    still_waiting = dict(after.waiting)
    for task, resources in after.running:
        if task in was_running or task not in queue_before:
            continue
        for ahead in queue_before[: queue_before.index(task)]:
            wanted = still_waiting.get(ahead)
            if wanted and overlap(wanted, resources):
                found.append(f"{task} jumped ahead of {ahead} for {resources}")
    return found


def _record(result: TowerRun, agent: Agent, rechained: frozenset[str], now: float) -> None:
    for name in sorted(rechained):
        if name in agent.state.tasks:
            result.timeline.append(
                TimelineEntry(
                    now,
                    name,
                    tuple(str(f) for f in agent.chain(name)),
                    tuple(format_term(a) for a in agent.actions[name]),
                )
            )


def _done(agent: Agent, name: str, task: LoopTask, world: SymbolicWorld) -> bool:
    chain = agent.chain(name)
    if agent.actions[name] or not chain or chain[0].rule != 1:
        return False
    return task.tower is None or world.tower_built(*task.tower)


def run_towers(
    program: Program,
    world: SymbolicWorld,
    tasks: Sequence[LoopTask],
    *,
    human: Human | None = None,
    dt: float = 0.25,
    until: float = 600.0,
    check_scheduling: bool = False,
    record: bool = True,
    on_cycle: Callable[[Agent, SymbolicWorld], None] | None = None,
) -> TowerRun:
    """Runs the tasks until every one is done (or ``until`` seconds).

    Raises:
        ValueError: for bad tasks or a non-positive ``dt``.
    """
    if dt <= 0:
        raise ValueError(f"dt must be positive, got {dt}")
    agent = Agent(program)
    for task in tasks:
        agent.start_task(task.call, task.name)
    goals: Mapping[str, LoopTask] = {task.name: task for task in tasks}
    declared = {
        (name, arity)
        for name, arity in program.symbols.relations
        if program.declares_percept(name, arity)
    }
    result = TowerRun()
    started = time.perf_counter()
    while world.time <= until:
        if human is not None:
            human.act(world)
        percepts = [
            fact_to_term(fact) for fact in world.percepts() if (fact[0], len(fact) - 1) in declared
        ]
        agent.set_percepts(percepts)
        before = agent.resources if check_scheduling else None
        reaction = agent.react(world.time)
        result.cycles += 1
        if before is not None:
            result.violations.extend(
                f"t={world.time:g}: {problem}"
                for problem in scheduling_violations(before, agent.resources, agent.overlap)
            )
        result.errors.extend(str(error) for error in reaction.errors)
        if record:
            _record(result, agent, reaction.rechained, world.time)
        for name, task in goals.items():
            if (
                name not in result.done
                and name in agent.state.tasks
                and _done(agent, name, task, world)
            ):
                result.done[name] = world.time
        if on_cycle is not None:
            on_cycle(agent, world)
        if result.errors or (len(result.done) == len(goals) and not reaction.action_set):
            break
        world.step(dt, [term_to_action(action) for action in reaction.action_set])
    result.time = world.time
    result.wall = time.perf_counter() - started
    result.clashes = world.clashes
    return result
