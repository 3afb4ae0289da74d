"""The symbolic blocks world as the formalism's external node N₀ of the symbolic runs.

N₀ = (L₀, Π₀, λ₀, τ₀, γ₀, s⁰, π⁰) with

- belief s: a :class:`SymbolicEnvironment`, the blocks world together with the human who
  interferes with it, an opaque handle that γ₀ advances **in place** (as the simulated
  world's node does, :mod:`cogbaxter.world.node`).
- task parameters T: robotic actions, ``("pickup", arm, block, table)`` and the others of
  :mod:`cogbaxter.symbolic_world`, from the node above (the TR node's action set).
- policies Π₀: the family {π_θ} indexed by a set θ of actions; π_θ(s) = θ.
- λ₀(T) = π_T; λ₀({}) = π⁰ does nothing: the arms stop.
- γ₀(a, s): the arms carry out a for one cycle period (``SymbolicWorld.step``), then the
  human does whatever is due by the new time; returns s.
- τ₀ is never called (N₀ has no lower node); it keeps the belief.

The sensing function of the edge above (:func:`percepts`) is the world's complete set of
percept facts; the edge into a TR node narrows it to what the program declares
(:class:`~cogbaxter.tr.node.PerceptFilter`).
"""

from __future__ import annotations

import math
from typing import Any

from cogbaxter.hierarchy import (
    CognitiveLanguage,
    CognitiveNode,
    LanguageError,
    OfType,
    PolicyFamily,
)
from cogbaxter.symbolic_world import Action, Fact, Human, SymbolicWorld

SYMBOLIC_WORLD = "world"
"""The symbolic world node's name in its hierarchy."""


class SymbolicEnvironment:
    """What N₀ stands for in a symbolic run: the world, its human and its clock's step.

    Constructing it lets the human do whatever is due at the world's current time, so that
    the first sensing update sees the world as the human leaves it then.

    Args:
        world: the blocks world.
        human: who interferes, or None.
        dt: the cycle period, seconds of simulated time per update.

    Raises:
        ValueError: if ``dt`` is not positive and finite.
    """

    def __init__(self, world: SymbolicWorld, human: Human | None = None, dt: float = 0.25) -> None:
        if not (math.isfinite(dt) and dt > 0):
            raise ValueError(f"dt must be positive and finite, got {dt}")
        self.world = world
        self.human = human
        self.dt = dt
        if human is not None:
            human.act(world)

    def advance(self, actions: frozenset[Action]) -> None:
        """One cycle: the arms carry out ``actions`` for ``dt``, then the human acts.

        Raises:
            ValueError: for a malformed action or two actions for one arm.
        """
        # A set has no order; the world's step is the same for any order of its actions.
        self.world.step(self.dt, actions)
        if self.human is not None:
            self.human.act(self.world)


def _label(actions: frozenset[Action]) -> str:
    return ", ".join(sorted(f"{a[0]}({', '.join(a[1:])})" for a in actions)) or "idle"


DO: PolicyFamily[frozenset[Action], SymbolicEnvironment, Action] = PolicyFamily(
    "do", lambda actions, _environment: actions, OfType(frozenset), _label
)
"""Π₀: π_θ carries out the actions θ (its actions are θ itself)."""


def _select(task_parameters: frozenset[Any]) -> Any:
    return DO(frozenset(task_parameters))


def _keep(observations: frozenset[Any], environment: SymbolicEnvironment) -> SymbolicEnvironment:
    return environment


def symbolic_world_node(
    environment: SymbolicEnvironment, name: str = SYMBOLIC_WORLD
) -> CognitiveNode[Any, Any, Any, Any]:
    """N₀ for ``environment`` (see the module's description); its action update advances the
    environment in place.

    Raises:
        LanguageError (in an update): when the actions it is tasked with are malformed or
            ask one arm for two things at once.
    """

    def advance(actions: frozenset[Action], env: SymbolicEnvironment) -> SymbolicEnvironment:
        try:
            env.advance(actions)
        except ValueError as exc:
            raise LanguageError(f"node {name!r}: {exc}") from exc
        return env

    return CognitiveNode(
        name=name,
        language=CognitiveLanguage(
            belief_states=OfType(SymbolicEnvironment),
            task_parameters=OfType(tuple, description="robotic actions"),
        ),
        initial_belief=environment,
        initial_policy=DO(frozenset()),
        observation_update=_keep,
        action_update=advance,
        policies=DO,
        select_policy=_select,
    )


def percepts(environment: SymbolicEnvironment) -> frozenset[Fact]:
    """φ(world → the node above): every percept fact the world shows now."""
    return frozenset(environment.world.percepts())


__all__ = [
    "DO",
    "SYMBOLIC_WORLD",
    "SymbolicEnvironment",
    "percepts",
    "symbolic_world_node",
]
