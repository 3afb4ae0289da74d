"""World scenarios: what a simulated Baxter world starts as, and how it behaves.

A :class:`WorldScenario` holds every setting of a :class:`cogbaxter.world.BaxterWorld`, in two
parts: the :class:`~cogbaxter.baxter.workspace.Workspace` (the tables, the arms' homes, the
blocks' edge), which is what the robot may know, and the world's truth: the blocks' stacks,
the physics and cycle rates, the arms' speed and noise, the calibration error, the cameras,
the human, and the seeds. Every default is written here, once, in the dataclasses; scenario
files (:mod:`cogbaxter.world.scenario_file`) take theirs from them.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np

from cogbaxter.baxter import layout
from cogbaxter.baxter.layout import Table
from cogbaxter.baxter.placement import box_overlaps, yaw_pose
from cogbaxter.baxter.workspace import Workspace
from cogbaxter.world.cameras import CameraSettings
from cogbaxter.world.human import BlockStyle, HumanSettings

MAX_STACK = layout.REACH_STACK_HEIGHT
"""Tallest initial stack: the arms' reach is proven for stacks up to this height, and a taller
one would reach the grippers waiting at home."""


def substeps_per_period(physics_rate: float, rate: float) -> int | None:
    """The whole number of physics substeps per period of ``rate`` (Hz), or None if ``rate``
    does not divide the physics rate."""
    if not rate > 0:
        return None
    ratio = physics_rate / rate
    # A rate so small that the ratio overflows (1e-308 Hz) divides nothing.
    if not math.isfinite(ratio) or abs(ratio - round(ratio)) > 1e-9 or round(ratio) < 1:
        return None
    return round(ratio)


@dataclass(frozen=True)
class PhysicsSettings:
    """Physics substep rate, hierarchy cycle rate and solver iterations."""

    rate: float = 240.0
    cycle_rate: float = 20.0
    solver_iterations: int = 10


JOINT_ACCELERATION = (3.0, 3.0, 3.0, 3.0, 8.0, 8.0, 8.0)
"""Default acceleration limits of Baxter's joints, s0 to w2 (rad/s²).

Rethink publishes no acceleration limits for the robot's joint position controller; its
MoveIt configuration plans with a conservative 1 rad/s² (and 1 rad/s) for every joint. These
figures are a reasoned choice instead: each joint reaches its URDF velocity limit (1.5 rad/s
for the shoulder and elbow, 4 rad/s for the wrist) in about half a second, as the
series-elastic joints are seen to do when commanded across their range. What matters for the
layers above is that a move starts and stops smoothly, as on the robot, so that a held block
is not shaken out of the fingers by instant velocity changes.
"""


@dataclass(frozen=True)
class ArmSettings:
    """The arms' servo speed and acceleration, sensor noise and start configurations.

    Attributes:
        speed_ratio: fraction of the URDF's joint velocity limits, (0, 1].
        acceleration: each joint's acceleration limit, s0 to w2 (rad/s²): the default
            :data:`JOINT_ACCELERATION`.
        joint_noise: standard deviation of each joint reading (rad).
        effort_noise: standard deviation of each effort component (N).
        start: start joints per arm (arms not named start at home).
    """

    speed_ratio: float = 1.0
    acceleration: tuple[float, ...] = JOINT_ACCELERATION
    joint_noise: float = 0.0005
    effort_noise: float = 0.2
    start: Mapping[str, tuple[float, ...]] = field(default_factory=dict)


@dataclass(frozen=True)
class CalibrationSettings:
    """The calibration error: seeded offsets sized by their dead-reckoning miss, or given.

    Attributes:
        miss: (least, most) horizontal miss of dead reckoning at the tables' block
            positions (m); (0, 0) for a perfectly calibrated arm.
        offsets: explicit per-joint offsets per arm (rad), instead of ``miss``.
        seed: seeds the draw.
    """

    miss: tuple[float, float] = (0.01, 0.02)
    offsets: Mapping[str, tuple[float, ...]] | None = None
    seed: int = 0


@dataclass(frozen=True)
class Stack:
    """A pile of blocks standing on a table.

    Attributes:
        table: the table it stands on.
        blocks: letters, top block first.
        position: (x, y) of the pile in ``base``; None for a seeded free spot.
        yaw: the blocks' yaw (rad); None for a seeded one.
    """

    table: str
    blocks: str
    position: tuple[float, float] | None = None
    yaw: float | None = None


@dataclass(frozen=True)
class WorldScenario:
    """Everything a simulated world starts from.

    Attributes:
        name: the scenario's name.
        description: what it is for.
        source: the file it was read from ('' if built in code).
        seed: seeds the stacks' free spots, the cameras' noise and the joint noise.
        workspace: what the robot may know: the tables, each arm's home (the joints it
            starts at unless ``arms.start`` says otherwise) and the blocks' edge.
        physics: rates and solver.
        blocks: how blocks are made, beyond their edge.
        arms: servo speed, noise, start joints.
        calibration: the calibration error.
        camera: both hand cameras.
        stacks: the initial piles.
        goals: towers (top first, table) the helpful human works towards.
        human: the human's script and random behaviour.
    """

    name: str = "default"
    description: str = ""
    source: str = ""
    seed: int = 0
    workspace: Workspace = field(default_factory=Workspace)
    physics: PhysicsSettings = field(default_factory=PhysicsSettings)
    blocks: BlockStyle = field(default_factory=BlockStyle)
    arms: ArmSettings = field(default_factory=ArmSettings)
    calibration: CalibrationSettings = field(default_factory=CalibrationSettings)
    camera: CameraSettings = field(default_factory=CameraSettings)
    stacks: tuple[Stack, ...] = ()
    goals: tuple[tuple[str, str], ...] = ()
    human: HumanSettings = field(default_factory=HumanSettings)

    @property
    def letters(self) -> str:
        """Every block's letter, stack by stack, top first."""
        return "".join(s.blocks for s in self.stacks)

    def substeps(self, rate: float) -> int:
        """Physics substeps per period of ``rate`` (Hz).

        Raises:
            ValueError: if ``rate`` does not divide the physics rate.
        """
        count = substeps_per_period(self.physics.rate, rate)
        if count is None:
            raise ValueError(
                f"{rate:g} Hz does not divide the physics rate {self.physics.rate:g} Hz"
            )
        return count


class StackError(ValueError):
    """A stack that cannot stand where it is asked to (``index``: its place in the list)."""

    def __init__(self, index: int, message: str) -> None:
        super().__init__(message)
        self.index = index


def placed_stacks(scenario: WorldScenario) -> list[tuple[Stack, float, float, float]]:
    """Each stack with its (x, y, yaw) decided: given ones checked, missing ones seeded.

    Stacks with a position are placed first, then the others on free spots at least 1 cm
    from every other stack.

    Raises:
        StackError: for a stack on an unknown table, with bad or repeated letters or too many
            blocks, off its table, overlapping another, or with no free spot.
    """
    rng = np.random.default_rng([scenario.seed, 11])
    tables = scenario.workspace.tables
    edge = scenario.workspace.block_edge
    seen: set[str] = set()
    for k, stack in enumerate(scenario.stacks):
        if stack.table not in tables:
            raise StackError(k, f"there is no table {stack.table!r}")
        for letter in stack.blocks:
            if not "A" <= letter <= "Z" or letter in seen:
                raise StackError(k, f"block {letter!r}: not a capital letter, or not unique")
            seen.add(letter)
        if not 1 <= len(stack.blocks) <= MAX_STACK:
            raise StackError(k, f"a stack has 1 to {MAX_STACK} blocks, not {len(stack.blocks)}")
    clearance = 0.01
    footprints: list[tuple[int, np.ndarray]] = []

    def problem(index: int, table: Table, x: float, y: float, yaw: float) -> str | None:
        half = edge / 2 * (abs(math.cos(yaw)) + abs(math.sin(yaw)))
        if not table.contains(x, y, margin=half):
            return f"the stack at ({x:g}, {y:g}) is not wholly on {table.name}"
        X = yaw_pose(x, y, table.top_centre[2] + edge / 2, yaw)
        grown = np.full(3, edge + 2 * clearance)
        for k, other in footprints:
            if box_overlaps(X, grown, other[None], np.full((1, 3), edge))[0]:
                return f"the stack overlaps stacks[{k}] (leave {clearance} m between stacks)"
        return None

    order = sorted(range(len(scenario.stacks)), key=lambda k: scenario.stacks[k].position is None)
    decided: dict[int, tuple[Stack, float, float, float]] = {}
    for k in order:
        stack = scenario.stacks[k]
        table = tables[stack.table]
        yaw = stack.yaw if stack.yaw is not None else float(rng.uniform(0, math.pi / 2))
        if stack.position is not None:
            x, y = stack.position
            reason = problem(k, table, x, y, yaw)
            if reason is not None:
                raise StackError(k, reason)
        else:
            spots = table.grid(0.02, edge)
            for x, y in spots[rng.permutation(len(spots))]:
                if problem(k, table, float(x), float(y), yaw) is None:
                    break
            else:
                raise StackError(k, f"no free spot left on {table.name} for this stack")
        x, y = float(x), float(y)
        footprints.append((k, yaw_pose(x, y, table.top_centre[2] + edge / 2, yaw)))
        decided[k] = (stack, x, y, yaw)
    return [decided[k] for k in range(len(scenario.stacks))]


__all__ = [
    "MAX_STACK",
    "ArmSettings",
    "CalibrationSettings",
    "PhysicsSettings",
    "Stack",
    "StackError",
    "WorldScenario",
    "placed_stacks",
    "substeps_per_period",
]
