"""A deterministic symbolic blocks world that plays the robot's part for recorded runs.

Blocks stand on tables or on other blocks, or hang in an arm's gripper. Each arm reaches some of
the tables (a block is reachable when the table at the bottom of its stack is). An action takes
effect once it has been commanded, with its preconditions true, for ``duration`` consecutive
steps; an arm commanded to do two different things at once does nothing (a clash) and the clash
is counted. A human script moves, adds, removes and snatches blocks at given steps.

Two percept/action vocabularies cover the test programs:

``nilsson`` (one implicit arm, one table)
    percepts ``on(B, C)``, ``on_table(B)``, ``holding(B)``; actions ``pickup(B)`` (from the table),
    ``unstack(B, C)``, ``putdown(B)`` (onto the table), ``stack(B, C)``.
``arms`` (named arms and tables)
    percepts ``on(B, C)``, ``on_table(B, T)``, ``holding(A, B)``; actions ``pickup(A, B)``,
    ``put_on_table(A, B, T)``, ``put_on_block(A, B, C)``.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

from .terms import Atom, Compound, Term, parse_term, to_teleor

__all__ = ["BlocksWorld", "ScriptError", "WorldSpec"]

NILSSON_ARM = "hand"
NILSSON_TABLE = "table"


# What an action does: the block that moves and its new support, or None.
_Effect = tuple[str, tuple[str, str]] | None


class ScriptError(ValueError):
    """A world description or human script is inconsistent; the message says where."""


@dataclass(frozen=True)
class WorldSpec:
    """Everything that determines a world run.

    Attributes:
        vocabulary: ``"nilsson"`` or ``"arms"``.
        reach: for each arm, the tables it reaches (``nilsson``: ignored, one arm ``hand``
            reaching ``table``).
        initial: the initial stacks, table name to a list of stacks, each listed bottom first.
        holding: blocks initially held, arm name to block.
        duration: steps an action must be commanded before it takes effect.
        script: human events, each a mapping with ``at`` (the step whose percepts first show the
            change) and one of ``move``/``add`` (with ``to``), ``remove`` or ``snatch`` (with
            ``to``); a destination is ``"table:<name>"`` or ``"block:<name>"``.
        passive_actions: action names the world accepts and ignores (looking, signalling).
    """

    vocabulary: str
    initial: Mapping[str, Sequence[Sequence[str]]]
    reach: Mapping[str, Sequence[str]] = field(default_factory=dict)
    holding: Mapping[str, str] = field(default_factory=dict)
    duration: int = 2
    script: Sequence[Mapping[str, Any]] = ()
    passive_actions: Sequence[str] = ()

    def to_json(self) -> dict[str, Any]:
        """The spec as plain JSON data (stored in each trace for reference)."""
        return {
            "vocabulary": self.vocabulary,
            "reach": {a: list(t) for a, t in self.reach.items()},
            "initial": {t: [list(s) for s in stacks] for t, stacks in self.initial.items()},
            "holding": dict(self.holding),
            "duration": self.duration,
            "script": [dict(e) for e in self.script],
            "passive_actions": list(self.passive_actions),
        }


@dataclass
class _ArmActivity:
    action: Term | None = None
    progress: int = 0


def _name(term: Term, what: str, action: str) -> str:
    if not isinstance(term, Atom):
        raise ScriptError(f"action {action}: {what} must be an atom")
    return term.name


class BlocksWorld:
    """The world state and its step function.

    Args:
        spec: the world description.

    Raises:
        ScriptError: the description is inconsistent (a block placed twice, an unknown
            vocabulary, an arm holding two blocks...).
    """

    def __init__(self, spec: WorldSpec) -> None:
        if spec.vocabulary not in ("nilsson", "arms"):
            raise ScriptError(f"unknown vocabulary {spec.vocabulary!r}")
        if spec.duration < 1:
            raise ScriptError("duration must be at least one step")
        self.spec = spec
        if spec.vocabulary == "nilsson":
            self.reach = {NILSSON_ARM: frozenset([NILSSON_TABLE])}
            if set(spec.initial) - {NILSSON_TABLE}:
                raise ScriptError(f"the nilsson world has one table, {NILSSON_TABLE!r}")
        else:
            self.reach = {a: frozenset(ts) for a, ts in spec.reach.items()}
        self.tables = sorted({t for ts in self.reach.values() for t in ts} | set(spec.initial))
        # support[block] is ("table", T), ("block", C) or ("arm", A).
        self.support: dict[str, tuple[str, str]] = {}
        for table, stacks in spec.initial.items():
            for stack in stacks:
                below: tuple[str, str] = ("table", table)
                for block in stack:
                    self._place_new(block, below, "initial")
                    below = ("block", block)
        for arm, block in spec.holding.items():
            if arm not in self.reach:
                raise ScriptError(f"initial holding: unknown arm {arm!r}")
            self._place_new(block, ("arm", arm), "initial holding")
        self.activity = {arm: _ArmActivity() for arm in self.reach}
        self.step_index = 0
        self.clashes = 0
        self._script = sorted(
            ((int(e["at"]), i, e) for i, e in enumerate(spec.script)), key=lambda x: x[:2]
        )
        for at, i, _ in self._script:
            if at < 1:
                raise ScriptError(f"script event {i}: 'at' must be a step >= 1")

    # -- state queries -------------------------------------------------------------------

    def _place_new(self, block: str, where: tuple[str, str], context: str) -> None:
        if block in self.support:
            raise ScriptError(f"{context}: block {block!r} is already in the world")
        self.support[block] = where

    def clear(self, block: str) -> bool:
        """True when nothing stands on ``block`` and no arm holds it."""
        if self.support.get(block, ("", ""))[0] == "arm":
            return False
        return ("block", block) not in self.support.values()

    def base_table(self, block: str) -> str | None:
        """The table under ``block``'s stack, or None when an arm holds it."""
        where = self.support[block]
        while where[0] == "block":
            where = self.support[where[1]]
        return where[1] if where[0] == "table" else None

    def held_by(self, arm: str) -> str | None:
        """The block ``arm`` holds, if any."""
        for block, where in self.support.items():
            if where == ("arm", arm):
                return block
        return None

    def percepts(self) -> list[str]:
        """The full percept set, as TeleoR terms in sorted order (the order they are sent)."""
        out: list[str] = []
        for block, (kind, what) in self.support.items():
            if kind == "block":
                out.append(f"on({block}, {what})")
            elif kind == "table":
                nilsson = self.spec.vocabulary == "nilsson"
                out.append(f"on_table({block})" if nilsson else f"on_table({block}, {what})")
            elif self.spec.vocabulary == "nilsson":
                out.append(f"holding({block})")
            else:
                out.append(f"holding({what}, {block})")
        return sorted(out)

    # -- actions --------------------------------------------------------------------------

    def _arm_of(self, action: Compound) -> str:
        if self.spec.vocabulary == "nilsson":
            return NILSSON_ARM
        arm = _name(action.args[0], "the arm", to_teleor(action))
        if arm not in self.reach:
            raise ScriptError(f"action {to_teleor(action)}: unknown arm {arm!r}")
        return arm

    def _reaches(self, arm: str, block: str) -> bool:
        table = self.base_table(block)
        return table is not None and table in self.reach[arm]

    def _check(self, arm: str, action: Compound) -> _Effect:
        """The (block, new support) the action would produce, or None if it cannot act now."""
        text = to_teleor(action)
        names = [_name(a, "an argument", text) for a in action.args]
        rules = _NILSSON_RULES if self.spec.vocabulary == "nilsson" else _ARMS_RULES
        rule = rules.get((action.functor, len(names)))
        if rule is None:
            raise ScriptError(f"action {text}: not an action of the {self.spec.vocabulary} world")
        known = set(self.support) | set(self.reach) | set(self.tables)
        if not set(names) <= known:
            return None  # a block that is not (or no longer) in the world
        if self.spec.vocabulary == "arms":
            names = names[1:]
        return rule(self, arm, self.held_by(arm), *names)

    # Each rule gets (world, arm, block held by the arm, block/table arguments) and returns the
    # block that moves and its new support, or None when a precondition does not hold.

    def _pickup_from_table(self, arm: str, held: str | None, b: str) -> _Effect:
        ok = held is None and self.support[b] == ("table", NILSSON_TABLE) and self.clear(b)
        return (b, ("arm", arm)) if ok else None

    def _unstack(self, arm: str, held: str | None, b: str, c: str) -> _Effect:
        ok = held is None and self.support[b] == ("block", c) and self.clear(b)
        return (b, ("arm", arm)) if ok else None

    def _putdown(self, arm: str, held: str | None, b: str) -> _Effect:
        return (b, ("table", NILSSON_TABLE)) if held == b else None

    def _stack(self, arm: str, held: str | None, b: str, c: str) -> _Effect:
        ok = held == b and c != b and c in self.support and self.clear(c)
        return (b, ("block", c)) if ok else None

    def _pickup(self, arm: str, held: str | None, b: str) -> _Effect:
        ok = held is None and b in self.support and self.clear(b) and self._reaches(arm, b)
        return (b, ("arm", arm)) if ok else None

    def _put_on_table(self, arm: str, held: str | None, b: str, t: str) -> _Effect:
        return (b, ("table", t)) if held == b and t in self.reach[arm] else None

    def _put_on_block(self, arm: str, held: str | None, b: str, c: str) -> _Effect:
        ok = held == b and c != b and c in self.support and self.clear(c)
        return (b, ("block", c)) if ok and self._reaches(arm, c) else None

    def advance(self, actions: Iterable[str]) -> None:
        """Run one step with the robotic action set in force, then apply the next human events.

        Args:
            actions: the complete action set, as TeleoR term texts.

        Raises:
            ScriptError: an action is not in this world's vocabulary, or a human event is
                impossible in the state it meets.
        """
        by_arm: dict[str, list[Compound]] = {arm: [] for arm in self.reach}
        for text in actions:
            term = parse_term(text)
            if not isinstance(term, Compound):
                term = Compound(term.name, ()) if isinstance(term, Atom) else None
            if term is None:
                raise ScriptError(f"action {text}: not a compound term")
            if term.functor in self.spec.passive_actions:
                continue
            by_arm[self._arm_of(term)].append(term)
        effects: list[tuple[str, tuple[str, str]]] = []
        for arm, commanded in by_arm.items():
            activity = self.activity[arm]
            if len(commanded) != 1:
                if len(commanded) > 1:
                    self.clashes += 1
                activity.action, activity.progress = None, 0
                continue
            action = commanded[0]
            if action != activity.action:
                activity.action, activity.progress = action, 0
            effect = self._check(arm, action)
            if effect is None:
                activity.progress = 0
                continue
            activity.progress += 1
            if activity.progress >= self.spec.duration:
                effects.append(effect)
                activity.progress = 0
        for block, where in effects:
            self.support[block] = where
        self.step_index += 1
        for at, i, event in self._script:
            if at == self.step_index:
                self._apply_event(i, event)

    # -- the human ------------------------------------------------------------------------

    def _destination(self, i: int, text: str, block: str) -> tuple[str, str]:
        kind, _, name = str(text).partition(":")
        if kind == "table" and name in self.tables:
            return ("table", name)
        if kind == "block" and name in self.support and name != block:
            if not self.clear(name):
                raise ScriptError(f"script event {i}: destination block {name!r} is not clear")
            return ("block", name)
        raise ScriptError(f"script event {i}: bad destination {text!r}")

    def _apply_event(self, i: int, event: Mapping[str, Any]) -> None:
        if "move" in event:
            block = event["move"]
            if block not in self.support or not self.clear(block):
                raise ScriptError(f"script event {i}: {block!r} is not a clear block on a table")
            self.support[block] = self._destination(i, event["to"], block)
        elif "add" in event:
            block = event["add"]
            where = self._destination(i, event["to"], block)
            self._place_new(block, where, f"script event {i}")
        elif "remove" in event:
            block = event["remove"]
            if block not in self.support or not self.clear(block):
                raise ScriptError(f"script event {i}: {block!r} is not a clear block on a table")
            del self.support[block]
        elif "snatch" in event:
            arm = event["snatch"]
            block = self.held_by(arm) if arm in self.reach else None
            if block is None:
                raise ScriptError(f"script event {i}: arm {arm!r} holds nothing")
            self.support[block] = self._destination(i, event["to"], block)
        else:
            raise ScriptError(f"script event {i}: no move, add, remove or snatch in {event!r}")


_NILSSON_RULES: dict[tuple[str, int], Callable[..., _Effect]] = {
    ("pickup", 1): BlocksWorld._pickup_from_table,
    ("unstack", 2): BlocksWorld._unstack,
    ("putdown", 1): BlocksWorld._putdown,
    ("stack", 2): BlocksWorld._stack,
}
_ARMS_RULES: dict[tuple[str, int], Callable[..., _Effect]] = {
    ("pickup", 2): BlocksWorld._pickup,
    ("put_on_table", 3): BlocksWorld._put_on_table,
    ("put_on_block", 3): BlocksWorld._put_on_block,
}
