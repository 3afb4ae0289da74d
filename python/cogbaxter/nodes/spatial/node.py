"""The Spatial node as a cognitive node of the formalism (Definition 1; the paper's Section 4).

=========================  =================================================================
formalism                  Spatial node
=========================  =================================================================
belief state s             :class:`SpatialBelief`: the mind's-eye scene's physics state (a
                           value), each block's bookkeeping and pose, each arm's last report,
                           the abstraction's hysteresis state, the goals chosen and failures
observations O             :class:`ControllerReport`\\ s, at most one per arm and cycle
observation update τ       :func:`~cogbaxter.nodes.spatial.sensing.sense`: create, move,
                           delete (visual persistence), object permanence, held blocks, one
                           cycle of physics, abstraction
task parameters T          the TR node's robotic actions, ``("pickup", "left", "A",
                           "left_table")``
policies Π                 a :class:`PolicyFamily`: π_θ turns the action set θ into one goal
                           per arm (:mod:`~cogbaxter.nodes.spatial.goals`) plus
                           :class:`GoalChoice` (read only by γ)
policy selection λ         λ(T) = π_T; λ({}) = π⁰ sends every arm home
action update γ            keeps the goals chosen (so a goal stays the same value while its
                           action persists) and the failures
=========================  =================================================================

The sensing function of the spatial → tr edge is :func:`percepts` (the abstracted facts and
the failures), the task parameter function of the spatial → ``<arm>_controller`` edge is
:func:`goals_for`.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass, replace
from types import MappingProxyType
from typing import Any

from cogbaxter.hierarchy import (
    CognitiveLanguage,
    CognitiveNode,
    LanguageError,
    OfType,
    Policy,
    PolicyFamily,
)
from cogbaxter.nodes.records import ControllerReport, Goal, Home, Look, Pick, Put
from cogbaxter.nodes.spatial.belief import (
    Action,
    ChosenGoal,
    Fact,
    Failure,
    SpatialBelief,
    SpatialConfig,
)
from cogbaxter.nodes.spatial.goals import choose
from cogbaxter.nodes.spatial.minds_eye import MindsEye
from cogbaxter.nodes.spatial.sensing import reports_of, sense

SPATIAL = "spatial"
"""The Spatial node's name in the Baxter hierarchy."""


@dataclass(frozen=True)
class GoalChoice:
    """The Spatial node's own action: the goals π_θ chose and the failures, for γ."""

    goals: tuple[tuple[str, ChosenGoal], ...]
    failures: tuple[tuple[str, Failure], ...]


def percepts(belief: SpatialBelief) -> frozenset[Fact]:
    """φ(spatial → tr): the abstracted facts plus ``goal_failed(Arm, Kind)`` for failures."""
    failed = {("goal_failed", arm, f.kind) for arm, f in belief.failures.items()}
    return belief.facts | failed


def goals_for(arm: str) -> Any:
    """ψ(spatial → ``<arm>_controller``): the goals among the node's actions for that arm."""

    def select(actions: frozenset[Any]) -> frozenset[Goal]:
        return frozenset(
            a for a in actions if isinstance(a, Home | Pick | Put | Look) and a.arm == arm
        )

    return select


def _action(value: object) -> bool:
    return isinstance(value, tuple) and len(value) >= 1 and all(isinstance(v, str) for v in value)


def spatial_node(
    workspace: MindsEye | None = None, name: str = SPATIAL
) -> CognitiveNode[Any, Any, Any, Any]:
    """A new Spatial node with its own workspace (mind's-eye and imagination scenes).

    Args:
        workspace: the node's fixed machinery (default: a new one with default settings).
        name: its name in the hierarchy.
    """
    ws = workspace if workspace is not None else MindsEye(SpatialConfig())
    initial = SpatialBelief(ws.initial_state())

    @functools.lru_cache(maxsize=4)
    def decide(actions: frozenset[Action], belief: SpatialBelief) -> GoalChoice:
        # Pure in (actions, belief); beliefs are immutable values compared by identity, so γ
        # reuses what π has just computed instead of predicting again.
        chosen, failures = choose(ws, belief, sorted(actions))
        return GoalChoice(tuple(sorted(chosen.items())), tuple(sorted(failures.items())))

    def act(actions: frozenset[Action], belief: SpatialBelief) -> frozenset[Any]:
        choice = decide(actions, belief)
        return frozenset(c.goal for _, c in choice.goals) | {choice}

    family: PolicyFamily[frozenset[Action], SpatialBelief, Any] = PolicyFamily(
        "goals",
        act,
        OfType(frozenset, lambda s: all(_action(a) for a in s), "sets of TR actions"),
        label=lambda actions: ", ".join(" ".join(a) for a in sorted(actions)) or "home",
    )
    initial_policy = family(frozenset())

    def select(parameters: frozenset[Action]) -> Policy[SpatialBelief, Any]:
        return family(frozenset(parameters)) if parameters else initial_policy

    def observe(observations: frozenset[Any], belief: SpatialBelief) -> SpatialBelief:
        try:
            return sense(ws, reports_of(observations), belief)
        except (TypeError, ValueError) as exc:
            raise LanguageError(f"node {name!r}: {exc}") from exc

    def update(actions: frozenset[Any], belief: SpatialBelief) -> SpatialBelief:
        choices = [a for a in actions if isinstance(a, GoalChoice)]
        if len(choices) != 1:
            raise LanguageError(f"node {name!r}: its actions must hold one GoalChoice")
        choice = choices[0]
        return replace(
            belief,
            goals=MappingProxyType(dict(choice.goals)),
            failures=MappingProxyType(dict(choice.failures)),
        )

    language = CognitiveLanguage(
        belief_states=OfType(SpatialBelief, description="spatial beliefs"),
        actions=OfType((Home, Pick, Put, Look, GoalChoice), description="goals"),
        task_parameters=OfType(tuple, _action, "TR robotic actions"),
        observations=OfType(ControllerReport, description="controller reports"),
    )
    return CognitiveNode(
        name=name,
        language=language,
        initial_belief=initial,
        initial_policy=initial_policy,
        policies=family,
        select_policy=select,
        observation_update=observe,
        action_update=update,
    )


__all__ = ["SPATIAL", "GoalChoice", "goals_for", "percepts", "spatial_node"]
