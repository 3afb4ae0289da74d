"""The simulated world as the formalism's external node N₀.

N₀ = (L₀, Π₀, λ₀, τ₀, γ₀, s⁰, π⁰) with

- belief s: the :class:`~cogbaxter.world.simulation.BaxterWorld` itself, an opaque handle.
  The world is a simulation that cannot be copied cheaply, so γ₀ advances it **in place** and
  returns the same object: an :class:`~cogbaxter.hierarchy.ActiveHierarchy` kept from an
  earlier cycle refers to the world as it is now, not as it was then.
- task parameters T: actuator settings from the controllers, :class:`JointTargets` and
  :class:`GripperCommand` (at most one of each per arm).
- policies Π₀: the family {π_θ} indexed by a set θ of actuator settings (a
  :class:`~cogbaxter.hierarchy.PolicyFamily`, since θ ranges over an infinite set);
  π_θ(s) = θ: the world's actions are the settings it applies.
- λ₀(T) = π_T: the policy that applies the given settings. λ₀({}) = π_{} = π⁰, which applies
  none: the arms hold where they are and the grippers keep their last command.
- γ₀(a, s): applies the settings a to the world and advances it by one cycle (the physics
  substeps, the human, the cameras), then returns s.
- τ₀ is never called (N₀ has no lower node); it keeps the belief.

The sensing function of the world → ``<arm>_controller`` edge (:func:`arm_sensing`) returns
what crosses it (ARCHITECTURE.md): that arm's newest :class:`CameraFrame` (with its capture
time) and its :class:`ArmReading` (7 measured joints, gripper state, effort). Ground truth is
never among them; it is :attr:`BaxterWorld.truth`, for tests, benchmarks and video.
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import Any

from cogbaxter.baxter.names import check_arm
from cogbaxter.baxter.records import (
    ActuatorSetting,
    ArmReading,
    CameraFrame,
    GripperCommand,
    JointTargets,
)
from cogbaxter.hierarchy import (
    CognitiveLanguage,
    CognitiveNode,
    Domain,
    LanguageError,
    OfType,
    PolicyFamily,
    SensingFunction,
    TaskParameterFunction,
)
from cogbaxter.world.simulation import BaxterWorld

WORLD = "world"
"""The world node's name in the Baxter hierarchy."""


def conflict(settings: Iterable[Any]) -> str | None:
    """Why ``settings`` is not one consistent set of actuator settings, or None if it is."""
    seen: dict[tuple[type, str], ActuatorSetting] = {}
    for setting in settings:
        if not isinstance(setting, JointTargets | GripperCommand):
            return f"{setting!r} is not an actuator setting"
        key = (type(setting), setting.arm)
        if key in seen:
            return f"two settings for one actuator: {seen[key]} and {setting}"
        seen[key] = setting
    return None


class ActuatorSettings(Domain):
    """Θ: the finite sets of actuator settings with at most one of each kind per arm."""

    def __contains__(self, item: object) -> bool:
        return isinstance(item, frozenset) and conflict(item) is None

    def __str__(self) -> str:
        return "sets of actuator settings (at most one JointTargets and one GripperCommand per arm)"


SETTINGS = ActuatorSettings()


def _label(settings: frozenset[ActuatorSetting]) -> str:
    if not settings:
        return "hold"
    parts = []
    for s in sorted(settings, key=lambda s: (s.arm, type(s).__name__)):
        if isinstance(s, GripperCommand):
            parts.append(f"{s.arm} gripper {'close' if s.close else 'open'}")
        else:
            parts.append(f"{s.arm} joints")
    return ", ".join(parts)


APPLY: PolicyFamily[frozenset[ActuatorSetting], BaxterWorld, ActuatorSetting] = PolicyFamily(
    "apply", lambda settings, _world: settings, SETTINGS, _label
)
"""Π₀: π_θ applies the actuator settings θ (its actions are θ itself)."""


def _select(task_parameters: frozenset[Any]) -> Any:
    reason = conflict(task_parameters)
    if reason is not None:
        raise LanguageError(f"node {WORLD!r}: {reason}")
    return APPLY(frozenset(task_parameters))


def _advance(actions: frozenset[ActuatorSetting], world: BaxterWorld) -> BaxterWorld:
    world.apply(actions)
    world.advance()
    return world


def _keep(observations: frozenset[Any], world: BaxterWorld) -> BaxterWorld:
    return world


def world_node(world: BaxterWorld, name: str = WORLD) -> CognitiveNode[Any, Any, Any, Any]:
    """N₀ for ``world`` (see the module's description). The node's belief is ``world``, which
    its action update advances in place."""
    return CognitiveNode(
        name=name,
        language=CognitiveLanguage(
            belief_states=OfType(BaxterWorld),
            task_parameters=OfType((JointTargets, GripperCommand), description="actuator settings"),
        ),
        initial_belief=world,
        initial_policy=APPLY(frozenset()),
        observation_update=_keep,
        action_update=_advance,
        policies=APPLY,
        select_policy=_select,
    )


def arm_sensing(arm: str) -> SensingFunction:
    """φ(world → ``<arm>_controller``): that arm's :class:`ArmReading` and newest
    :class:`CameraFrame` (none before the first frame is delivered).

    Raises:
        ValueError: for an unknown arm.
    """
    check_arm(arm)

    def sense(world: BaxterWorld) -> frozenset[ArmReading | CameraFrame]:
        return world.observations(arm)

    sense.__name__ = f"sense_{arm}_arm"
    return sense


def arm_settings(arm: str) -> TaskParameterFunction:
    """ψ(``<arm>_controller`` → world) for a controller whose actions include actuator
    settings: those of its actions that are settings for ``arm`` (anything else it does is its
    own business)."""

    def settings(actions: frozenset[Any]) -> frozenset[ActuatorSetting]:
        return frozenset(
            a for a in actions if isinstance(a, JointTargets | GripperCommand) and a.arm == arm
        )

    settings.__name__ = f"{arm}_arm_settings"
    return settings


__all__ = [
    "APPLY",
    "SETTINGS",
    "WORLD",
    "ActuatorSettings",
    "arm_sensing",
    "arm_settings",
    "conflict",
    "world_node",
]
