"""A symbolic blocks world: arms, tables and lettered blocks, with no geometry or physics.

It is fast enough to drive TR programs through thousands of cycles a second, for tests,
benchmarks and the ``towers-symbolic`` scenario. Names follow the project's conventions:
arms ``left`` and ``right``, tables ``left_table``, ``right_table``, ``shared_table``, blocks
by letter (``A``, ``B``, ...). Each arm reaches its own (home) table and the shared table.

Actions are durative, as a TR program's are: an arm carries out an action while the same
action keeps being requested, and it takes ``duration`` seconds of simulated time to
complete. A different request (or none) abandons it. At completion the action takes effect
if its preconditions still hold (the human may have moved things meanwhile) and, with
probability ``failure_rate``, fails anyway (a slipping grip); a failed action is retried
while it is still requested. The actions:

=================================  ===============================================
``("pickup", arm, block, table)``   take the clear ``block`` off its pile on ``table``
``("put_on_block", arm, b, table)`` put the held block on clear block ``b`` on ``table``
``("put_on_table", arm, table)``    put the held block on ``table``
=================================  ===============================================

Percepts (ground facts, names configurable to match a program): ``holding(arm, block)``,
``on(block, block)``, ``on_table(block, table)`` for the bottom block of each pile, and the
arm-location percept ``over_home(arm)`` while an arm is idle or working over its own table.

A :class:`Human` helps and hinders: it moves clear blocks to other piles or tables, adds
and removes blocks, on a script or at random.
"""

from __future__ import annotations

import itertools
import random
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field

from cogbaxter.baxter.names import ARMS, OWN_TABLE, REACH, TABLES

HOME = OWN_TABLE
"""Each arm's own (home) table."""

Action = tuple[str, ...]
"""A robotic action: ``(name, arm, ...)`` as in the table above."""

Fact = tuple[str, ...]
"""A percept: ``(name, arg, ...)``."""


@dataclass(frozen=True)
class PerceptNames:
    """The names the world uses for its percepts (so they can match a program's)."""

    holding: str = "holding"
    on: str = "on"
    on_table: str = "on_table"
    over_home: str | None = "over_home"


@dataclass(frozen=True)
class WorldConfig:
    """The fixed parameters of a symbolic world.

    Attributes:
        arms: arm names.
        tables: table names.
        reach: for each arm, the tables it can reach.
        home: each arm's own table.
        duration: seconds an action takes to complete.
        failure_rate: probability that an action whose preconditions hold fails anyway.
        names: percept names.
    """

    arms: tuple[str, ...] = ARMS
    tables: tuple[str, ...] = TABLES
    reach: Mapping[str, tuple[str, ...]] = field(default_factory=lambda: dict(REACH))
    home: Mapping[str, str] = field(default_factory=lambda: dict(HOME))
    duration: float = 1.0
    failure_rate: float = 0.0
    names: PerceptNames = field(default_factory=PerceptNames)

    def __post_init__(self) -> None:
        if self.duration <= 0:
            raise ValueError(f"duration must be positive, got {self.duration}")
        if not 0.0 <= self.failure_rate < 1.0:
            raise ValueError(f"failure_rate must be in [0, 1), got {self.failure_rate}")
        for arm in self.arms:
            if arm not in self.reach or arm not in self.home:
                raise ValueError(f"arm {arm!r} needs a reach and a home table")
            for table in (*self.reach[arm], self.home[arm]):
                if table not in self.tables:
                    raise ValueError(f"arm {arm!r} refers to unknown table {table!r}")


Support = tuple[str, str]
"""Where a block is: ``("table", name)``, ``("block", letter)`` or ``("arm", name)``."""


@dataclass
class ArmState:
    """What one arm is doing.

    Attributes:
        holding: the held block, or None.
        action: the action being carried out, or None.
        progress: seconds spent on it so far.
        done: it completed and is still being requested (nothing more to do).
        over: the table the arm works over (its home table when idle).
    """

    holding: str | None = None
    action: Action | None = None
    progress: float = 0.0
    done: bool = False
    over: str = ""


@dataclass(frozen=True)
class Outcome:
    """An action that completed in a step: ``succeeded`` False if it failed."""

    time: float
    action: Action
    succeeded: bool
    reason: str = ""


class SymbolicWorld:
    """The state of the blocks, the arms and the clock.

    Args:
        piles: the initial piles per table, bottom block first, e.g.
            ``{"left_table": [["A", "B"]], "shared_table": [["C"]]}``.
        config: the world's parameters.
        seed: seed of the failure draws.

    Raises:
        ValueError: for unknown tables, repeated or malformed block names.
    """

    def __init__(
        self,
        piles: Mapping[str, Sequence[Sequence[str]]],
        config: WorldConfig | None = None,
        seed: int = 0,
    ) -> None:
        self.config = config or WorldConfig()
        self.random = random.Random(seed)
        self.time = 0.0
        self.support: dict[str, Support] = {}
        self.arms = {arm: ArmState(over=self.config.home[arm]) for arm in self.config.arms}
        self.outcomes: list[Outcome] = []
        self.clashes = 0
        for table, table_piles in piles.items():
            if table not in self.config.tables:
                raise ValueError(f"unknown table {table!r}")
            for pile in table_piles:
                below: Support = ("table", table)
                for block in pile:
                    self._check_new_block(block)
                    self.support[block] = below
                    below = ("block", block)

    def _check_new_block(self, block: str) -> None:
        if not (isinstance(block, str) and block.isalpha() and block.isupper()):
            raise ValueError(f"a block is named by capital letters, got {block!r}")
        if block in self.support:
            raise ValueError(f"block {block!r} appears twice")

    # -- queries --------------------------------------------------------------------------

    @property
    def blocks(self) -> list[str]:
        """Every block in the world, sorted."""
        return sorted(self.support)

    def above(self, block: str) -> str | None:
        """The block directly on ``block``, if any."""
        for other, support in self.support.items():
            if support == ("block", block):
                return other
        return None

    def clear(self, block: str) -> bool:
        """Nothing is on the block and no arm holds it."""
        return self.support.get(block, ("", ""))[0] != "arm" and self.above(block) is None

    def table_of(self, block: str) -> str | None:
        """The table the block's pile stands on (None when held)."""
        support = self.support[block]
        while support[0] == "block":
            support = self.support[support[1]]
        return support[1] if support[0] == "table" else None

    def pile(self, block: str) -> list[str]:
        """The pile containing ``block``, top block first (empty when it is held)."""
        if self.support[block][0] == "arm":
            return []
        top = block
        while (up := self.above(top)) is not None:
            top = up
        found = [top]
        while self.support[found[-1]][0] == "block":
            found.append(self.support[found[-1]][1])
        return found

    def tower_built(self, blocks: Sequence[str], table: str) -> bool:
        """Whether ``blocks`` (top first) stand exactly as a tower on ``table``, top clear."""
        if not blocks or any(block not in self.support for block in blocks):
            return False
        if not self.clear(blocks[0]) or self.support[blocks[-1]] != ("table", table):
            return False
        return all(
            self.support[upper] == ("block", lower) for upper, lower in itertools.pairwise(blocks)
        )

    def stacked_from_bottom(self, blocks: Sequence[str], table: str) -> int:
        """How many of a tower's blocks (top first) already stand in place from its bottom."""
        placed = 0
        below: Support = ("table", table)
        for block in reversed(blocks):
            if self.support.get(block) != below:
                break
            placed += 1
            below = ("block", block)
        return placed

    def percepts(self) -> list[Fact]:
        """The complete set of percepts, in a fixed order (tables, then piles bottom-up)."""
        names = self.config.names
        facts: list[Fact] = []
        for block in self.blocks:
            kind, under = self.support[block]
            if kind == "table":
                facts.append((names.on_table, block, under))
            elif kind == "block":
                facts.append((names.on, block, under))
        for arm, state in self.arms.items():
            if state.holding is not None:
                facts.append((names.holding, arm, state.holding))
            if names.over_home is not None and state.over == self.config.home[arm]:
                facts.append((names.over_home, arm))
        return facts

    # -- acting ---------------------------------------------------------------------------

    def step(self, dt: float, actions: Iterable[Action]) -> list[Outcome]:
        """Advances ``dt`` seconds while the arms carry out ``actions``.

        Returns:
            The actions that completed during the step.

        Raises:
            ValueError: for a malformed action, an unknown arm, or two actions for one arm.
        """
        if dt < 0:
            raise ValueError(f"dt must be non-negative, got {dt}")
        wanted: dict[str, Action] = {}
        for action in actions:
            arm = self._validate(action)
            if arm in wanted and wanted[arm] != action:
                raise ValueError(f"arm {arm!r} asked to do {wanted[arm]} and {action} at once")
            wanted[arm] = action
        self.time += dt
        completed: list[Outcome] = []
        for arm, state in self.arms.items():
            action = wanted.get(arm)
            if action != state.action:
                state.action = action
                state.progress = 0.0
                state.done = False
            state.over = self.config.home[arm] if action is None else action[-1]
            if action is None or state.done:
                continue
            state.progress += dt
            if state.progress + 1e-9 >= self.config.duration:
                outcome = self._complete(arm, action)
                completed.append(outcome)
                if outcome.succeeded:
                    state.done = True
                else:
                    state.progress = 0.0
        shared = [
            arm
            for arm, state in self.arms.items()
            if state.action is not None
            and not state.done
            and state.over not in self.config.home.values()
        ]
        if len(shared) > 1:
            self.clashes += 1
        self.outcomes.extend(completed)
        return completed

    def _validate(self, action: Action) -> str:
        if not isinstance(action, tuple) or len(action) < 3:
            raise ValueError(f"malformed action {action!r}")
        name, arm = action[0], action[1]
        arity = {"pickup": 4, "put_on_block": 4, "put_on_table": 3}.get(name)
        if arity is None or len(action) != arity:
            raise ValueError(f"unknown action {action!r}")
        if arm not in self.arms:
            raise ValueError(f"unknown arm in {action!r}")
        if action[-1] not in self.config.tables:
            raise ValueError(f"unknown table in {action!r}")
        return arm

    def _complete(self, arm: str, action: Action) -> Outcome:
        reason = self._precondition_failure(arm, action)
        if (
            reason is None
            and self.config.failure_rate
            and (self.random.random() < self.config.failure_rate)
        ):
            reason = "the gripper slipped"
        if reason is not None:
            return Outcome(self.time, action, False, reason)
        state = self.arms[arm]
        if action[0] == "pickup":
            block = action[2]
            self.support[block] = ("arm", arm)
            state.holding = block
        else:
            held = state.holding
            assert held is not None
            self.support[held] = (
                ("block", action[2]) if action[0] == "put_on_block" else ("table", action[-1])
            )
            state.holding = None
        return Outcome(self.time, action, True)

    def _precondition_failure(self, arm: str, action: Action) -> str | None:
        """Why ``action`` cannot take effect now, or None if it can."""
        holding = self.arms[arm].holding
        table = action[-1]
        problem = None
        if table not in self.config.reach[arm]:
            problem = f"{arm} cannot reach {table}"
        elif action[0] == "pickup" and holding is not None:
            problem = "the arm is already holding a block"
        elif action[0] != "pickup" and holding is None:
            problem = "the arm holds nothing"
        elif action[0] != "put_on_table":
            target = action[2]
            if target not in self.support or not self.clear(target):
                problem = f"{target} is not a clear block"
            elif self.table_of(target) != table:
                problem = f"{target} is not on {table}"
        return problem

    # -- interference ---------------------------------------------------------------------

    def move(self, block: str, onto: str) -> None:
        """Moves a clear, unheld block onto a table or another clear block (the human).

        Raises:
            ValueError: if the move is impossible.
        """
        if block not in self.support or not self.clear(block):
            raise ValueError(f"{block} is not a clear block")
        if onto in self.config.tables:
            self.support[block] = ("table", onto)
            return
        if onto == block or onto not in self.support or not self.clear(onto):
            raise ValueError(f"cannot put {block} on {onto}")
        self.support[block] = ("block", onto)

    def add(self, block: str, onto: str) -> None:
        """Puts a new block on a table or a clear block."""
        self._check_new_block(block)
        if onto not in self.config.tables and (onto not in self.support or not self.clear(onto)):
            raise ValueError(f"cannot put {block} on {onto}")
        self.support[block] = ("table", onto) if onto in self.config.tables else ("block", onto)

    def remove(self, block: str) -> None:
        """Takes a clear, unheld block away."""
        if block not in self.support or not self.clear(block):
            raise ValueError(f"{block} is not a clear block")
        del self.support[block]


@dataclass(frozen=True)
class Event:
    """A scripted intervention: at ``time``, ``kind`` (``move``, ``add`` or ``remove``)."""

    time: float
    kind: str
    block: str
    onto: str | None = None


class Human:
    """Helps and hinders: follows a script, and optionally acts at random.

    Args:
        script: events to apply when their time comes (skipped if impossible then).
        rate: mean random interventions per second (0 for none).
        until: no random interventions after this time.
        seed: seed of the random choices.
        goals: towers (top first, with their tables) that help moves work towards.
        help_ratio: fraction of random interventions that help rather than hinder.
        tables: the tables random interventions use (None: every table).
    """

    def __init__(
        self,
        script: Iterable[Event] = (),
        *,
        rate: float = 0.0,
        until: float = 0.0,
        seed: int = 0,
        goals: Sequence[tuple[Sequence[str], str]] = (),
        help_ratio: float = 0.5,
        tables: Sequence[str] | None = None,
    ) -> None:
        if rate < 0:
            raise ValueError(f"rate must be non-negative, got {rate}")
        self.script = sorted(script, key=lambda event: event.time)
        self.rate = rate
        self.until = until
        self.random = random.Random(seed)
        self.goals = [(list(blocks), table) for blocks, table in goals]
        self.help_ratio = help_ratio
        self.tables = None if tables is None else tuple(tables)
        self.log: list[Event] = []
        self._next = self.random.expovariate(rate) if rate > 0 else float("inf")

    def act(self, world: SymbolicWorld) -> list[Event]:
        """Applies whatever is due by ``world.time``; returns what was done."""
        done: list[Event] = []
        while self.script and self.script[0].time <= world.time:
            event = self.script.pop(0)
            if self._apply(world, event):
                done.append(event)
        while self._next <= min(world.time, self.until):
            event = self._random_event(world, self._next)
            if event is not None and self._apply(world, event):
                done.append(event)
            self._next += self.random.expovariate(self.rate)
        self.log.extend(done)
        return done

    def _apply(self, world: SymbolicWorld, event: Event) -> bool:
        try:
            if event.kind == "move":
                assert event.onto is not None
                world.move(event.block, event.onto)
            elif event.kind == "add":
                assert event.onto is not None
                world.add(event.block, event.onto)
            elif event.kind == "remove":
                world.remove(event.block)
            else:
                raise ValueError(f"unknown event kind {event.kind!r}")
        except ValueError:
            return False
        return True

    def _random_event(self, world: SymbolicWorld, time: float) -> Event | None:
        tables = self.tables or world.config.tables
        movable = [b for b in world.blocks if world.clear(b) and world.table_of(b) in tables]
        if not movable:
            return None
        if self.goals and self.random.random() < self.help_ratio:
            helped = self._helpful_move(world, time)
            if helped is not None:
                return helped
        block = self.random.choice(movable)
        targets = [*tables, *[b for b in movable if b != block]]
        return Event(time, "move", block, self.random.choice(targets))

    def _helpful_move(self, world: SymbolicWorld, time: float) -> Event | None:
        """A move that puts the next block of some goal tower in place, when one is free."""
        for blocks, table in self.random.sample(self.goals, len(self.goals)):
            placed = world.stacked_from_bottom(blocks, table)
            if placed == len(blocks):
                continue
            block = blocks[len(blocks) - placed - 1]
            onto = table if placed == 0 else blocks[len(blocks) - placed]
            if block not in world.support or not world.clear(block):
                continue
            if onto != table and not world.clear(onto):
                continue
            if self.tables is not None and world.table_of(block) not in self.tables:
                continue
            return Event(time, "move", block, onto)
        return None
