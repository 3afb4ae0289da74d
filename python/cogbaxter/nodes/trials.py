"""Seeded pick-and-place trials of a Controller node, judged against the world's ground truth.

A trial (:func:`run_trial`) builds a ``paper``-like world for one seed: the scenario's 1-2 cm
calibration miss drawn for that seed, sensor noise, camera latency, a quiet human; a block to
pick at a random position and any yaw on one of the arm's tables, and either a second block
to put it on or a free table spot. Then, as the Spatial node would, it has the arm look at each
place involved and builds the goals from what the controller reports (positions as that arm's
camera places them, calibration bias included; a table spot is translated into that frame by
the camera pose the arm believes against the true one), and runs ``Pick`` then ``Put``.

Success: every goal succeeded, and the block ends standing (a face within 5° of level) within
:data:`POSITION_TOLERANCE` of the goal's true position horizontally, resting on the intended
support, within :data:`YAW_TOLERANCE` of the goal's yaw modulo 90°.

This module reads ``world.truth``: it is for tests, benchmarks and demonstrations, never for a
node.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from cogbaxter.baxter.layout import Table, reachable_tables
from cogbaxter.hierarchy import ActiveHierarchy, update
from cogbaxter.kinematics import baxter_chain
from cogbaxter.nodes.records import (
    ControllerReport,
    Goal,
    GoalState,
    GoalStatus,
    Look,
    Pick,
    Put,
    fold_yaw,
)
from cogbaxter.nodes.scripted import SCRIPT, run_goals, scripted_hierarchy, seen
from cogbaxter.world import (
    BaxterWorld,
    CalibrationSettings,
    CameraSettings,
    HumanSettings,
    Stack,
    WorldScenario,
)

POSITION_TOLERANCE = 0.01
"""Largest horizontal distance (m) of the placed block from the goal for a success."""

YAW_TOLERANCE = math.radians(5.0)
"""Largest yaw difference (rad, modulo 90°) from the goal for a success."""

EDGE = 0.05
SPACING = 0.10
"""Least distance (m) between the places of a trial (block, second block, table spot)."""

MARGIN = 0.05
"""Least distance (m) of a place from its table's edges."""

TRIAL_LIMIT = 40.0
"""Simulated seconds a trial's pick and put may take together."""


@dataclass(frozen=True)
class TrialResult:
    """How one trial went.

    Attributes:
        seed: the trial's seed.
        arm: the arm.
        servo: whether the pick was visually servoed.
        success: whether it met the criteria.
        reason: why not (a controller's failure, or the miss), empty on success.
        position_error: horizontal distance of the block from the goal (m; nan if it never
            got there).
        yaw_error: its yaw difference modulo 90° (rad).
        seconds: simulated time of the pick and the put, home to home.
        on_block: whether the goal was on another block.
        motion_seconds: the least time the arm's velocity limits allow for the joint-space
            path commanded over those goals (each straight segment at the slowest joint's
            limit).
        statuses: the goals' outcomes.
    """

    seed: int
    arm: str
    servo: bool
    success: bool
    reason: str
    position_error: float
    yaw_error: float
    seconds: float
    on_block: bool
    motion_seconds: float = math.nan
    statuses: tuple[GoalStatus, ...] = field(default=(), repr=False)


def trial_scenario(seed: int, arm: str) -> tuple[WorldScenario, dict[str, Any]]:
    """The world of trial ``seed`` for ``arm`` and what the trial asks for."""
    rng = np.random.default_rng([seed, 12])
    tables = reachable_tables(arm)
    places: list[tuple[Table, float, float]] = []
    while len(places) < 3:
        table = tables[int(rng.integers(2))]
        cx, cy, _ = table.top_centre
        hx, hy = table.size[0] / 2 - MARGIN, table.size[1] / 2 - MARGIN
        x, y = cx + rng.uniform(-hx, hx), cy + rng.uniform(-hy, hy)
        if all(math.dist((x, y), (px, py)) >= SPACING for _, px, py in places):
            places.append((table, float(x), float(y)))
    yaws = rng.uniform(-math.pi / 4, math.pi / 4, size=3)
    on_block = bool(rng.integers(2))
    stacks = [
        Stack(places[0][0].name, "A", position=places[0][1:], yaw=float(yaws[0])),
        Stack(places[1][0].name, "B", position=places[1][1:], yaw=float(yaws[1])),
    ]
    scenario = WorldScenario(
        name=f"trial-{arm}-{seed}",
        seed=seed,
        stacks=tuple(stacks),
        calibration=CalibrationSettings(miss=(0.01, 0.02), seed=seed),
        camera=CameraSettings(mode=(640, 400), rate=20.0, latency=0.05, noise=1.8),
        human=HumanSettings(seed=seed),
    )
    ask = {
        "on_block": on_block,
        "spot": (places[2][1], places[2][2], places[2][0].top_centre[2] + EDGE / 2),
        "yaw": float(yaws[2]),
    }
    return scenario, ask


def _look(world: BaxterWorld, arm: str, p: NDArray[np.float64]) -> ControllerReport | None:
    return run_goals(world, {arm: [Look(arm, tuple(p))]}, 10.0).report(arm)


def _as_seen(world: BaxterWorld, arm: str, p_true: Any) -> tuple[float, float, float]:
    """A true point as the arm's camera, where it is now, would place it (its model puts the
    camera at FK of the measured joints)."""
    X_model = baxter_chain(arm, "hand_camera").fk(world.reading(arm).q)
    X_true = world.truth.X_BaseCamera(arm)
    p = X_model @ np.linalg.inv(X_true) @ np.append(np.asarray(p_true, dtype=np.float64), 1.0)
    return (float(p[0]), float(p[1]), float(p[2]))


def _goals(world: BaxterWorld, arm: str, ask: dict[str, Any]) -> list[Goal] | str:
    """The pick and put goals, as the Spatial node would give them, or why there are none."""
    a = seen(_look(world, arm, world.truth.block_pose("A")[:3, 3]), "A")
    if a is None:
        return "the block to pick was not seen"
    if ask["on_block"]:
        b = seen(_look(world, arm, world.truth.block_pose("B")[:3, 3]), "B")
        if b is None:
            return "the block to put on was not seen"
        put: Goal = Put(arm, (b.position[0], b.position[1], b.position[2] + EDGE), b.yaw, on="B")
    else:
        _look(world, arm, np.array(ask["spot"]))
        put = Put(arm, _as_seen(world, arm, ask["spot"]), ask["yaw"])
    return [Pick(arm, "A", a.position, a.yaw), put]


def _execute(
    world: BaxterWorld, arm: str, goals: list[Goal], servo: bool
) -> tuple[tuple[GoalStatus, ...], float, float]:
    """Runs the goals; returns their outcomes, the simulated seconds they took and the least
    time the velocity limits allow for the joint path commanded."""
    hierarchy, script = scripted_hierarchy(world, {arm: goals}, servo=servo)
    start = world.time
    x = ActiveHierarchy.initial(hierarchy)
    path = [world.reading(arm).joints]
    while world.time < start + TRIAL_LIMIT and not script.finished(x.belief(SCRIPT)):
        x = update(x)
        commanded = x.belief(f"{arm}_controller").commanded
        if commanded is not None and commanded != path[-1]:
            path.append(commanded)
    velocity = baxter_chain(arm).velocity_limits
    steps = np.abs(np.diff(np.array(path), axis=0)) / velocity
    motion = float(steps.max(axis=1).sum()) if len(path) > 1 else 0.0
    return x.belief(SCRIPT).done(arm), world.time - start, motion


def _judge(world: BaxterWorld, arm: str, ask: dict[str, Any]) -> tuple[float, float, list[str]]:
    """Where block A ended against the goal: distance, yaw difference, what is wrong."""
    X = world.truth.block_pose("A")
    if ask["on_block"]:
        goal = world.truth.block_pose("B")[:3, 3] + np.array([0.0, 0.0, EDGE])
        goal_yaw = _yaw(world.truth.block_pose("B"))
        support = "B"
    else:
        goal = np.array(ask["spot"])
        goal_yaw = ask["yaw"]
        support = next(t.name for t in reachable_tables(arm) if t.contains(goal[0], goal[1]))
    error = float(np.linalg.norm(X[:2, 3] - goal[:2]))
    yaw_error = abs(fold_yaw(_yaw(X) - goal_yaw))
    reasons = []
    if max(abs(X[2, :3])) < math.cos(math.radians(5.0)):
        reasons.append("the block is not standing")
    on = world.truth.supports().get("A")
    if on != support:
        reasons.append(f"the block rests on {on}, not {support}")
    if error > POSITION_TOLERANCE:
        reasons.append(f"{error * 1000:.1f} mm from the goal")
    if yaw_error > YAW_TOLERANCE:
        reasons.append(f"{math.degrees(yaw_error):.1f} deg from the goal yaw")
    return error, yaw_error, reasons


def run_trial(seed: int, arm: str, servo: bool = True) -> TrialResult:
    """Runs trial ``seed`` for ``arm`` (see the module's description)."""
    scenario, ask = trial_scenario(seed, arm)
    world = BaxterWorld(scenario)
    nan = math.nan
    goals = _goals(world, arm, ask)
    if isinstance(goals, str):
        return TrialResult(seed, arm, servo, False, goals, nan, nan, nan, ask["on_block"])
    statuses, seconds, motion = _execute(world, arm, goals, servo)
    failed = [s for s in statuses if s.state is GoalState.FAILED]
    reasons = [f"{type(s.goal).__name__.lower()}: {s.stage}: {s.reason}" for s in failed[:1]]
    if not failed and len(statuses) < len(goals):
        reasons.append("the goals did not finish in time")
    error = yaw_error = nan
    if not reasons:
        error, yaw_error, reasons = _judge(world, arm, ask)
    return TrialResult(
        seed,
        arm,
        servo,
        not reasons,
        "; ".join(reasons),
        error,
        yaw_error,
        seconds,
        ask["on_block"],
        motion,
        statuses,
    )


def _yaw(X: NDArray[np.float64]) -> float:
    """A resting cube's yaw (folded), from whichever of its axes is most level."""
    axes = [X[:3, k] for k in range(3)]
    level = sorted(axes, key=lambda a: abs(a[2]))[0]
    return fold_yaw(math.atan2(level[1], level[0]))


__all__ = [
    "POSITION_TOLERANCE",
    "YAW_TOLERANCE",
    "TrialResult",
    "run_trial",
    "trial_scenario",
]
