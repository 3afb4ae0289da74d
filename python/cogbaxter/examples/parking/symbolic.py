"""N₂: the symbolic node, too_far / too_close / on_target.

Its observations are its belief states (τ₂ replaces the belief with the observation), its
actions F₂ and B₂ ask for moving forwards or backwards, and its one policy π₂⁰ maps on_target
to {}, too_far to {B₂} and too_close to {F₂}. It is the top node: no task parameters.
"""

from __future__ import annotations

from cogbaxter.hierarchy import (
    CognitiveLanguage,
    CognitiveNode,
    FiniteSet,
    Policy,
    keep_belief,
    replace_with_observation,
)

TOO_FAR, TOO_CLOSE, ON_TARGET = "too_far", "too_close", "on_target"
STATES = (TOO_CLOSE, ON_TARGET, TOO_FAR)
FORWARDS, BACKWARDS = "F2", "B2"

_RESPONSE = {
    ON_TARGET: frozenset(),
    TOO_FAR: frozenset({BACKWARDS}),
    TOO_CLOSE: frozenset({FORWARDS}),
}

PI_2 = Policy("π₂⁰", _RESPONSE.__getitem__)


SYMBOLIC = "symbolic"
"""N₂'s name in the parking hierarchy."""


def symbolic_node(name: str = SYMBOLIC) -> CognitiveNode:
    """N₂, starting on_target."""
    return CognitiveNode(
        name=name,
        language=CognitiveLanguage(
            belief_states=FiniteSet(STATES),
            actions=FiniteSet({FORWARDS, BACKWARDS}),
            task_parameters=FiniteSet(()),
            observations=FiniteSet(STATES),
        ),
        initial_belief=ON_TARGET,
        initial_policy=PI_2,
        observation_update=replace_with_observation,
        action_update=keep_belief,
    )
