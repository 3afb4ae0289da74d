"""Re-evaluation of one task's call chain (reference manual sections 1.3 and 6.4).

A task's state is its *call chain*: the stack of frames left by its last evaluation, one per
procedure call from the task's own call down to the rule whose robotic actions the task is
executing. Re-evaluation walks the chain from the top. At each level the procedure's rules
are tried in order against the belief store; the level is *continued* when that finds the
rule already fired there with the same values of its identity variables (or its
``or_while``/``commit_while`` condition holds, or its ``min_time`` has not run out), and
then the next level is examined. The first level that finds another rule (or the same rule
with other values: a *refiring*) replaces itself and everything below with a fresh chain,
whose last rule's actions become the task's actions. If every level is continued nothing
changes and the robot keeps doing what it was doing.

``or_while`` keeps a rule unless an earlier rule fires; ``commit_while`` keeps it even then,
but only within its own procedure: a change higher up still wins. A ``tel_atomic`` call
whose goal (first rule) does not hold may only go on once the scheduler grants its
resources; until then the task waits with no actions. A timed sequence ``[a:5, b:3, c]``
moves to its next step when the current step's time runs out; after a last step with a
duration it starts again.

Frames are immutable values, so a task's chain can be kept, copied and compared freely.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Protocol

from cogbaxter.errors import CogbaxterError
from cogbaxter.tr.procedures import ProcedureCode, RuleCode
from cogbaxter.tr.runtime import EvalError, ground_or_fail
from cogbaxter.tr.terms import Term, format_term

INF = math.inf


@dataclass(frozen=True, slots=True)
class RuleFrame:
    """A fired rule: ``rule`` (0-based) of procedure call ``call``.

    Attributes:
        ids: the values of the rule's identity variables when it fired.
        deadline: when its ``min_time`` runs out (None without min_time).
        in_atomic: an enclosing ``tel_atomic`` call holds the task's resources.
    """

    call: Term
    rule: int
    ids: tuple[Term, ...]
    deadline: float | None
    in_atomic: bool


@dataclass(frozen=True, slots=True)
class TimedFrame:
    """The current step of the timed sequence of a fired rule (the frame above it).

    Attributes:
        step: 0-based step index.
        deadline: when the step's duration runs out (infinite for an open last step).
        in_atomic: whether a procedure-call step runs with resources already held.
    """

    call: Term
    rule: int
    ids: tuple[Term, ...]
    step: int
    deadline: float
    in_atomic: bool


@dataclass(frozen=True, slots=True)
class WaitFrame:
    """The task waits to enter the ``tel_atomic`` call ``call``."""

    call: Term


Frame = RuleFrame | TimedFrame | WaitFrame


class NoMatchingRuleError(CogbaxterError):
    """No rule of a procedure call fires: the task cannot go on.

    Attributes:
        call: the procedure call.
    """

    def __init__(self, call: Term) -> None:
        super().__init__(f"no rule of {format_term(call)} fires")
        self.call = call


class Scheduler(Protocol):
    """What the evaluator needs from the task scheduler."""

    def can_run(self, task: str, resources: tuple[Term, ...]) -> bool:
        """Whether ``task`` may now enter a ``tel_atomic`` call needing ``resources``."""

    def release(self, task: str) -> None:
        """``task`` left its ``tel_atomic`` call: free its resources."""


@dataclass(frozen=True)
class Change:
    """A re-evaluation that changed the chain.

    Attributes:
        stack: the new chain.
        actions: the task's new robotic actions.
        level: the first level that changed (0 = the task's own call).
        refired: that level fired the same rule again with new values.
    """

    stack: tuple[Frame, ...]
    actions: tuple[Term, ...]
    level: int
    refired: bool


Update = tuple[str, tuple[tuple[Term, ...], ...]]


class Evaluation:
    """One re-evaluation of one task: the context every level shares.

    Args:
        procedures: the program's compiled procedures.
        resources_of: the resources a ``tel_atomic`` call needs.
        guard_resources: whether the program has ``tel_atomic`` procedures at all.
        task: the task's name.
        now: the time of the evaluation.
        scheduler: resource arbitration.
        updates: receives the ``++`` updates of every rule fired.
    """

    def __init__(
        self,
        procedures: dict[tuple[str, int], ProcedureCode],
        *,
        resources_of: Callable[[ProcedureCode, Term], tuple[Term, ...]],
        guard_resources: bool,
        task: str,
        now: float,
        scheduler: Scheduler,
        updates: list[Update],
    ) -> None:
        self.procedures = procedures
        self.resources_of = resources_of
        self.guard_resources = guard_resources
        self.task = task
        self.now = now
        self.scheduler = scheduler
        self.updates = updates

    def procedure(self, call: Term) -> ProcedureCode:
        return self.procedures[(call[0], len(call) - 1)]

    # -- whole chains ---------------------------------------------------------------------

    def start(self, call: Term) -> Change:
        """The first evaluation of a task's call."""
        frames, actions = self.fresh(call, in_atomic=False)
        return Change(frames, actions, 0, False)

    def reevaluate(self, stack: tuple[Frame, ...]) -> Change | None:
        """Re-evaluates a chain top-down; None when every level is continued."""
        for level, frame in enumerate(stack):
            if isinstance(frame, RuleFrame):
                found = self.level(frame.call, frame, frame.in_atomic)
            elif isinstance(frame, TimedFrame):
                found = self.timed(frame)
            else:
                found = self.level(frame.call, "wait", False)
            if found is not None:
                frames, actions = found
                refired = (
                    isinstance(frame, RuleFrame)
                    and isinstance(frames[0], RuleFrame)
                    and frames[0].rule == frame.rule
                )
                return Change(stack[:level] + frames, actions, level, refired)
        return None

    def retry_wait(self, stack: tuple[Frame, ...]) -> Change | None:
        """Re-evaluates only a waiting chain's last level (the beliefs have not changed
        since the task was evaluated this round; only the resources may have)."""
        if not stack or not isinstance(stack[-1], WaitFrame):
            return None
        found = self.level(stack[-1].call, "wait", False)
        if found is None:
            return None
        frames, actions = found
        return Change(stack[:-1] + frames, actions, len(stack) - 1, False)

    # -- one level ------------------------------------------------------------------------

    def fresh(self, call: Term, in_atomic: bool) -> tuple[tuple[Frame, ...], tuple[Term, ...]]:
        """Evaluates a procedure call from scratch (no rule fired there yet)."""
        found = self.level(call, None, in_atomic)
        assert found is not None  # a fresh call never continues
        return found

    def level(
        self, call: Term, current: RuleFrame | str | None, in_atomic: bool
    ) -> tuple[tuple[Frame, ...], tuple[Term, ...]] | None:
        """Chooses the rule of ``call``; None when ``current`` is continued.

        ``current`` is the frame fired at this level by the last evaluation, ``"wait"`` when
        the task waits here for resources, or None for a new call.

        Raises:
            NoMatchingRuleError: when no rule fires.
            EvalError: when a guard or an action raises.
        """
        procedure = self.procedure(call)
        args = call[1:]
        rules = procedure.rules
        now = self.now
        fired = current if isinstance(current, RuleFrame) else None
        if fired is not None:
            rule = rules[fired.rule]
            if rule.while_kind == "commit_while" and self._holds(rule, fired, args, now):
                return None
        for index, rule in enumerate(rules):
            if (
                fired is not None
                and index == fired.rule
                and rule.while_kind == "or_while"
                and (self._holds(rule, fired, args, now))
            ):
                return None
            if index == 1 and procedure.atomic and not in_atomic:
                resources = self.resources_of(procedure, call)
                if not self.scheduler.can_run(self.task, resources):
                    if current == "wait":
                        return None
                    return (WaitFrame(call),), ()
            ids = rule.guard(*args)
            if ids is None:
                continue
            if (
                fired is not None
                and fired.rule == index
                and fired.ids == ids
                and (rule.min_time is None)
            ):
                return None
            return self.fire(
                procedure, index, rule, call, ids=ids, current=current, in_atomic=in_atomic
            )
        raise NoMatchingRuleError(call)

    def _holds(self, rule: RuleCode, fired: RuleFrame, args: tuple[Term, ...], now: float) -> bool:
        """Whether a fired rule's or_while / commit_while keeps it."""
        if rule.min_time is not None and fired.deadline is not None and now < fired.deadline:
            return True
        return rule.while_test is not None and rule.while_test(*args, *fired.ids) is not None

    def fire(
        self,
        procedure: ProcedureCode,
        index: int,
        rule: RuleCode,
        call: Term,
        *,
        ids: tuple[Term, ...],
        current: RuleFrame | str | None,
        in_atomic: bool,
    ) -> tuple[tuple[Frame, ...], tuple[Term, ...]]:
        args = call[1:]
        values = (*args, *ids)
        if (
            self.guard_resources
            and not in_atomic
            and current is not None
            and (
                (rule.kind == "empty" and (not procedure.atomic or index == 0))
                or (rule.kind == "call" and not procedure.atomic)
            )
        ):
            # The task leaves whatever tel_atomic call it was in (reference: cleanup).
            self.scheduler.release(self.task)
        deadline = None
        if rule.min_time is not None:
            deadline = self.now + _seconds(rule.min_time(*values), "min_time")
        frame = RuleFrame(call, index, ids, deadline, in_atomic)
        for kind, builders in rule.updates:
            self.updates.append((kind, tuple(builder(*values) for builder in builders)))
        inner = in_atomic or procedure.atomic
        if rule.kind == "empty":
            return (frame,), ()
        if rule.kind == "actions":
            assert rule.build is not None
            return (frame,), _ground(rule.build(*values))
        if rule.kind == "call":
            assert rule.build is not None
            (sub,) = _ground(rule.build(*values))
            frames, actions = self.fresh(sub, inner)
            return (frame, *frames), actions
        frames, actions = self.step(call, index, rule, ids=ids, step=0, in_atomic=inner)
        return (frame, *frames), actions

    # -- timed sequences ------------------------------------------------------------------

    def step(
        self,
        call: Term,
        index: int,
        rule: RuleCode,
        *,
        ids: tuple[Term, ...],
        step: int,
        in_atomic: bool,
    ) -> tuple[tuple[Frame, ...], tuple[Term, ...]]:
        code = rule.steps[step]
        values = (*call[1:], *ids)
        deadline = INF
        if code.duration is not None:
            deadline = self.now + _seconds(code.duration(*values), "a timed step")
        frame = TimedFrame(call, index, ids, step, deadline, in_atomic)
        built = _ground(code.build(*values))
        if code.call:
            frames, actions = self.fresh(built[0], in_atomic)
            return (frame, *frames), actions
        return (frame,), built

    def timed(self, frame: TimedFrame) -> tuple[tuple[Frame, ...], tuple[Term, ...]] | None:
        if self.now < frame.deadline:
            return None
        rule = self.procedure(frame.call).rules[frame.rule]
        following = (frame.step + 1) % len(rule.steps)
        return self.step(
            frame.call, frame.rule, rule, ids=frame.ids, step=following, in_atomic=frame.in_atomic
        )


def _ground(values: tuple[Term, ...]) -> tuple[Term, ...]:
    return tuple(ground_or_fail(value) for value in values)


def _seconds(values: tuple[Term, ...], what: str) -> float:
    (value,) = values
    if type(value) not in (int, float) or value < 0:
        raise EvalError(
            f"{what} must be a non-negative number of seconds, got {format_term(value)}",
            ("type_error", value),
        )
    return float(value)


def next_deadline(stack: tuple[Frame, ...], now: float) -> float:
    """The earliest time after ``now`` at which a frame of the chain times out (or inf)."""
    soonest = INF
    for frame in stack:
        deadline = getattr(frame, "deadline", None)
        if deadline is not None and now < deadline < soonest:
            soonest = deadline
    return soonest
