"""A scripted goal node: drives the arm Controllers through a fixed list of goals per arm.

It stands where the Spatial node will stand (above both controllers), for tests and for
``cogbaxter run pick-place``. Its belief is, per arm, how many goals are done and how each
ended; its observation update reads the controllers' reports and moves on when the current
goal's status says it succeeded or failed; its one policy sends each arm's current goal.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from cogbaxter.hierarchy import (
    ActiveHierarchy,
    CognitiveHierarchy,
    CognitiveNode,
    Connection,
    Policy,
    update,
)
from cogbaxter.nodes.controller import Controller, controller_name
from cogbaxter.nodes.records import ControllerReport, Goal, GoalState, GoalStatus, SeenBlock
from cogbaxter.world import WORLD, BaxterWorld, arm_sensing, arm_settings, world_node

SCRIPT = "script"
"""The scripted goal node's name."""


@dataclass(frozen=True)
class ScriptBelief:
    """Per arm (in ``arms`` order): the outcomes of the goals done so far, and the newest
    report."""

    arms: tuple[str, ...]
    outcomes: tuple[tuple[GoalStatus, ...], ...]
    reports: tuple[ControllerReport | None, ...]

    def done(self, arm: str) -> tuple[GoalStatus, ...]:
        """How the goals of ``arm`` done so far ended."""
        return self.outcomes[self.arms.index(arm)]

    def report(self, arm: str) -> ControllerReport | None:
        """The newest report of ``arm``."""
        return self.reports[self.arms.index(arm)]


class ScriptedGoals:
    """The scripted goal node's specification.

    Args:
        goals: per arm, its goals in order.
        stop_on_failure: whether an arm stops at its first failed goal.
    """

    def __init__(self, goals: Mapping[str, Sequence[Goal]], stop_on_failure: bool = True) -> None:
        self.goals = {arm: tuple(g) for arm, g in goals.items()}
        self.arms = tuple(self.goals)
        self.stop_on_failure = stop_on_failure

    def current(self, belief: ScriptBelief, arm: str) -> Goal | None:
        """The goal ``arm`` is on (None when its list is done or stopped)."""
        done = belief.done(arm)
        if self.stop_on_failure and any(s.state is GoalState.FAILED for s in done):
            return None
        goals = self.goals[arm]
        return goals[len(done)] if len(done) < len(goals) else None

    def finished(self, belief: ScriptBelief) -> bool:
        """Whether every arm is done."""
        return all(self.current(belief, arm) is None for arm in self.arms)

    def observe(self, observations: frozenset[Any], belief: ScriptBelief) -> ScriptBelief:
        """τ: records the outcome of each arm's current goal once its report gives one."""
        outcomes = list(belief.outcomes)
        reports = list(belief.reports)
        for o in observations:
            if not isinstance(o, ControllerReport) or o.arm not in self.arms:
                continue
            k = self.arms.index(o.arm)
            reports[k] = o
            goal = self.current(belief, o.arm)
            status = o.status
            if goal is not None and status.goal == goal and status.state is not GoalState.RUNNING:
                outcomes[k] = (*outcomes[k], status)
        return ScriptBelief(belief.arms, tuple(outcomes), tuple(reports))

    def act(self, belief: ScriptBelief) -> frozenset[Goal]:
        """π: each arm's current goal."""
        return frozenset(g for arm in self.arms if (g := self.current(belief, arm)) is not None)

    def node(self) -> CognitiveNode[Any, Any, Any, Any]:
        """The cognitive node."""
        initial = ScriptBelief(
            self.arms, tuple(() for _ in self.arms), tuple(None for _ in self.arms)
        )
        return CognitiveNode(
            name=SCRIPT,
            initial_belief=initial,
            initial_policy=Policy("send the current goals", self.act),
            observation_update=self.observe,
        )


def goals_for(arm: str) -> Any:
    """ψ(script → ``<arm>_controller``): the goals for ``arm``."""

    def goals(actions: frozenset[Any]) -> frozenset[Any]:
        return frozenset(a for a in actions if getattr(a, "arm", None) == arm)

    goals.__name__ = f"{arm}_goals"
    return goals


def scripted_hierarchy(
    world: BaxterWorld,
    goals: Mapping[str, Sequence[Goal]],
    *,
    servo: bool = True,
    stop_on_failure: bool = True,
) -> tuple[CognitiveHierarchy, ScriptedGoals]:
    """N₀, both arms' Controller nodes, and a scripted goal node above them (returned with
    the hierarchy, to tell when it is done)."""
    nodes: list[CognitiveNode[Any, Any, Any, Any]] = [world_node(world)]
    connections = []
    script = ScriptedGoals({arm: goals.get(arm, ()) for arm in world.arms}, stop_on_failure)
    for arm in world.arms:
        controller = Controller(arm, world.camera_model(arm), servo=servo)
        nodes.append(controller.node())
        name = controller_name(arm)
        connections.append(Connection(WORLD, name, arm_sensing(arm), arm_settings(arm)))
        connections.append(Connection(name, SCRIPT, controller.report, goals_for(arm)))
    nodes.append(script.node())
    return CognitiveHierarchy(nodes, WORLD, connections), script


def run_script(
    x: ActiveHierarchy, script: ScriptedGoals, world: BaxterWorld, limit: float
) -> tuple[ActiveHierarchy, ScriptBelief]:
    """Updates ``x`` until ``script`` is done or ``limit`` simulated seconds have passed."""
    end = world.time + limit
    while world.time < end:
        x = update(x)
        belief: ScriptBelief = x.belief(SCRIPT)
        if script.finished(belief):
            break
    return x, x.belief(SCRIPT)


def run_goals(
    world: BaxterWorld,
    goals: Mapping[str, Sequence[Goal]],
    limit: float,
    *,
    servo: bool = True,
) -> ScriptBelief:
    """Runs a fresh scripted hierarchy on ``world`` until its goals are done (or ``limit``
    simulated seconds pass) and returns the script's last belief."""
    hierarchy, script = scripted_hierarchy(world, goals, servo=servo)
    _, belief = run_script(ActiveHierarchy.initial(hierarchy), script, world, limit)
    return belief


def seen(report: ControllerReport | None, name: str) -> SeenBlock | None:
    """The block ``name`` in a controller's report, if it is there."""
    if report is None:
        return None
    return next((b for b in report.blocks if b.name == name), None)


__all__ = [
    "SCRIPT",
    "ScriptBelief",
    "ScriptedGoals",
    "goals_for",
    "run_goals",
    "run_script",
    "scripted_hierarchy",
    "seen",
]
