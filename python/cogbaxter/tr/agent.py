"""A TeleoR agent: a program plus the state that runs it, and the Python API to drive it.

The state (:class:`AgentState`) is plain data: the belief store, every task's call chain,
the resource queue, what the robot was last told. A :class:`~cogbaxter.tr.program.Program`
is never modified, so the state is all that changes from one reaction to the next, and a
copy of it is a complete snapshot.

A reaction (:meth:`Agent.react`) follows the reference implementation's evaluation loop:
when the beliefs changed (new percepts, a task started or killed, ``++`` updates), every
task's chain is re-evaluated; when only time moved on, just the tasks whose ``min_time`` or
timed-sequence step ran out. ``++`` updates are applied after all tasks have been
re-evaluated; if they change the beliefs, another round follows.

Two things make reactions cheap. Tasks whose evaluation read nothing that changed are
skipped: every belief-store lookup records the relation and the arguments it was called
with, so a changed fact that matches none of a task's lookups cannot change what the task
does (resource and task introspection and ``now()`` are tracked the same way). And the
compiled guards are fast.

Time comes from the caller: pass ``now`` to :meth:`Agent.react`, or give the agent a clock
(any zero-argument callable returning seconds). Simulated and real time work the same.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass, field
from typing import Any

from cogbaxter.tr.beliefs import Beliefs, Fact
from cogbaxter.tr.evaluator import (
    INF,
    Change,
    Evaluation,
    Frame,
    NoMatchingRuleError,
    RuleFrame,
    TimedFrame,
    Update,
    WaitFrame,
    next_deadline,
)
from cogbaxter.tr.memo import MemoTable
from cogbaxter.tr.procedures import ProcedureCode
from cogbaxter.tr.program import Program
from cogbaxter.tr.runtime import EvalError, deep_recursion, stop_continuation
from cogbaxter.tr.scheduler import ALL_RESOURCES, ResourceQueue, default_overlap
from cogbaxter.tr.symbols import OVERLAP_HOOK
from cogbaxter.tr.terms import NIL, Term, atom, format_term, intern_term, make_list, resolve

_MAX_ROUNDS = 100
_MASKS = {n: [[(mask >> i) & 1 for i in range(n)] for mask in range(1 << n)] for n in range(5)}


@dataclass(frozen=True)
class TaskError:
    """Why a task ended: no rule fired, or a guard or action raised.

    Attributes:
        task: the task's name.
        call: the procedure call with no applicable rule (or the task's call).
        message: what went wrong.
        time: when.
        beliefs: the belief store at that moment, one fact per entry.
    """

    task: str
    call: Term
    message: str
    time: float
    beliefs: tuple[str, ...]

    def __str__(self) -> str:
        facts = ", ".join(self.beliefs) if self.beliefs else "(none)"
        return (
            f"task {self.task} ended at t={self.time:g}: {self.message} "
            f"(in {format_term(self.call)}); beliefs: {facts}"
        )


@dataclass(frozen=True)
class Firing:
    """One level of a task's call chain, as shown in traces.

    Attributes:
        call: the procedure call at this level.
        rule: the 1-based number of the fired rule (None while waiting for resources).
        status: ``fired``, ``refired``, ``continued`` or ``waiting``.
        line: the rule's source line (0 while waiting).
        text: the rule's first source line.
        step: for a timed sequence, the 1-based current step.
    """

    call: Term
    rule: int | None
    status: str
    line: int
    text: str
    step: int | None = None

    def __str__(self) -> str:
        if self.rule is None:
            return f"{format_term(self.call)} waiting for resources"
        where = f"rule {self.rule}" + (f" step {self.step}" if self.step else "")
        return f"{format_term(self.call)} {where} {self.status}"


@dataclass(frozen=True)
class ResourceState:
    """Who holds which resources and who waits, in queue order."""

    running: tuple[tuple[str, tuple[Term, ...]], ...]
    waiting: tuple[tuple[str, tuple[Term, ...]], ...]

    def holder(self, resource: Term) -> str | None:
        """The running task holding ``resource``, if any."""
        for task, resources in self.running:
            if resource in resources or ALL_RESOURCES in resources:
                return task
        return None


@dataclass(frozen=True)
class Reaction:
    """The outcome of one reaction.

    Attributes:
        time: the reaction's time.
        actions: every running task's current robotic actions.
        changed: tasks whose action set changed (the robot is told their new sets).
        rechained: tasks whose call chain changed (a rule fired or refired).
        started: actions in the union of all tasks' actions that were not in it before.
        stopped: actions that left the union.
        errors: tasks that ended with an error in this reaction.
        rounds: evaluation rounds run (0 when nothing was due).
    """

    time: float
    actions: Mapping[str, tuple[Term, ...]]
    changed: frozenset[str]
    rechained: frozenset[str]
    started: frozenset[Term]
    stopped: frozenset[Term]
    errors: tuple[TaskError, ...]
    rounds: int

    @property
    def action_set(self) -> frozenset[Term]:
        """The union of every task's actions."""
        return frozenset(a for actions in self.actions.values() for a in actions)


@dataclass
class TaskState:
    """One task: its call, its chain, its actions and what its last evaluation read."""

    name: str
    call: Term
    started: float
    stack: tuple[Frame, ...] = ()
    statuses: tuple[str, ...] = ()
    actions: tuple[Term, ...] = ()
    timeout: float = INF
    deps: frozenset[Any] | set[Any] = frozenset()
    seen_epochs: tuple[int, int] = (-1, -1)
    stale: bool = True
    version: int = 0

    def copy(self) -> TaskState:
        """A copy (frames and terms are immutable and shared)."""
        return TaskState(
            self.name,
            self.call,
            self.started,
            self.stack,
            self.statuses,
            self.actions,
            self.timeout,
            self.deps,
            self.seen_epochs,
            self.stale,
            self.version,
        )


@dataclass
class AgentState:
    """Everything that changes while a program runs; a copy is a full snapshot."""

    beliefs: Beliefs
    tasks: dict[str, TaskState] = field(default_factory=dict)
    queue: ResourceQueue = field(default_factory=ResourceQueue)
    starts: list[tuple[str, Term]] = field(default_factory=list)
    kills: list[str] = field(default_factory=list)
    told: dict[str, tuple[Term, ...]] = field(default_factory=dict)
    errors: list[TaskError] = field(default_factory=list)
    time: float | None = None
    task_epoch: int = 0
    names_used: int = 0
    beliefs_changed: bool = False
    memo: MemoTable = field(default_factory=dict)

    def copy(self) -> AgentState:
        """An independent copy."""
        return AgentState(
            self.beliefs.copy(),
            {name: task.copy() for name, task in self.tasks.items()},
            self.queue.copy(),
            list(self.starts),
            list(self.kills),
            dict(self.told),
            list(self.errors),
            self.time,
            self.task_epoch,
            self.names_used,
            self.beliefs_changed,
            dict(self.memo),
        )


class _SchedulerView:
    """What task/2, resources/2 and the resource hooks see during a round."""

    def __init__(self, agent: Agent, visited: list[str]) -> None:
        self.agent = agent
        self.visited = visited

    def task_calls(self) -> list[tuple[Term, Term]]:
        return [(name, task.call) for name, task in self.agent.state.tasks.items()]

    def active_resources(self) -> list[tuple[str, tuple[Term, ...]]]:
        return self.agent.state.queue.active()

    def waiting_resources(self) -> list[tuple[str, tuple[Term, ...]]]:
        return self.agent.state.queue.queued()

    def can_run(self, task: str, resources: tuple[Term, ...]) -> bool:
        return self.agent.state.queue.can_run(task, resources, self.visited, self.agent.overlap)

    def release(self, task: str) -> None:
        self.agent.state.queue.release(task)


class Agent:
    """Runs a program's tasks against a belief store.

    Args:
        program: the loaded program.
        clock: a zero-argument callable giving the time in seconds; used by
            :meth:`react` when no time is passed.
        state: a state to continue from (for example a copy of another agent's).
        incremental: skip tasks that read nothing that changed (the default); with False
            every task is re-evaluated whenever the beliefs change, as the reference
            implementation does. Both give the same actions.
    """

    def __init__(
        self,
        program: Program,
        clock: Callable[[], float] | None = None,
        state: AgentState | None = None,
        incremental: bool = True,
    ) -> None:
        self.program = program
        self.clock = clock
        self.incremental = incremental
        self._versions: dict[str, int] = {}
        self.state = state if state is not None else AgentState(program.new_beliefs())
        self._percept_ids = frozenset(
            number
            for key, number in program.machine.relation_ids.items()
            if program.symbols.relations[key].kind == "percept"
        )
        self._overlap = (
            program.relation(OVERLAP_HOOK) if OVERLAP_HOOK in (program.symbols.rules) else None
        )

    # -- tasks ----------------------------------------------------------------------------

    def start_task(self, call: Term | str, name: str | None = None) -> str:
        """Starts a task with a procedure call, e.g. ``"makeTower(left, [a,b], left_table)"``.

        The task is evaluated at the next :meth:`react`.

        Returns:
            The task's name (``name``, or ``task1``, ``task2``, ... when None).

        Raises:
            ValueError: if the call is not a startable procedure with ground arguments of
                the declared types, or the name is taken (a
                :class:`~cogbaxter.tr.program.TermError`, located in the text, when the
                call's text does not parse).
        """
        program = self.program
        term = program.term(call) if isinstance(call, str) else intern_term(resolve(call))
        if type(term) is not tuple or term[0] in ("[|]", "$tuple"):
            raise ValueError(f"a task is a procedure call, not {format_term(term)}")
        key = (term[0], len(term) - 1)
        info = program.symbols.procedures.get(key)
        if info is None:
            raise ValueError(f"{key[0]}/{key[1]} is not a TR procedure of the program")
        if program.has_atomic and info.kind != "tel_start":
            raise ValueError(
                f"{key[0]}/{key[1]} is not declared tel_start: with tel_atomic "
                "procedures, only tel_start procedures start tasks"
            )
        for position, (arg, kind) in enumerate(zip(term[1:], info.types, strict=True), 1):
            if not kind.contains(arg):
                raise ValueError(
                    f"argument {position} of {format_term(term)} is not of type {kind}"
                )
        state = self.state
        taken = set(state.tasks) | {n for n, _ in state.starts}
        if name is None:
            while True:
                state.names_used += 1
                name = f"task{state.names_used}"
                if name not in taken:
                    break
        elif name in taken:
            raise ValueError(f"task name {name!r} is in use")
        name = atom(name)  # task names are atoms to task/2 and resources/2
        state.starts.append((name, term))
        return name

    def kill_task(self, name: str) -> None:
        """Kills a task: its actions stop at the next :meth:`react`.

        Raises:
            ValueError: if there is no such task.
        """
        state = self.state
        pending = [n for n, _ in state.starts]
        if name in pending:
            state.starts = [(n, c) for n, c in state.starts if n != name]
            return
        if name not in state.tasks or name in state.kills:
            raise ValueError(f"no task named {name!r}")
        state.kills.append(name)

    @property
    def task_names(self) -> tuple[str, ...]:
        """The running tasks, in the order they were started."""
        return tuple(self.state.tasks)

    # -- beliefs --------------------------------------------------------------------------

    def set_percepts(self, percepts: Iterable[Term | str]) -> int:
        """Replaces the percepts with a complete new set (TeleoR's ``all`` convention).

        Percepts no longer present are forgotten; new ones are added in the given order.
        Facts of ``dyn`` relations are untouched.

        Returns:
            How many facts changed.

        Raises:
            ValueError: for a fact that is not a ground percept of the declared types (a
                :class:`~cogbaxter.tr.program.TermError`, located in the text, when its text
                does not parse).
        """
        program = self.program
        wanted: dict[tuple[int, Fact], None] = {}
        for percept in percepts:
            relation, fact = program.fact(percept)
            if relation not in self._percept_ids:
                raise ValueError(
                    f"{format_term(program.fact_term(relation, fact))} is a dyn fact, not a percept"
                )
            wanted[(relation, fact)] = None
        beliefs = self.state.beliefs
        forgets = [
            (relation, fact)
            for relation in sorted(self._percept_ids)
            for fact in beliefs.facts(relation)
            if (relation, fact) not in wanted
        ]
        remembers = [entry for entry in wanted if not beliefs.contains(*entry)]
        return self._change(forgets, remembers, front=True)

    def update_percepts(
        self, add: Iterable[Term | str] = (), remove: Iterable[Term | str] = ()
    ) -> int:
        """Changes some percepts (TeleoR's ``updates`` convention): forget, then add.

        Returns:
            How many facts changed.

        Raises:
            ValueError: as :meth:`set_percepts` does.
        """
        program = self.program
        forgets = [program.fact(p) for p in remove]
        remembers = [program.fact(p) for p in add]
        for relation, fact in forgets + remembers:
            if relation not in self._percept_ids:
                raise ValueError(
                    f"{format_term(program.fact_term(relation, fact))} is not a percept"
                )
        return self._change(forgets, remembers, front=True)

    def remember(self, facts: Iterable[Term | str]) -> int:
        """Adds facts (of percept or dyn relations) at the back, like QuLog's remember."""
        return self._change([], [self.program.fact(f) for f in facts], front=False)

    def forget(self, facts: Iterable[Term | str]) -> int:
        """Removes facts (ground) from the belief store, like QuLog's forget."""
        return self._change([self.program.fact(f) for f in facts], [], front=False)

    def beliefs(self) -> list[Term]:
        """Every fact in the belief store, relation by relation, in query order."""
        program = self.program
        return [
            program.fact_term(relation, fact) for relation, fact in self.state.beliefs.all_facts()
        ]

    def _change(
        self, forgets: list[tuple[int, Fact]], remembers: list[tuple[int, Fact]], front: bool
    ) -> int:
        beliefs = self.state.beliefs
        changes = [entry for entry in forgets if beliefs.remove(*entry)]
        changes += [entry for entry in remembers if beliefs.add(*entry, front=front)]
        if changes:
            beliefs.refresh()
            self._note_changes(changes)
        return len(changes)

    def _note_changes(self, changes: list[tuple[int, Fact]]) -> None:
        memo = self.state.memo
        for key in [key for key, (_, deps) in memo.items() if _touches(deps, changes)]:
            del memo[key]
        self.state.beliefs_changed = True
        for task in self.state.tasks.values():
            if not task.stale and _affected(task.deps, changes):
                task.stale = True

    # -- reacting -------------------------------------------------------------------------

    def react(self, now: float | None = None) -> Reaction:
        """Re-evaluates what is due at time ``now`` (default: the agent's clock).

        Raises:
            ValueError: without ``now`` and without a clock, if the time is not finite, or if
                it goes backwards.
            EvalError: if ``++`` updates keep changing the beliefs for 100 rounds.
        """
        if now is None:
            if self.clock is None:
                raise ValueError("react() needs the time: pass now= or give the agent a clock")
            now = float(self.clock())
        if not math.isfinite(now):
            raise ValueError(f"react() needs a finite time, not {now}")
        state = self.state
        if state.time is not None and now < state.time:
            raise ValueError(f"time went backwards: {now} after {state.time}")
        with deep_recursion():
            return self._react(now)

    def _react(self, now: float) -> Reaction:
        state = self.state
        state.time = now
        errors_before = len(state.errors)
        versions = {name: task.version for name, task in state.tasks.items()}
        self._versions = versions
        trigger = self._admit_and_kill(now)
        if state.beliefs_changed:
            trigger = "beliefs"
        if trigger is None and any(task.timeout <= now for task in state.tasks.values()):
            trigger = "timeout"
        rounds = 0
        while trigger is not None:
            state.beliefs_changed = False
            updates = self._round(trigger, now)
            rounds += 1
            self._apply_updates(updates)
            if state.beliefs_changed:
                if rounds >= _MAX_ROUNDS:
                    raise EvalError(
                        f"++ updates changed the beliefs in {rounds} rounds in a row",
                        ("update_loop",),
                    )
                trigger = "beliefs"
            else:
                trigger = None
        rechained = frozenset(
            name for name, task in state.tasks.items() if versions.get(name) != task.version
        )
        return self._report(now, tuple(state.errors[errors_before:]), rounds, rechained)

    def _admit_and_kill(self, now: float) -> str | None:
        state = self.state
        trigger = None
        for name in state.kills:
            if name in state.tasks:
                self._end(name)
                trigger = "beliefs"
        state.kills = []
        for name, call in state.starts:
            state.tasks[name] = TaskState(name, call, now)
            if self.program.has_atomic:
                state.queue.add(name)
            trigger = "beliefs"
        if state.starts:
            state.task_epoch += 1
            state.starts = []
        return trigger

    def _end(self, name: str) -> None:
        state = self.state
        del state.tasks[name]
        state.queue.remove(name)
        state.task_epoch += 1

    def _round(self, trigger: str, now: float) -> list[Update]:
        state = self.state
        updates: list[Update] = []
        cascade = [trigger == "beliefs"]
        if not self.program.has_atomic:
            visited: list[str] = []
            view = _SchedulerView(self, visited)
            for name in reversed(list(state.tasks)):
                self._visit(name, now, view, updates=updates, cascade=cascade)
            return updates
        queue = state.queue
        visited = []
        view = _SchedulerView(self, visited)
        retry: list[str] = []
        for name in list(queue.running):
            if name not in state.tasks:
                continue
            self._visit(name, now, view, updates=updates, cascade=cascade)
            if name not in state.tasks:
                continue
            if queue.pending(name):
                queue.requeue(name)
                retry.append(name)
            else:
                visited.append(name)
        for name in list(queue.waiting):
            if name in state.tasks and name not in visited and name not in retry:
                self._visit(name, now, view, updates=updates, cascade=cascade)
                if name in state.tasks:
                    visited.append(name)
        for name in retry:
            if name in state.tasks:
                self._visit(name, now, view, updates=updates, cascade=cascade, retry=True)
                visited.append(name)
        return updates

    def _due(self, task: TaskState, now: float, cascade: bool) -> bool:
        if task.timeout <= now:
            return True
        if not cascade:
            return False
        if task.stale or not task.stack or not self.incremental:
            return True
        deps = task.deps
        if ("$time",) in deps:
            return True
        task_epoch, resource_epoch = task.seen_epochs
        if ("$tasks",) in deps and task_epoch != self.state.task_epoch:
            return True
        if ("$resources",) in deps and resource_epoch != self.state.queue.epoch:
            return True
        if self.program.has_atomic:
            return isinstance(task.stack[-1], WaitFrame) or self.state.queue.pending(task.name)
        return False

    def _visit(
        self,
        name: str,
        now: float,
        view: _SchedulerView,
        *,
        updates: list[Update],
        cascade: list[bool],
        retry: bool = False,
    ) -> None:
        state = self.state
        task = state.tasks[name]
        if not retry and not self._due(task, now, cascade[0]):
            if cascade[0] and task.version == self._versions.get(name):
                # Re-evaluating it would continue every level (nothing it read changed).
                task.statuses = _continued(task.stack)
            return
        deps: set[Any] = set()
        program = self.program
        machine = program.machine

        def now_function() -> float:
            deps.add(("$time",))
            return now

        machine.bind(state.beliefs.relations, deps.add, now_function, view, state.memo)
        evaluation = Evaluation(
            program.procedures,
            resources_of=self._resources_of,
            guard_resources=program.has_atomic,
            task=name,
            now=now,
            scheduler=view,
            updates=updates,
        )
        try:
            if retry:
                change = evaluation.retry_wait(task.stack)
            elif not task.stack:
                change = evaluation.start(task.call)
            else:
                change = evaluation.reevaluate(task.stack)
        except NoMatchingRuleError as exc:
            self._fail(task, exc.call, str(exc), now)
            cascade[0] = True
            return
        except (EvalError, RecursionError) as exc:
            message = str(exc) if isinstance(exc, EvalError) else "recursion too deep"
            self._fail(task, task.call, message, now)
            cascade[0] = True
            return
        # The recorded lookups are never modified once stored (copies share them).
        if retry:
            task.deps = task.deps | deps
        else:
            task.deps = deps
            task.stale = False
        task.seen_epochs = (state.task_epoch, state.queue.epoch)
        if change is not None:
            self._apply_change(task, change)
            task.version += 1
            cascade[0] = True
        elif not retry and task.version == self._versions.get(name):
            # Unchanged in this reaction so far: every level continued. (After a change in
            # an earlier round of the same reaction the chain shows that change, as the
            # reference's log does.)
            task.statuses = _continued(task.stack)
        task.timeout = next_deadline(task.stack, now)

    def _apply_change(self, task: TaskState, change: Change) -> None:
        """Installs a new chain; the levels above the change are continued."""
        statuses = []
        for level, frame in enumerate(change.stack):
            if isinstance(frame, WaitFrame):
                statuses.append("waiting")
            elif level < change.level:
                statuses.append("continued")
            elif level == change.level and change.refired:
                statuses.append("refired")
            else:
                statuses.append("fired")
        task.stack = change.stack
        task.statuses = tuple(statuses)
        task.actions = change.actions

    def _fail(self, task: TaskState, call: Term, message: str, now: float) -> None:
        beliefs = tuple(format_term(fact) for fact in self.beliefs())
        self.state.errors.append(TaskError(task.name, call, message, now, beliefs))
        self._end(task.name)

    def _resources_of(self, procedure: ProcedureCode, call: Term) -> tuple[Term, ...]:
        if self.program.symbols.resource_type is None:
            return (ALL_RESOURCES,)
        return tuple(call[1 + position] for position in procedure.resource_args)

    def overlap(self, first: tuple[Term, ...], second: tuple[Term, ...]) -> bool:
        """Whether two resource sets overlap: the program's ``overlapping_resources`` when it
        defines one, else a shared resource."""
        if self._overlap is None:
            return default_overlap(first, second)
        trail = self.program.machine.trail
        mark = len(trail)
        try:
            return self._overlap(make_list(first), make_list(second), stop_continuation) is not None
        finally:
            while len(trail) > mark:
                trail.pop()[0] = None

    def _apply_updates(self, updates: list[Update]) -> None:
        if not updates:
            return
        program = self.program
        machine = program.machine
        unify = machine.ns["unify"]
        trail = machine.trail
        beliefs = self.state.beliefs

        def matching(pattern: Term) -> list[tuple[int, Fact]]:
            pattern = resolve(pattern)
            if type(pattern) is str and pattern != NIL:
                key: tuple[str, int] = (pattern, 0)
                args: tuple[Term, ...] = ()
            else:
                key = (pattern[0], len(pattern) - 1)
                args = pattern[1:]
            relation = machine.relation_ids[key]
            found = []
            for fact in beliefs.facts(relation):
                mark = len(trail)
                if all(unify(a, b) for a, b in zip(args, fact, strict=True)):
                    found.append((relation, fact))
                while len(trail) > mark:
                    trail.pop()[0] = None
            return found

        changes: list[tuple[int, Fact]] = []

        def fact(term: Term) -> tuple[int, Fact]:
            try:
                return program.fact(term)
            except ValueError as exc:
                raise EvalError(f"a ++ update: {exc}", ("type_error", term)) from exc

        for kind, groups in updates:
            if kind == "remember":
                for fact_term in groups[0]:
                    entry = fact(fact_term)
                    if beliefs.add(*entry, front=False):
                        changes.append(entry)
            elif kind == "forget":
                for pattern in groups[0]:
                    for entry in matching(pattern):
                        if beliefs.remove(*entry):
                            changes.append(entry)
            else:
                keep = {fact(fact_term) for fact_term in groups[1]}
                for pattern in groups[0]:
                    for entry in matching(pattern):
                        if entry not in keep and beliefs.remove(*entry):
                            changes.append(entry)
                for fact_term in groups[1]:
                    entry = fact(fact_term)
                    if beliefs.add(*entry, front=False):
                        changes.append(entry)
        if changes:
            beliefs.refresh()
            self._note_changes(changes)

    def _report(
        self, now: float, errors: tuple[TaskError, ...], rounds: int, rechained: frozenset[str]
    ) -> Reaction:
        state = self.state
        before = frozenset(a for actions in state.told.values() for a in actions)
        actions = {name: task.actions for name, task in state.tasks.items()}
        changed = {name for name, acts in actions.items() if state.told.get(name) != acts}
        changed |= {name for name in state.told if name not in actions}
        state.told = dict(actions)
        after = frozenset(a for acts in actions.values() for a in acts)
        return Reaction(
            now,
            actions,
            frozenset(changed),
            rechained,
            after - before,
            before - after,
            errors,
            rounds,
        )

    # -- reading --------------------------------------------------------------------------

    @property
    def actions(self) -> dict[str, tuple[Term, ...]]:
        """Each task's current robotic actions."""
        return {name: task.actions for name, task in self.state.tasks.items()}

    @property
    def action_set(self) -> frozenset[Term]:
        """The union of every task's current robotic actions."""
        return frozenset(a for task in self.state.tasks.values() for a in task.actions)

    @property
    def errors(self) -> tuple[TaskError, ...]:
        """Every task that ended with an error, oldest first."""
        return tuple(self.state.errors)

    @property
    def next_timeout(self) -> float | None:
        """The earliest future time at which a task's min_time or timed step runs out."""
        soonest = min((task.timeout for task in self.state.tasks.values()), default=INF)
        return None if soonest == INF else soonest

    @property
    def resources(self) -> ResourceState:
        """The running tasks with the resources they hold, and the waiting ones."""
        queue = self.state.queue
        return ResourceState(tuple(queue.active()), tuple(queue.queued()))

    def chain(self, task: str) -> tuple[Firing, ...]:
        """A task's call chain after the last reaction, outermost call first.

        Raises:
            ValueError: if there is no such task.
        """
        found = self.state.tasks.get(task)
        if found is None:
            raise ValueError(f"no task named {task!r}")
        firings = []
        statuses = found.statuses or ("fired",) * len(found.stack)
        procedures = self.program.procedures
        for frame, status in zip(found.stack, statuses, strict=False):
            if isinstance(frame, WaitFrame):
                firings.append(Firing(frame.call, None, "waiting", 0, ""))
                continue
            code = procedures[(frame.call[0], len(frame.call) - 1)].rules[frame.rule]
            if isinstance(frame, TimedFrame):
                if firings:
                    previous = firings.pop()
                    firings.append(
                        Firing(
                            previous.call,
                            previous.rule,
                            previous.status,
                            previous.line,
                            previous.text,
                            frame.step + 1,
                        )
                    )
                continue
            assert isinstance(frame, RuleFrame)
            firings.append(Firing(frame.call, code.number, status, code.line, code.text))
        return tuple(firings)

    def query(self, text: str) -> list[dict[str, Term]]:
        """Every solution of a query against the current beliefs (for tests and debugging),
        as variable-name -> value dictionaries, e.g. ``agent.query("on(X, b)")``.

        Raises:
            SourceError: if the query does not parse or check.
            EvalError: if it fails at run time (recursion too deep included).
        """
        machine = self.program.machine
        machine.bind(
            self.state.beliefs.relations,
            set().add,
            lambda: self.state.time or 0.0,
            _SchedulerView(self, []),
            self.state.memo,
        )
        with deep_recursion():
            try:
                names, rows = self.program.solutions(text)
            except RecursionError:
                raise EvalError("recursion too deep", ("recursion_limit",)) from None
        return [dict(zip(names, row, strict=True)) for row in rows]


def _continued(stack: tuple[Frame, ...]) -> tuple[str, ...]:
    return tuple("waiting" if isinstance(frame, WaitFrame) else "continued" for frame in stack)


def _affected(deps: frozenset[Any] | set[Any], changes: list[tuple[int, Fact]]) -> bool:
    """Whether a changed fact matches a lookup a task's evaluation made (a task that has
    recorded nothing yet counts as affected)."""
    return not deps or _touches(deps, changes)


def _touches(deps: frozenset[Any] | set[Any], changes: list[tuple[int, Fact]]) -> bool:
    """Whether a changed fact matches one of the recorded lookups."""
    for relation, fact in changes:
        arity = len(fact)
        masks = _MASKS.get(arity)
        if masks is None:
            for dep in deps:
                if (
                    dep[0] == relation
                    and len(dep) == arity + 1
                    and all(d is None or d == v for d, v in zip(dep[1:], fact, strict=True))
                ):
                    return True
            continue
        for mask in masks:
            key = (
                relation,
                *[None if hidden else value for hidden, value in zip(mask, fact, strict=True)],
            )
            if key in deps:
                return True
    return False
