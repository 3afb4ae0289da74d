"""Scenario files: a :class:`~cogbaxter.world.scenario.WorldScenario` read from TOML.

Every field is checked, and a wrong one is reported as ``file:line:column: message`` with the
line and a caret (:class:`cogbaxter.SourceError`); non-finite numbers (``nan``, ``inf``) are
refused wherever a number is read. The files shipped with cogbaxter are found through
:mod:`cogbaxter.data` (:func:`builtin_scenarios`, :func:`scenario_path`).

The format, every key optional except as noted (the values shown are examples; a missing
key takes the default of its dataclass field in :mod:`cogbaxter.world.scenario`)::

    name = "paper"                 # default: the file's stem
    description = "..."
    seed = 1                       # seeds everything a section does not seed itself

    [physics]
    rate = 240.0                   # physics substeps per second
    cycle_rate = 20.0              # hierarchy cycles per second (a divisor of rate)
    solver_iterations = 10

    [blocks]                       # how every block is made
    edge = 0.05                    # the robot knows it: Workspace.block_edge
    mass = 0.1
    friction = 0.6
    color = [214, 178, 122]

    [layout.shared_table]          # override a table of cogbaxter.baxter.layout
    centre = [0.58, 0.0]           # x, y of the top's centre in base
    size = [0.30, 0.40]            # x, y extents
    top = -0.155                   # z of the top

    [arms]
    speed_ratio = 1.0              # fraction of the URDF's joint velocity limits
    acceleration = [3, 3, 3, 3, 8, 8, 8]  # rad/s², each joint's acceleration limit
    joint_noise = 0.0005           # rad, standard deviation of each joint reading
    effort_noise = 0.2             # N, standard deviation of each effort component
    left = [0.36, -1.23, ...]      # start joints (default: the arm's home)

    [calibration]
    miss = [0.01, 0.02]            # dead-reckoning miss at the tables, metres (least, most)
    seed = 7
    # or explicit offsets (true angle = encoder angle + offset), instead of miss:
    # left = [0.01, -0.005, ...]

    [camera]                       # both hand cameras
    mode = "640x400"               # 320x200, 640x400 or 1280x800
    rate = 20.0                    # frames per second (a divisor of physics.rate)
    latency = 0.0                  # seconds from exposure to delivery
    latency_jitter = 0.0           # extra uniform delay, seconds
    noise = 1.8                    # grey levels
    brightness = 1.0
    blur = 0.0                     # pixels
    color = false

    [[stacks]]                     # a pile of blocks (one block is a pile of one)
    table = "right_table"          # required
    blocks = "LAB"                 # required: letters, top block first
    position = [0.40, -0.70]       # x, y in base (default: a free spot, seeded)
    yaw = 0.3                      # rad (default: seeded)

    [[goals]]                      # towers the helpful human works towards
    table = "right_table"
    tower = "LAB"                  # top block first

    [human]
    seed = 3
    until = 60.0                   # no random events after this time
    tables = ["left_table", "right_table", "shared_table"]
    add_letters = "XYZ"            # letters random "add" events bring
    clearance = 0.01               # least gap around a block the human puts down (m)
    [human.rates]                  # random events per second
    put = 0.02                     # also take, move, remove, add, hand, dim
    [[human.events]]               # scripted events
    time = 5.0                     # required
    kind = "take"                  # required: put, take, move, remove, add, hand, dim
    block = "A"                    # put, take, move, remove, add
    onto = "shared_table"          # put, take, move, add: a table or a block's letter
    position = [0.58, 0.05]        # with onto a table
    yaw = 0.0
    # hand: arm, duration;  dim: brightness, duration
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from pathlib import Path
from types import MappingProxyType
from typing import Any

import numpy as np

from cogbaxter import config, data
from cogbaxter.baxter import layout
from cogbaxter.baxter.layout import ArmHome, Table
from cogbaxter.baxter.names import ARMS
from cogbaxter.baxter.robot import WORLD_GRIPPER
from cogbaxter.baxter.workspace import Workspace
from cogbaxter.errors import CogbaxterError
from cogbaxter.kinematics import IkSolver, baxter_chain
from cogbaxter.world.calibration import WORLD_IK, world_offsets
from cogbaxter.world.cameras import MODES, CameraSettings
from cogbaxter.world.human import BlockStyle, EventKind, HumanEvent, HumanSettings
from cogbaxter.world.scenario import (
    MAX_STACK,
    ArmSettings,
    CalibrationSettings,
    PhysicsSettings,
    Stack,
    StackError,
    WorldScenario,
    placed_stacks,
    substeps_per_period,
)


def _default(cls: type, name: str) -> Any:
    """The default of field ``name`` of dataclass ``cls``: the one place defaults are written."""
    for f in dataclasses.fields(cls):
        if f.name == name:
            if f.default is not dataclasses.MISSING:
                return f.default
            if f.default_factory is not dataclasses.MISSING:
                return f.default_factory()
            break
    raise AssertionError(f"{cls.__name__}.{name} has no default")


def builtin_scenarios() -> tuple[str, ...]:
    """Names of the scenario files shipped with cogbaxter."""
    return data.scenario_names()


def scenario_path(name_or_path: str | Path) -> Path:
    """The file of a shipped scenario (by name), or the path given.

    Raises:
        CogbaxterError: if it is neither a shipped scenario nor an existing file.
    """
    path = Path(name_or_path)
    if path.is_file():
        return path
    if str(name_or_path) in builtin_scenarios():
        return data.scenario_path(str(name_or_path))
    raise CogbaxterError(
        f"no scenario {str(name_or_path)!r}: not a file, nor one of the shipped scenarios "
        f"{', '.join(builtin_scenarios())}"
    )


def load_scenario(name_or_path: str | Path) -> WorldScenario:
    """Reads a scenario file (or a shipped scenario by name).

    Raises:
        CogbaxterError: if the file cannot be read.
        SourceError: for any syntax error or bad field, at its file:line:column.
    """
    path = scenario_path(name_or_path)
    return read_scenario(config.load(path), default_name=path.stem)


def parse_scenario(text: str, source: str = "<string>") -> WorldScenario:
    """Reads a scenario from TOML text; ``source`` names it in errors.

    Raises:
        SourceError: for any syntax error or bad field.
    """
    return read_scenario(config.parse(text, source), default_name=Path(source).stem)


def read_scenario(doc: config.Document, default_name: str = "scenario") -> WorldScenario:
    """Builds a scenario from a parsed TOML document, checking every field.

    Raises:
        SourceError: at the first bad field.
    """
    top = doc.root()
    name = top.string("name", default_name)
    description = top.string("description", _default(WorldScenario, "description"))
    seed = top.integer("seed", _default(WorldScenario, "seed"), minimum=0)
    physics = _physics(top.section("physics"))
    blocks, edge = _blocks(top.section("blocks"))
    tables = _tables(top.section("layout"))
    homes = _homes(top.section("layout"), tables)
    arms = _arms(top.section("arms"))
    calibration = _calibration(top.section("calibration"), seed)
    camera = _camera(top.section("camera"), physics)
    stacks = tuple(_stack(s, tables) for s in top.sections("stacks"))
    letters = _unique_letters(top, stacks)
    goals = tuple(_goal(g, tables) for g in top.sections("goals"))
    human = _human(top.section("human"), tables, seed, goals)
    top.finish()
    scenario = WorldScenario(
        name=name,
        description=description,
        source=doc.source,
        seed=seed,
        workspace=Workspace(MappingProxyType(tables), MappingProxyType(homes), edge),
        physics=physics,
        blocks=blocks,
        arms=arms,
        calibration=calibration,
        camera=camera,
        stacks=stacks,
        goals=goals,
        human=human,
    )
    known = set(letters) | {e.block for e in human.script if e.kind is EventKind.ADD}
    for k, (tower, _) in enumerate(goals):
        for letter in tower:
            if letter not in known:
                raise top.sections("goals")[k].error(
                    "tower", f"block {letter} is in no stack, and no scripted event adds it"
                )
    try:
        placed_stacks(scenario)
    except StackError as exc:
        raise top.sections("stacks")[exc.index].error(None, str(exc)) from None
    try:  # the world draws the same offsets: a range no draw meets must fail here, located
        world_offsets(calibration, scenario.workspace)
    except ValueError as exc:
        s = top.section("calibration")
        raise s.error("miss" if "miss" in s else None, str(exc)) from None
    return scenario


def _physics(s: config.Section) -> PhysicsSettings:
    rate = s.number(
        "rate",
        _default(PhysicsSettings, "rate"),
        minimum=0.0,
        maximum=2000.0,
        exclusive_minimum=True,
    )
    # Bullet steps the grippers' spring mount stably only if it is slow enough (scene.h).
    slowest = 4.0 * math.sqrt(WORLD_GRIPPER.mount_stiffness / WORLD_GRIPPER.mass)
    if rate < slowest:
        raise s.error(
            "rate",
            f"must be at least {math.ceil(slowest)} Hz for the grippers' spring mount "
            f"({WORLD_GRIPPER.mount_stiffness:g} N/m on {WORLD_GRIPPER.mass:g} kg), got {rate:g}",
        )
    cycle_rate = s.number(
        "cycle_rate", _default(PhysicsSettings, "cycle_rate"), minimum=0.0, exclusive_minimum=True
    )
    iterations = s.integer(
        "solver_iterations", _default(PhysicsSettings, "solver_iterations"), minimum=1, maximum=200
    )
    s.finish()
    if substeps_per_period(rate, cycle_rate) is None:
        raise s.error(
            "cycle_rate",
            f"{cycle_rate:g} Hz must divide the physics rate {rate:g} Hz (a whole number of "
            "substeps per cycle)",
        )
    return PhysicsSettings(rate, cycle_rate, iterations)


def _color(s: config.Section, name: str, default: tuple[int, int, int]) -> tuple[int, int, int]:
    value = s.vector(name, 3, default)
    if name in s and not all(float(c).is_integer() and 0 <= c <= 255 for c in value):
        raise s.error(name, f"expected three integers 0..255, got {list(value)}")
    return (int(value[0]), int(value[1]), int(value[2]))


def _blocks(s: config.Section) -> tuple[BlockStyle, float]:
    edge = s.number("edge", _default(Workspace, "block_edge"), minimum=0.02, maximum=0.07)
    mass = s.number("mass", _default(BlockStyle, "mass"), minimum=0.01, maximum=2.0)
    friction = s.number("friction", _default(BlockStyle, "friction"), minimum=0.05, maximum=2.0)
    color = _color(s, "color", _default(BlockStyle, "color"))
    s.finish()
    return BlockStyle(mass, friction, color), edge


def _tables(s: config.Section) -> dict[str, Table]:
    tables = dict(_default(Workspace, "tables"))
    for name in list(s.data):
        if name not in tables:
            raise s.error(name, f"unknown table '{name}'; the tables are {', '.join(tables)}")
        t = s.section(name)
        base = tables[name]
        cx, cy = t.vector("centre", 2, base.top_centre[:2])
        size = t.vector("size", 2, base.size)
        top = t.number("top", base.top_centre[2], minimum=layout.FLOOR_Z + 0.05, maximum=0.2)
        if min(size) < 0.1 or max(size) > 2.0:
            raise t.error("size", f"table sides must be 0.1 to 2 m, got {list(size)}")
        t.finish()
        tables[name] = Table(name, (cx, cy, top), (size[0], size[1]))
    s.finish()
    return tables


def _homes(s: config.Section, tables: Mapping[str, Table]) -> dict[str, ArmHome]:
    defaults: Mapping[str, Table] = _default(Workspace, "tables")
    homes: dict[str, ArmHome] = dict(_default(Workspace, "homes"))
    for arm, home in list(homes.items()):
        table = tables[home.table]
        if table == defaults[home.table]:
            continue
        # The arm waits over its own table wherever that table now is.
        p = (table.top_centre[0], table.top_centre[1], table.top_centre[2] + layout.HOME_HEIGHT)
        result = IkSolver(baxter_chain(arm)).solve_top_down(
            list(p), yaw=home.yaw, seed=np.array(home.joints), options=WORLD_IK
        )
        if not result.ok:
            raise s.error(
                home.table,
                f"the {arm} arm cannot wait over {home.table} at {p} ({result.message})",
            )
        homes[arm] = ArmHome(arm, home.table, p, home.yaw, tuple(float(v) for v in result.q))
    return homes


def _joints(s: config.Section, name: str) -> tuple[float, ...] | None:
    value: tuple[float, ...] | None = s.vector(name, 7, None)
    return value


def _arms(s: config.Section) -> ArmSettings:
    speed = s.number(
        "speed_ratio",
        _default(ArmSettings, "speed_ratio"),
        minimum=0.0,
        maximum=1.0,
        exclusive_minimum=True,
    )
    acceleration = s.vector("acceleration", 7, _default(ArmSettings, "acceleration"))
    if not all(0.1 <= a <= 100.0 for a in acceleration):
        raise s.error("acceleration", f"each must be 0.1 to 100 rad/s², got {list(acceleration)}")
    joint_noise = s.number(
        "joint_noise", _default(ArmSettings, "joint_noise"), minimum=0.0, maximum=0.05
    )
    effort_noise = s.number(
        "effort_noise", _default(ArmSettings, "effort_noise"), minimum=0.0, maximum=10.0
    )
    start: dict[str, tuple[float, ...]] = {}
    for arm in ARMS:
        q = _joints(s, arm)
        if q is None:
            continue
        chain = baxter_chain(arm)
        outside = [
            f"{j} = {v:g} not in [{lo:g}, {hi:g}]"
            for j, v, lo, hi in zip(chain.joint_names, q, chain.lower, chain.upper, strict=True)
            if not lo <= v <= hi
        ]
        if outside:
            raise s.error(arm, f"start joints outside the limits: {'; '.join(outside)}")
        start[arm] = q
    s.finish()
    return ArmSettings(speed, acceleration, joint_noise, effort_noise, MappingProxyType(start))


def _calibration(s: config.Section, seed: int) -> CalibrationSettings:
    miss = s.vector("miss", 2, _default(CalibrationSettings, "miss"))
    if "miss" in s and not 0 <= miss[0] <= miss[1] <= 0.1:
        raise s.error(
            "miss", f"expected [least, most] with 0 <= least <= most <= 0.1, got {list(miss)}"
        )
    offsets: dict[str, tuple[float, ...]] = {}
    for arm in ARMS:
        q = _joints(s, arm)
        if q is not None:
            if "miss" in s:
                raise s.error(arm, "give either miss or per-arm offsets, not both")
            if max(abs(v) for v in q) > 0.2:
                raise s.error(arm, f"offsets must be at most 0.2 rad, got {list(q)}")
            offsets[arm] = q
    if offsets and len(offsets) != len(ARMS):
        missing = next(a for a in ARMS if a not in offsets)
        raise s.error(None, f"offsets given for one arm only: give '{missing}' too")
    calibration_seed = s.integer("seed", seed, minimum=0)
    s.finish()
    return CalibrationSettings(
        miss, MappingProxyType(offsets) if offsets else None, calibration_seed
    )


def _camera(s: config.Section, physics: PhysicsSettings) -> CameraSettings:
    names = [f"{w}x{h}" for w, h in MODES]
    mode = _default(CameraSettings, "mode")
    mode_name = s.string("mode", f"{mode[0]}x{mode[1]}", choices=names)
    rate = s.number("rate", _default(CameraSettings, "rate"), minimum=0.0, exclusive_minimum=True)
    if "rate" in s and substeps_per_period(physics.rate, rate) is None:
        raise s.error("rate", f"{rate:g} Hz must divide the physics rate {physics.rate:g} Hz")
    settings = CameraSettings(
        mode=MODES[names.index(mode_name)],
        rate=rate,
        latency=s.number("latency", _default(CameraSettings, "latency"), minimum=0.0, maximum=2.0),
        latency_jitter=s.number(
            "latency_jitter", _default(CameraSettings, "latency_jitter"), minimum=0.0, maximum=1.0
        ),
        noise=s.number("noise", _default(CameraSettings, "noise"), minimum=0.0, maximum=64.0),
        brightness=s.number(
            "brightness", _default(CameraSettings, "brightness"), minimum=0.05, maximum=4.0
        ),
        blur=s.number("blur", _default(CameraSettings, "blur"), minimum=0.0, maximum=10.0),
        color=s.boolean("color", _default(CameraSettings, "color")),
    )
    s.finish()
    return settings


def _letters(s: config.Section, name: str, what: str) -> str:
    text = s.string(name)
    bad = [c for c in text if not ("A" <= c <= "Z")]
    if not text or bad:
        raise s.error(name, f"{what} must be capital letters A-Z, got {text!r}")
    if len(set(text)) != len(text):
        raise s.error(name, f"{what} repeats a letter: {text!r}")
    return text


def _table_name(s: config.Section, name: str, tables: Mapping[str, Table]) -> str:
    return s.string(name, choices=list(tables))


def _stack(s: config.Section, tables: Mapping[str, Table]) -> Stack:
    table = _table_name(s, "table", tables)
    blocks = _letters(s, "blocks", "blocks")
    if len(blocks) > MAX_STACK:
        raise s.error("blocks", f"a stack may have at most {MAX_STACK} blocks, got {len(blocks)}")
    position = s.vector("position", 2, _default(Stack, "position"))
    yaw = s.number("yaw", _default(Stack, "yaw"), minimum=-2 * math.pi, maximum=2 * math.pi)
    s.finish()
    return Stack(table, blocks, position, yaw)


def _unique_letters(top: config.Section, stacks: tuple[Stack, ...]) -> str:
    seen: set[str] = set()
    for k, stack in enumerate(stacks):
        for c in stack.blocks:
            if c in seen:
                raise top.sections("stacks")[k].error(
                    "blocks", f"block {c} is in another stack already"
                )
            seen.add(c)
    return "".join(s.blocks for s in stacks)


def _goal(s: config.Section, tables: Mapping[str, Table]) -> tuple[str, str]:
    table = _table_name(s, "table", tables)
    tower = _letters(s, "tower", "a tower")
    s.finish()
    return tower, table


_EVENT_FIELDS = {
    EventKind.PUT: ("block", "onto", "position", "yaw"),
    EventKind.TAKE: ("block", "onto", "position", "yaw"),
    EventKind.MOVE: ("block", "onto", "position", "yaw"),
    EventKind.REMOVE: ("block",),
    EventKind.ADD: ("block", "onto", "position", "yaw"),
    EventKind.HAND: ("arm", "duration"),
    EventKind.DIM: ("brightness", "duration"),
}


def _event(s: config.Section, tables: Mapping[str, Table]) -> HumanEvent:
    time = s.number("time", minimum=0.0)
    kind = EventKind(s.string("kind", choices=[k.value for k in EventKind]))
    allowed = _EVENT_FIELDS[kind]
    fields: dict[str, object] = {}
    if "block" in allowed:
        block = s.string("block", _default(HumanEvent, "block"))
        if block is not None and (len(block) != 1 or not "A" <= block <= "Z"):
            raise s.error("block", f"a block is one capital letter A-Z, got {block!r}")
        fields["block"] = block
    if "onto" in allowed:
        onto = s.string("onto", _default(HumanEvent, "onto"))
        if onto is not None and onto not in tables and not (len(onto) == 1 and "A" <= onto <= "Z"):
            raise s.error(
                "onto", f"expected a table ({', '.join(tables)}) or a block's letter, got {onto!r}"
            )
        fields["onto"] = onto
        position = s.vector("position", 2, _default(HumanEvent, "position"))
        if position is not None:
            if onto not in tables:
                raise s.error("position", "a position needs onto = a table")
            if not tables[onto].contains(*position):
                raise s.error("position", f"({position[0]:g}, {position[1]:g}) is not on {onto}")
        fields["position"] = position
        fields["yaw"] = s.number(
            "yaw", _default(HumanEvent, "yaw"), minimum=-2 * math.pi, maximum=2 * math.pi
        )
    if "arm" in allowed:
        fields["arm"] = s.string("arm", _default(HumanEvent, "arm"), choices=ARMS)
    if "duration" in allowed:
        fields["duration"] = s.number(
            "duration",
            _default(HumanEvent, "duration"),
            minimum=0.0,
            maximum=600.0,
            exclusive_minimum=True,
        )
    if "brightness" in allowed:
        fields["brightness"] = s.number(
            "brightness",
            _default(HumanEvent, "brightness"),
            minimum=0.0,
            maximum=1.0,
            exclusive_minimum=True,
        )
    s.finish()
    return HumanEvent(time, kind, **fields)  # type: ignore[arg-type]


def _human(
    s: config.Section, tables: Mapping[str, Table], seed: int, goals: tuple[tuple[str, str], ...]
) -> HumanSettings:
    human_seed = s.integer("seed", seed, minimum=0)
    until = s.number("until", _default(HumanSettings, "until"), minimum=0.0)
    names = s.strings("tables", _default(HumanSettings, "tables"))
    for name in names:
        if name not in tables:
            raise s.error("tables", f"unknown table {name!r}; the tables are {', '.join(tables)}")
    add_letters = s.string("add_letters", _default(HumanSettings, "add_letters"))
    if not add_letters or not all("A" <= c <= "Z" for c in add_letters):
        raise s.error("add_letters", f"expected capital letters A-Z, got {add_letters!r}")
    clearance = s.number(
        "clearance", _default(HumanSettings, "placement_clearance"), minimum=0.0, maximum=0.1
    )
    r = s.section("rates")
    rates = {kind: r.number(kind.value, 0.0, minimum=0.0, maximum=10.0) for kind in EventKind}
    r.finish()
    script = tuple(_event(e, tables) for e in s.sections("events"))
    s.finish()
    return HumanSettings(
        script=script,
        rates=MappingProxyType({k: v for k, v in rates.items() if v > 0}),
        until=until,
        seed=human_seed,
        tables=tuple(names),
        add_letters=add_letters,
        goals=goals,
        placement_clearance=clearance,
    )


__all__ = [
    "builtin_scenarios",
    "load_scenario",
    "parse_scenario",
    "read_scenario",
    "scenario_path",
]
