"""A small hierarchy on the simulated world: one node that moves the arms open-loop.

The ``reach`` node above N₀ is the simplest controller there is: for each arm it has a list
of top-down fingertip poses (waypoints) and drives the arm through them by dead reckoning,
solving IK with the robot's own (miscalibrated) model, seeded from the measured joints. It
sees what every controller sees (the arm's readings and camera frames) and counts the frames
it receives. It is what ``cogbaxter run world`` runs, and what the world's tests use to check
N₀ inside a hierarchy.

Its belief (:class:`ReachBelief`) holds all of its progress (waypoint index, when the arm
arrived, the IK solution it is driving to), advanced by its observation update; its policy
only reads it.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from cogbaxter.baxter.records import ArmReading, CameraFrame, GripperCommand, JointTargets
from cogbaxter.hierarchy import CognitiveHierarchy, CognitiveNode, Connection, Policy
from cogbaxter.kinematics import IkSolver, baxter_chain
from cogbaxter.world.node import WORLD, arm_settings, world_node
from cogbaxter.world.simulation import BaxterWorld

ARRIVED = 0.005
"""Largest joint error (rad) at which an arm counts as arrived at its waypoint."""


@dataclass(frozen=True)
class Waypoint:
    """A top-down fingertip pose to go to and stay at for a while.

    Attributes:
        p_BaseGripper: fingertip position in ``base`` (m).
        yaw: the gripper's yaw (rad), as in ``IkSolver.top_down_pose``.
        dwell: seconds to stay once arrived before going on.
        close: a gripper command to give on arrival (None: none).
    """

    p_BaseGripper: tuple[float, float, float]
    yaw: float = math.pi
    dwell: float = 0.5
    close: bool | None = None


@dataclass(frozen=True)
class ArmProgress:
    """One arm's progress through its waypoints (part of the reach node's belief).

    Attributes:
        index: the waypoint being driven to (== len(waypoints) when done).
        solution: its IK solution (None when done, or when IK failed: then the arm holds).
        arrived: simulated time of arrival at it (None while on the way).
        frames: how many distinct camera frames were received.
        last_frame: the newest frame received (None before the first).
        reading: the newest reading.
        failures: waypoints skipped because IK found no solution.
    """

    index: int = 0
    solution: tuple[float, ...] | None = None
    arrived: float | None = None
    frames: int = 0
    last_frame: CameraFrame | None = None
    reading: ArmReading | None = None
    failures: int = 0


@dataclass(frozen=True)
class ReachBelief:
    """The reach node's belief: per arm, its progress (in the order of ``arms``)."""

    arms: tuple[str, ...]
    progress: tuple[ArmProgress, ...]

    def of(self, arm: str) -> ArmProgress:
        """The progress of ``arm``."""
        return self.progress[self.arms.index(arm)]


class ReachNode:
    """The reach node's specification: waypoints per arm and the IK solvers.

    Args:
        waypoints: per arm, the waypoints in order (arms not named hold still).
    """

    def __init__(self, waypoints: Mapping[str, Sequence[Waypoint]]) -> None:
        self.waypoints = {arm: tuple(w) for arm, w in waypoints.items()}
        self.arms = tuple(self.waypoints)
        self._solvers = {arm: IkSolver(baxter_chain(arm)) for arm in self.arms}

    def _solve(self, arm: str, index: int, seed: tuple[float, ...]) -> tuple[float, ...] | None:
        waypoint = self.waypoints[arm][index]
        result = self._solvers[arm].solve_top_down(
            list(waypoint.p_BaseGripper), yaw=waypoint.yaw, seed=np.array(seed), yaw_symmetry=1
        )
        return tuple(float(v) for v in result.q) if result.ok else None

    def observe(self, observations: frozenset[Any], belief: ReachBelief) -> ReachBelief:
        """τ: take in each arm's reading and frame; move on to the next waypoint once the arm
        has stayed at the current one for its dwell time."""
        readings = {o.arm: o for o in observations if isinstance(o, ArmReading)}
        frames = {o.arm: o for o in observations if isinstance(o, CameraFrame)}
        progress = []
        for arm, before in zip(belief.arms, belief.progress, strict=True):
            reading = readings.get(arm, before.reading)
            frame = frames.get(arm)
            p = replace(before, reading=reading)
            if frame is not None and frame is not before.last_frame:
                p = replace(p, frames=p.frames + 1, last_frame=frame)
            if reading is not None:
                p = self._advance(arm, p, reading)
            progress.append(p)
        return ReachBelief(belief.arms, tuple(progress))

    def _advance(self, arm: str, p: ArmProgress, reading: ArmReading) -> ArmProgress:
        waypoints = self.waypoints[arm]
        while p.index < len(waypoints):
            if p.solution is None:
                solution = self._solve(arm, p.index, reading.joints)
                if solution is None:
                    p = replace(p, index=p.index + 1, failures=p.failures + 1)
                    continue
                p = replace(p, solution=solution, arrived=None)
            error = max(abs(a - b) for a, b in zip(reading.joints, p.solution, strict=True))
            if p.arrived is None:
                if error <= ARRIVED:
                    p = replace(p, arrived=reading.time)
                break
            if reading.time - p.arrived + 1e-9 < waypoints[p.index].dwell:
                break
            p = replace(p, index=p.index + 1, solution=None, arrived=None)
        return p

    def act(self, belief: ReachBelief) -> frozenset[JointTargets | GripperCommand]:
        """π: each arm's joint targets (its IK solution) and, once arrived, its waypoint's
        gripper command. An arm with nothing to drive to sends nothing (and so holds)."""
        actions: set[JointTargets | GripperCommand] = set()
        for arm, p in zip(belief.arms, belief.progress, strict=True):
            if p.solution is None:
                continue
            actions.add(JointTargets(arm, p.solution))
            close = self.waypoints[arm][p.index].close
            if p.arrived is not None and close is not None:
                actions.add(GripperCommand(arm, close))
        return frozenset(actions)

    def node(self, name: str = "reach") -> CognitiveNode[Any, Any, Any, Any]:
        """The cognitive node."""
        initial = ReachBelief(self.arms, tuple(ArmProgress() for _ in self.arms))
        return CognitiveNode(
            name=name,
            initial_belief=initial,
            initial_policy=Policy("follow waypoints", self.act),
            observation_update=self.observe,
        )


def reach_node(
    waypoints: Mapping[str, Sequence[Waypoint]], name: str = "reach"
) -> CognitiveNode[Any, Any, Any, Any]:
    """The node that drives each arm through its ``waypoints`` (see :class:`ReachNode`)."""
    return ReachNode(waypoints).node(name)


def reach_hierarchy(
    world: BaxterWorld, waypoints: Mapping[str, Sequence[Waypoint]], name: str = "reach"
) -> CognitiveHierarchy:
    """N₀ (the world) and a reach node above it that drives the arms through ``waypoints``.

    The one connection carries both arms' observations up and the reach node's actuator
    settings down.
    """
    world0 = world_node(world)
    reach = reach_node({arm: waypoints.get(arm, ()) for arm in world.arms}, name)
    left, right = arm_settings("left"), arm_settings("right")

    def sense(w: BaxterWorld) -> frozenset[Any]:
        return w.observations("left") | w.observations("right")

    def settings(actions: frozenset[Any]) -> frozenset[Any]:
        return left(actions) | right(actions)

    return CognitiveHierarchy([world0, reach], WORLD, [Connection(WORLD, name, sense, settings)])


__all__ = [
    "ARRIVED",
    "ArmProgress",
    "ReachBelief",
    "ReachNode",
    "Waypoint",
    "reach_hierarchy",
    "reach_node",
]
