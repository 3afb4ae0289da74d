"""The Controller node of one arm (the paper's Section 4, "Arm Controller Nodes").

N = (L, Π, λ, τ, γ, s⁰, π⁰) with

- belief s: a :class:`~cogbaxter.nodes.controller.belief.ControllerBelief`;
- observations: the arm's :class:`ArmReading` and newest :class:`CameraFrame` (φ from the world,
  :func:`cogbaxter.world.node.arm_sensing`);
- τ: keeps the reading (and a short history), processes each new frame once (detection,
  placement by FK of the joints at its capture time, disturbance, persistence);
- task parameters: at most one goal for this arm (:class:`Home`, :class:`Pick`, :class:`Put`,
  :class:`Look`), from the Spatial node (or a scripted goal node);
- Π: the family {π_g} over goals g (and π_None, which holds still); λ(T) = π_g for the goal g
  in T, λ({}) = π_None = π⁰;
- π_g(s): the behaviour's next :class:`Progress` for g (:class:`Behaviours`), given as an
  action of the node's own together with the actuator settings it implies (joint targets and a
  gripper command), which ψ = :func:`cogbaxter.world.node.arm_settings` passes down;
- γ(a, s): stores the progress and the commanded pose from a.

What goes up (:func:`controller_report`): one :class:`ControllerReport`.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import replace
from typing import Any

import numpy as np

from cogbaxter.baxter.records import ArmReading, CameraFrame, GripperCommand, JointTargets
from cogbaxter.hierarchy import (
    CognitiveLanguage,
    CognitiveNode,
    LanguageError,
    OfType,
    PolicyFamily,
)
from cogbaxter.nodes.controller.behaviours import Behaviours
from cogbaxter.nodes.controller.belief import ControllerBelief, Progress
from cogbaxter.nodes.controller.motion import tip_yaw
from cogbaxter.nodes.controller.perception import HISTORY, Perception
from cogbaxter.nodes.controller.persistence import reported, update_tracks
from cogbaxter.nodes.records import (
    CameraView,
    ControllerReport,
    Goal,
    Home,
    Look,
    Pick,
    Put,
)
from cogbaxter.vision import CameraModel

BLINK = 0.75
"""Longest run of disturbed frames (s) taken for a passing disturbance; a view that stays
changed longer than a blink is the new view (the paper: letting the camera dwell longer than a
blink creates or destroys blocks)."""

GOALS = (Home, Pick, Put, Look)


def controller_name(arm: str) -> str:
    """The node's name in the Baxter hierarchy."""
    return f"{arm}_controller"


class Controller:
    """The specification of one arm's Controller node: its perception and behaviours.

    Args:
        arm: ``left`` or ``right``.
        camera: the hand camera's model (default: Baxter's at 640x400).
        alphabet: the letters the detector identifies.
        servo: pick by visual servoing (default) or by dead reckoning.

    Raises:
        ValueError: for an unknown arm or a bad alphabet.
    """

    def __init__(
        self,
        arm: str,
        camera: CameraModel | None = None,
        alphabet: str = "ABCLTO",
        servo: bool = True,
    ) -> None:
        if arm not in ("left", "right"):
            raise ValueError(f"arm: expected 'left' or 'right', got {arm!r}")
        self.arm = arm
        self.camera = camera if camera is not None else CameraModel.baxter_hand(640, 400)
        self.perception = Perception(arm, self.camera, alphabet)
        self.behaviours = Behaviours(arm, servo)
        c = self.camera
        self.intrinsics = (
            float(c.width),
            float(c.height),
            float(c.fx),
            float(c.fy),
            float(c.cx),
            float(c.cy),
        )
        self.policies: PolicyFamily[Goal | None, ControllerBelief, Any] = PolicyFamily(
            f"{arm}_goal", self.act, label=_label
        )

    # -- τ ----------------------------------------------------------------------------------

    def observe(self, observations: frozenset[Any], belief: ControllerBelief) -> ControllerBelief:
        """τ: the newest reading into the history; each new frame processed once."""
        reading = None
        frame = None
        for o in observations:
            if isinstance(o, ArmReading) and o.arm == self.arm:
                reading = o
            elif isinstance(o, CameraFrame) and o.arm == self.arm:
                frame = o
        if reading is not None and reading is not belief.reading:
            history = (*belief.history, reading)[-HISTORY:]
            belief = replace(belief, reading=reading, history=history)
        if frame is not None and belief.history:
            last = belief.view
            if last is None or frame.sequence > last.sequence:
                belief = self._see(frame, belief)
        return belief

    def _see(self, frame: CameraFrame, belief: ControllerBelief) -> ControllerBelief:
        if (frame.camera.width, frame.camera.height) != (self.camera.width, self.camera.height):
            raise LanguageError(
                f"node {controller_name(self.arm)!r}: a {frame.camera.width}x"
                f"{frame.camera.height} frame, but the detector is for "
                f"{self.camera.width}x{self.camera.height}"
            )
        view = self.perception.view(frame, belief.history, belief.reference)
        disturbed = view.disturbed
        since = belief.disturbed_since
        if disturbed:
            since = view.capture_time if since is None else since
            if view.capture_time - since > BLINK:
                disturbed, since = False, None
        else:
            since = None
        tracks, next_id = update_tracks(
            belief.tracks, view.sightings, view.capture_time, belief.next_id, disturbed=disturbed
        )
        return replace(
            belief,
            view=view,
            reference=belief.reference if disturbed else view,
            disturbed_since=since,
            tracks=tracks,
            next_id=next_id,
        )

    # -- Π, λ, γ ----------------------------------------------------------------------------

    def act(self, goal: Goal | None, belief: ControllerBelief) -> frozenset[Any]:
        """π_goal: the next progress and the actuator settings it implies."""
        progress = self.behaviours.step(goal, belief)
        actions: set[Any] = {progress}
        if goal is not None and progress.q_target is not None:
            actions.add(JointTargets(self.arm, progress.q_target))
        if goal is not None and progress.close is not None:
            actions.add(GripperCommand(self.arm, progress.close))
        return frozenset(actions)

    def select(self, task_parameters: frozenset[Any]) -> Any:
        """λ: the policy for the one goal for this arm among the task parameters."""
        goals = [t for t in task_parameters if isinstance(t, GOALS) and t.arm == self.arm]
        others = [t for t in task_parameters if t not in goals]
        name = controller_name(self.arm)
        if others:
            raise LanguageError(f"node {name!r}: not a goal for the {self.arm} arm: {others[0]!r}")
        if len(goals) > 1:
            raise LanguageError(f"node {name!r}: more than one goal: {sorted(map(repr, goals))}")
        return self.policies(goals[0] if goals else None)

    def update(self, actions: frozenset[Any], belief: ControllerBelief) -> ControllerBelief:
        """γ: stores the progress and the commanded pose."""
        progress = next((a for a in actions if isinstance(a, Progress)), belief.progress)
        targets = next((a for a in actions if isinstance(a, JointTargets)), None)
        if targets is None or targets.positions == belief.commanded:
            return replace(belief, progress=progress)
        tip = self.behaviours.motion.tip(targets.positions)[:3, 3]
        return replace(
            belief,
            progress=progress,
            commanded=targets.positions,
            commanded_tip=(float(tip[0]), float(tip[1]), float(tip[2])),
        )

    # -- φ up -------------------------------------------------------------------------------

    def report(self, belief: ControllerBelief) -> frozenset[ControllerReport]:
        """φ(controller → spatial): the :class:`ControllerReport` (none before the first
        reading)."""
        reading = belief.reading
        if reading is None:
            return frozenset()
        X_BaseTip = self.behaviours.motion.tip(reading.joints)
        p = X_BaseTip[:3, 3]
        view = belief.view
        camera = None
        if view is not None:
            camera = CameraView(
                self.arm,
                view.capture_time,
                tuple(float(v) for v in np.asarray(view.X_BaseCamera).reshape(-1)),
                self.intrinsics,  # type: ignore[arg-type]
            )
        return frozenset(
            {
                ControllerReport(
                    self.arm,
                    reading.time,
                    reported(belief.tracks),
                    camera,
                    (float(p[0]), float(p[1]), float(p[2])),
                    tip_yaw(X_BaseTip),
                    reading.gripper,
                    reading.effort,
                    belief.progress.status(),
                )
            }
        )

    def node(self) -> CognitiveNode[Any, Any, Any, Any]:
        """The cognitive node ``<arm>_controller``."""
        return CognitiveNode(
            name=controller_name(self.arm),
            language=CognitiveLanguage(
                belief_states=OfType(ControllerBelief),
                task_parameters=OfType(GOALS, description="goals"),
            ),
            initial_belief=ControllerBelief(self.arm),
            initial_policy=self.policies(None),
            observation_update=self.observe,
            action_update=self.update,
            policies=self.policies,
            select_policy=self.select,
        )


def _label(goal: Goal | None) -> str:
    return "hold" if goal is None else type(goal).__name__.lower()


def controller_node(
    arm: str,
    camera: CameraModel | None = None,
    alphabet: str = "ABCLTO",
    servo: bool = True,
) -> CognitiveNode[Any, Any, Any, Any]:
    """The Controller node ``<arm>_controller`` (see :class:`Controller`)."""
    return Controller(arm, camera, alphabet, servo).node()


def report_of(observations: Iterable[Any], arm: str) -> ControllerReport | None:
    """The report of ``arm`` among a node's observations (None if there is none)."""
    return next((o for o in observations if isinstance(o, ControllerReport) and o.arm == arm), None)


__all__ = ["BLINK", "Controller", "controller_name", "controller_node", "report_of"]
