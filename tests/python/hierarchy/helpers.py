"""Small nodes for the formalism's tests."""

from cogbaxter.hierarchy import CognitiveNode, Policy

STOP = Policy("stop", lambda s: frozenset())


def passive(name: str, belief: object = 0) -> CognitiveNode:
    """A node that keeps its belief, ignores observations and never acts."""
    return CognitiveNode(
        name=name, initial_belief=belief, initial_policy=STOP, observation_update=lambda o, s: s
    )
