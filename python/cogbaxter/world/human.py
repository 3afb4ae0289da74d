"""The human beside the simulated Baxter: helps, hinders, waves a hand, dims the lights.

The human acts between physics steps, at the times a script gives and at seeded random
times (a Poisson process per kind of event). What it does:

==========  =====================================================================================
``put``     help: put a block on a table or on a stack (with goal towers, only ever the next
            block a tower needs, on the tower)
``take``    hinder: take the top block off a tower and put it down on a table
``move``    hinder: move a block elsewhere (a free spot on a table, or onto another stack)
``remove``  take a block away from the scene
``add``     bring a new block (any capital letter, also one outside the detector's alphabet)
``hand``    pass a hand (a non-solid body of kind HAND) between an arm's camera and the table
            for a while: in, a pause, out
``dim``     dim the lights (the cameras' brightness) for a while
==========  =====================================================================================

Blocks are put down at rest just above their support, never into another body (see
:mod:`cogbaxter.baxter.placement`). The human never touches a block a gripper holds or touches,
nor one with something on it; an event that cannot apply is skipped. Every event, applied or
skipped, goes into :attr:`Human.log` with its time, kind and what happened.
"""

from __future__ import annotations

import enum
import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from cogbaxter.baxter.names import TABLES
from cogbaxter.baxter.placement import (
    DROP_GAP,
    gripper_envelope,
    space_is_free,
    table_spots,
    yaw_pose,
)
from cogbaxter.baxter.workspace import Workspace
from cogbaxter.spatial import BodyKind, BoxScene, GripperSpec, Scene


class EventKind(enum.StrEnum):
    """What the human does (see the module's table)."""

    PUT = "put"
    TAKE = "take"
    MOVE = "move"
    REMOVE = "remove"
    ADD = "add"
    HAND = "hand"
    DIM = "dim"


@dataclass(frozen=True)
class HumanEvent:
    """One intervention. Fields left as None are chosen at random when the event happens.

    Attributes:
        time: when (simulated seconds).
        kind: what.
        block: the block moved, taken, removed or (``add``) brought.
        onto: where it goes: a table name or the letter of a block to stack it on.
        position: (x, y) in ``base`` on the table ``onto`` names.
        yaw: the block's yaw when put on a table (rad).
        arm: for ``hand``, whose camera the hand passes in front of.
        duration: for ``hand`` and ``dim``, how long (s).
        brightness: for ``dim``, the factor the lights are dimmed by, (0, 1].
    """

    time: float
    kind: EventKind
    block: str | None = None
    onto: str | None = None
    position: tuple[float, float] | None = None
    yaw: float | None = None
    arm: str | None = None
    duration: float | None = None
    brightness: float | None = None


@dataclass(frozen=True)
class LogEntry:
    """What the human did (or could not do) at one moment.

    Attributes:
        time: simulated time (s).
        kind: the event's kind.
        applied: False if the event was skipped.
        details: what happened, or why it was skipped, in words.
        scripted: True for a scripted event, False for a random one.
        block: the block concerned, if any.
        onto: where it went (table or block), if anywhere.
    """

    time: float
    kind: EventKind
    applied: bool
    details: str
    scripted: bool
    block: str | None = None
    onto: str | None = None


@dataclass(frozen=True)
class BlockStyle:
    """How the blocks of a world are made (the human's new blocks too), beyond their edge
    (:attr:`cogbaxter.baxter.workspace.Workspace.block_edge`, which the robot knows)."""

    mass: float = 0.1
    friction: float = 0.6
    color: tuple[int, int, int] = (214, 178, 122)


@dataclass(frozen=True)
class HumanSettings:
    """The human's script and random behaviour.

    Attributes:
        script: events at given times.
        rates: random events per second, per kind.
        until: no random events after this time (s).
        seed: seeds every random choice.
        tables: tables random events take blocks from and put them on.
        add_letters: letters random ``add`` events bring (one not already in the scene).
        goals: towers (top block first, table) that helpful ``put`` events work towards.
        placement_clearance: least gap (m) left around a block the human puts down.
    """

    script: tuple[HumanEvent, ...] = ()
    rates: Mapping[EventKind, float] = field(default_factory=dict)
    until: float = math.inf
    seed: int = 0
    tables: tuple[str, ...] = TABLES
    add_letters: str = "XYZ"
    goals: tuple[tuple[str, str], ...] = ()
    placement_clearance: float = 0.01


HAND_SIZE = (0.18, 0.09, 0.025)
"""The hand's box: fingers' length, palm width, thickness (m)."""

HAND_DEPTH = 0.15
"""How far in front of the camera the hand passes, along the optical axis (m)."""

HAND_COLOR = (222, 170, 138)

_HAND_SWEEP = 0.32  # m from the optical axis at which the hand enters and leaves


@dataclass
class _Hand:
    id: str
    start: float
    end: float
    X_BaseCamera: NDArray[np.float64]

    def pose(self, time: float) -> NDArray[np.float64]:
        # A quarter of the time coming in, half holding still over the optical axis, a
        # quarter going out the other side.
        phase = (time - self.start) / (self.end - self.start)
        offset = -_HAND_SWEEP * max(0.0, 1 - 4 * phase) + _HAND_SWEEP * max(0.0, 4 * phase - 3)
        X = self.X_BaseCamera.copy()
        X[:3, 3] += HAND_DEPTH * X[:3, 2] + offset * X[:3, 0]
        return X

    def phase_times(self) -> tuple[float, float, float]:
        span = self.end - self.start
        return self.start + span / 4, self.start + 3 * span / 4, self.end


@dataclass(frozen=True)
class _Obstacles:
    boxes: BoxScene
    grippers: tuple[NDArray[np.float64], NDArray[np.float64]]


class _SkipError(Exception):
    """An event that cannot apply now; its message says why."""


class Human:
    """The human, acting on a physics scene.

    Args:
        settings: script, rates, seed, tables, goals.
        workspace: the world's tables and the blocks' edge.
        block: how new blocks are made.
        arms: the arms whose cameras a hand may pass in front of (and whose grippers, open
            fingers included, no block is put into).
        floor: the floor's id (blocks fallen there may be picked up, never put there).
        gripper: the grippers' specification.
    """

    def __init__(
        self,
        settings: HumanSettings,
        workspace: Workspace,
        block: BlockStyle,
        arms: Sequence[str],
        *,
        floor: str,
        gripper: GripperSpec,
    ) -> None:
        self.settings = settings
        self.gripper = gripper
        self.tables = dict(workspace.tables)
        self.edge = workspace.block_edge
        self.block = block
        self.arms = tuple(arms)
        self.floor = floor
        self.random = np.random.default_rng([settings.seed, 7])
        self.log: list[LogEntry] = []
        self._script = sorted(settings.script, key=lambda e: e.time)
        self._rates = {k: r for k, r in settings.rates.items() if r > 0}
        self._total_rate = sum(self._rates.values())
        self._next_random = self._draw_next(0.0)
        self._hands: list[_Hand] = []
        self._dims: list[tuple[float, float, float]] = []  # (start, end, factor)
        self._hand_count = 0

    # -- timing ---------------------------------------------------------------------------

    def _draw_next(self, after: float) -> float:
        if self._total_rate == 0:
            return math.inf
        t = after + float(self.random.exponential(1.0 / self._total_rate))
        return t if t <= self.settings.until else math.inf

    def next_due(self, now: float) -> float:
        """The next time after ``now`` the human does something (an event, or a hand's change
        of motion); ``inf`` if nothing is coming."""
        times = [self._next_random]
        if self._script:
            times.append(self._script[0].time)
        for hand in self._hands:
            times.extend(t for t in hand.phase_times() if t > now + 1e-9)
        return min(times)

    def dimming(self, time: float) -> float:
        """The factor the lights are dimmed by at ``time`` (1 when not dimmed)."""
        return min((f for s, e, f in self._dims if s <= time < e), default=1.0)

    # -- acting ---------------------------------------------------------------------------

    def act(self, scene: Scene, time: float, cameras: Callable[[str], NDArray[np.float64]]) -> None:
        """Does everything due by ``time``; ``cameras(arm)`` gives that camera's true pose."""
        for hand in [h for h in self._hands if h.end <= time + 1e-9]:
            scene.remove(hand.id)
            self._hands.remove(hand)
        self._dims = [d for d in self._dims if d[1] > time]
        while self._script and self._script[0].time <= time + 1e-9:
            self._apply(scene, self._script.pop(0), time, cameras, scripted=True)
        while self._next_random <= time + 1e-9:
            kinds = list(self._rates)
            weights = np.array([self._rates[k] for k in kinds]) / self._total_rate
            kind = kinds[int(self.random.choice(len(kinds), p=weights))]
            self._apply(scene, HumanEvent(time, kind), time, cameras, scripted=False)
            self._next_random = self._draw_next(self._next_random)

    def move_hands(self, scene: Scene, time: float) -> None:
        """Sets every passing hand's pose for ``time`` (reached at the end of the next step)."""
        for hand in self._hands:
            scene.set_robot_body_poses([hand.id], hand.pose(min(time, hand.end))[None])

    def _apply(
        self,
        scene: Scene,
        event: HumanEvent,
        time: float,
        cameras: Callable[[str], NDArray[np.float64]],
        scripted: bool,
    ) -> None:
        handler = {
            EventKind.PUT: self._put,
            EventKind.TAKE: self._take,
            EventKind.MOVE: self._move,
            EventKind.REMOVE: self._remove,
            EventKind.ADD: self._add,
        }.get(event.kind)
        try:
            if event.kind is EventKind.HAND:
                details, block, onto = self._hand(scene, event, time, cameras), None, None
            elif event.kind is EventKind.DIM:
                details, block, onto = self._dim(event, time), None, None
            else:
                assert handler is not None
                details, block, onto = handler(scene, event)
        except _SkipError as skip:
            self.log.append(
                LogEntry(
                    time, event.kind, False, f"skipped: {skip}", scripted, event.block, event.onto
                )
            )
            return
        self.log.append(LogEntry(time, event.kind, True, details, scripted, block, onto))

    # -- the state of the blocks -------------------------------------------------------------

    def _held_or_touched(self, scene: Scene) -> dict[str, str]:
        """Blocks a gripper holds or touches, with the arm."""
        busy: dict[str, str] = {}
        for arm in self.arms:
            reading = scene.gripper(arm)
            if reading.held is not None:
                busy[reading.held] = f"held by the {arm} gripper"
            for part in ("palm", "l_finger", "r_finger"):
                for other in scene.touching(f"{arm}_gripper_{part}"):
                    busy.setdefault(other, f"touched by the {arm} gripper")
        return busy

    def _resting(self, scene: Scene) -> dict[str, str]:
        """For each block resting on something, what it rests on (a block or a table)."""
        return {s.upper: s.lower for s in scene.supports()}

    def _table_of(self, block: str, below: Mapping[str, str]) -> str | None:
        seen = set()
        while block in below and block not in seen:
            seen.add(block)
            block = below[block]
        return block if block in self.tables or block == self.floor else None

    def _movable(self, scene: Scene, block: str) -> None:
        """Raises _SkipError unless the human may pick ``block`` up."""
        if not scene.has(block) or block not in scene.block_ids():
            raise _SkipError(f"there is no block {block}")
        busy = self._held_or_touched(scene)
        if block in busy:
            raise _SkipError(f"{block} is {busy[block]}")
        on_it = [u for u, lower in self._resting(scene).items() if lower == block]
        if on_it:
            raise _SkipError(f"{on_it[0]} is on {block}")

    def _candidates(self, scene: Scene) -> list[str]:
        """Blocks random events may pick up: movable, on the human's tables or the floor."""
        below = self._resting(scene)
        busy = self._held_or_touched(scene)
        covered = set(below.values())
        return [
            b
            for b in scene.block_ids()
            if b not in busy
            and b not in covered
            and self._table_of(b, below) in (*self.settings.tables, self.floor)
        ]

    def _clear_tops(self, scene: Scene, exclude: str | None) -> list[str]:
        """Blocks something could be stacked on: clear, resting, not busy, not ``exclude``."""
        below = self._resting(scene)
        busy = self._held_or_touched(scene)
        covered = set(below.values())
        return [
            b
            for b in scene.block_ids()
            if b != exclude
            and b not in busy
            and b not in covered
            and b in below
            and self._table_of(b, below) in self.settings.tables
        ]

    # -- putting blocks down ---------------------------------------------------------------

    def _obstacles(self, scene: Scene) -> _Obstacles:
        """Every body, and the space between each gripper's fingers (a block put there would
        be in the gripper's grasp)."""
        envelopes = [
            gripper_envelope(scene.gripper(arm).X_WorldGripper, self.gripper) for arm in self.arms
        ]
        extra = (np.array([e[0] for e in envelopes]), np.array([e[1] for e in envelopes]))
        return _Obstacles(scene.snapshot(), extra)

    def _is_free(self, obstacles: _Obstacles, X: NDArray[np.float64], ignore: list[str]) -> bool:
        return space_is_free(
            X,
            self.edge,
            obstacles.boxes,
            ignore,
            self.settings.placement_clearance,
            extra=obstacles.grippers,
        )

    def _free_spot(
        self,
        scene: Scene,
        table: str,
        moving: str | None,
        position: tuple[float, float] | None,
        yaw: float | None,
    ) -> NDArray[np.float64]:
        if table not in self.tables:
            raise _SkipError(f"there is no table {table}")
        t = self.tables[table]
        edge = self.edge
        if position is not None and not t.contains(*position, margin=edge / 2):
            raise _SkipError(f"({position[0]:g}, {position[1]:g}) is not on {table}")
        z = t.top_centre[2] + edge / 2 + DROP_GAP
        obstacles = self._obstacles(scene)
        spots = (
            np.array([position])
            if position is not None
            else table_spots(t, edge, 0.005, 0.02, self.random)
        )
        for x, y in spots:
            angle = float(self.random.uniform(0, math.pi / 2)) if yaw is None else yaw
            X = yaw_pose(float(x), float(y), z, angle)
            ignore = [table] if moving is None else [table, moving]
            if self._is_free(obstacles, X, ignore):
                return X
        where = "there" if position is not None else f"on {table}"
        raise _SkipError(f"no free space {where}")

    def _on_block(self, scene: Scene, target: str, moving: str | None) -> NDArray[np.float64]:
        if not scene.has(target) or target not in scene.block_ids():
            raise _SkipError(f"there is no block {target}")
        if target == moving:
            raise _SkipError(f"cannot put {target} on itself")
        busy = self._held_or_touched(scene)
        if target in busy:
            raise _SkipError(f"{target} is {busy[target]}")
        below = self._resting(scene)
        if target in below.values():
            raise _SkipError(f"{target} is not clear")
        if target not in below:
            raise _SkipError(f"{target} is not resting on anything")
        if moving is not None and self._is_below(target, moving, below):
            raise _SkipError(f"{target} is under {moving}")
        X_target = scene.pose(target)
        # A cube's top is whichever face points up: the axis nearest vertical.
        up = int(np.argmax(np.abs(X_target[2, :3])))
        if abs(X_target[2, up]) < math.cos(math.radians(20)):
            raise _SkipError(f"{target} is tilted")
        x_axis = X_target[:3, (up + 1) % 3]
        yaw = math.atan2(x_axis[1], x_axis[0]) + float(self.random.normal(0, math.radians(2)))
        jitter = self.random.normal(0, 0.0015, size=2)
        edge = self.edge
        X = yaw_pose(
            float(X_target[0, 3] + jitter[0]),
            float(X_target[1, 3] + jitter[1]),
            float(X_target[2, 3] + edge + DROP_GAP),
            yaw,
        )
        ignore = [target] if moving is None else [target, moving]
        if not self._is_free(self._obstacles(scene), X, ignore):
            raise _SkipError(f"no free space on {target}")
        return X

    @staticmethod
    def _is_below(block: str, other: str, below: Mapping[str, str]) -> bool:
        seen = set()
        while block in below and block not in seen:
            seen.add(block)
            block = below[block]
            if block == other:
                return True
        return False

    def _destination(
        self, scene: Scene, event: HumanEvent, moving: str | None, choices: list[str]
    ) -> tuple[NDArray[np.float64], str]:
        onto = event.onto
        if onto is None:
            if not choices:
                raise _SkipError("nowhere to put it")
            onto = choices[int(self.random.integers(len(choices)))]
        if onto in self.tables:
            return self._free_spot(scene, onto, moving, event.position, event.yaw), onto
        return self._on_block(scene, onto, moving), onto

    def _place(self, scene: Scene, block: str, X: NDArray[np.float64]) -> None:
        scene.move_block(block, X)

    # -- the events ------------------------------------------------------------------------

    def _pick(self, scene: Scene, event: HumanEvent, pool: list[str], what: str) -> str:
        if event.block is not None:
            self._movable(scene, event.block)
            return event.block
        if not pool:
            raise _SkipError(f"no {what}")
        return pool[int(self.random.integers(len(pool)))]

    def _put(self, scene: Scene, event: HumanEvent) -> tuple[str, str | None, str | None]:
        if event.block is None and event.onto is None and self.settings.goals:
            # With towers to help with, a put only ever helps.
            helpful = self._helpful(scene)
            if helpful is None:
                raise _SkipError("no tower needs a block that is free to move")
            event = HumanEvent(event.time, event.kind, helpful[0], helpful[1])
        block = self._pick(scene, event, self._candidates(scene), "block to put")
        stacks = self._clear_tops(scene, block)
        X, onto = self._destination(scene, event, block, stacks or list(self.settings.tables))
        self._place(scene, block, X)
        return f"put {block} on {onto}", block, onto

    def _helpful(self, scene: Scene) -> tuple[str, str] | None:
        """The next block of a goal tower and where it goes, if it can be put there now."""
        below = self._resting(scene)
        candidates = set(self._candidates(scene))
        goals = list(self.settings.goals)
        for k in self.random.permutation(len(goals)):
            letters, table = goals[int(k)]
            bottom_up = letters[::-1]
            placed = 0
            support = table
            for letter in bottom_up:
                if below.get(letter) != support:
                    break
                placed += 1
                support = letter
            if placed == len(bottom_up):
                continue
            block = bottom_up[placed]
            onto = table if placed == 0 else bottom_up[placed - 1]
            if block in candidates and (placed == 0 or onto not in below.values()):
                return block, onto
        return None

    def _take(self, scene: Scene, event: HumanEvent) -> tuple[str, str | None, str | None]:
        below = self._resting(scene)
        tops = [b for b in self._candidates(scene) if below.get(b) in below]  # on a block
        block = self._pick(scene, event, tops, "tower to take a block from")
        if event.block is not None and below.get(block) not in below:
            raise _SkipError(f"{block} is not on a tower")
        tables = list(self.settings.tables)
        X, onto = self._destination(scene, event, block, tables)
        self._place(scene, block, X)
        return f"took {block} off {below.get(block)} and put it on {onto}", block, onto

    def _move(self, scene: Scene, event: HumanEvent) -> tuple[str, str | None, str | None]:
        block = self._pick(scene, event, self._candidates(scene), "block to move")
        below = self._resting(scene)
        current = below.get(block)
        choices = [
            *(t for t in self.settings.tables if t != current),
            *self._clear_tops(scene, block),
        ]
        X, onto = self._destination(scene, event, block, choices)
        self._place(scene, block, X)
        return f"moved {block} from {current} to {onto}", block, onto

    def _remove(self, scene: Scene, event: HumanEvent) -> tuple[str, str | None, str | None]:
        block = self._pick(scene, event, self._candidates(scene), "block to remove")
        scene.remove(block)
        return f"removed {block}", block, None

    def _add(self, scene: Scene, event: HumanEvent) -> tuple[str, str | None, str | None]:
        letter = event.block
        if letter is None:
            unused = [c for c in self.settings.add_letters if not scene.has(c)]
            if not unused:
                raise _SkipError("every letter to add is in the scene already")
            letter = unused[int(self.random.integers(len(unused)))]
        elif scene.has(letter):
            raise _SkipError(f"there is a block {letter} already")
        if len(letter) != 1 or not "A" <= letter <= "Z":
            raise _SkipError(f"a block is named by one capital letter, not {letter!r}")
        choices = [*self.settings.tables, *self._clear_tops(scene, None)]
        X, onto = self._destination(scene, event, None, choices)
        b = self.block
        scene.add_block(letter, X, size=self.edge, mass=b.mass, friction=b.friction, color=b.color)
        return f"added {letter} on {onto}", letter, onto

    def _hand(
        self,
        scene: Scene,
        event: HumanEvent,
        time: float,
        cameras: Callable[[str], NDArray[np.float64]],
    ) -> str:
        arm = event.arm
        if arm is None:
            arm = self.arms[int(self.random.integers(len(self.arms)))]
        if arm not in self.arms:
            raise _SkipError(f"there is no {arm} arm")
        duration = (
            event.duration if event.duration is not None else float(self.random.uniform(0.5, 2))
        )
        self._hand_count += 1
        hand = _Hand(f"human_hand_{self._hand_count}", time, time + duration, cameras(arm))
        scene.add_robot_body(
            hand.id,
            hand.pose(time),
            size=list(HAND_SIZE),
            kind=BodyKind.HAND,
            solid=False,
            color=HAND_COLOR,
        )
        self._hands.append(hand)
        return f"a hand passes in front of the {arm} camera for {duration:.2f} s"

    def _dim(self, event: HumanEvent, time: float) -> str:
        factor = (
            event.brightness
            if event.brightness is not None
            else float(self.random.uniform(0.3, 0.6))
        )
        duration = (
            event.duration if event.duration is not None else float(self.random.uniform(2, 8))
        )
        self._dims.append((time, time + duration, factor))
        return f"lights dimmed to {factor:.2f} for {duration:.2f} s"


__all__ = [
    "HAND_DEPTH",
    "HAND_SIZE",
    "BlockStyle",
    "EventKind",
    "Human",
    "HumanEvent",
    "HumanSettings",
    "LogEntry",
]
