"""Active cognitive nodes and hierarchies (Definitions 3 and 4): the state of a running system.

An :class:`ActiveNode` is the paper's tuple Q = (N, s, π, a); an :class:`ActiveHierarchy` is
X = (H, Q), one active node per node of H. Both are immutable values: an update returns a new
active hierarchy and leaves its argument as it was.
"""

from __future__ import annotations

from collections.abc import Iterator
from typing import Any, NamedTuple

from cogbaxter.hierarchy.hierarchy import CognitiveHierarchy
from cogbaxter.hierarchy.node import CognitiveNode, Policy


class ActiveNode(NamedTuple):
    """An active cognitive node Q = (N, s, π, a) (Definition 3).

    Attributes:
        node: N, the cognitive node.
        belief: s ∈ S, its current belief state.
        policy: π ∈ Π, its current policy.
        actions: a ⊆ A, its current set of actions.
    """

    node: CognitiveNode[Any, Any, Any, Any]
    belief: Any
    policy: Policy[Any, Any]
    actions: frozenset[Any]

    @classmethod
    def initial(cls, node: CognitiveNode[Any, Any, Any, Any]) -> ActiveNode:
        """(N, s⁰, π⁰, {}): the node as it starts."""
        return cls(node, node.initial_belief, node.initial_policy, frozenset())


class ActiveHierarchy:
    """An active cognitive hierarchy X = (H, Q) (Definition 4).

    Args:
        hierarchy: H.
        active: Q, one active node per node of H, in ``hierarchy.nodes`` order.

    Raises:
        ValueError: if ``active`` does not match the hierarchy's nodes one to one.
    """

    __slots__ = ("active", "hierarchy")

    def __init__(self, hierarchy: CognitiveHierarchy, active: tuple[ActiveNode, ...]) -> None:
        if len(active) != len(hierarchy.nodes) or not all(
            q.node is n for q, n in zip(active, hierarchy.nodes, strict=False)
        ):
            raise ValueError("active nodes must correspond one to one with the hierarchy's nodes")
        self.hierarchy = hierarchy
        self.active = active

    @classmethod
    def _of(cls, hierarchy: CognitiveHierarchy, active: tuple[ActiveNode, ...]) -> ActiveHierarchy:
        # The process model builds active nodes from the hierarchy's own, so the
        # correspondence holds by construction and is not re-checked every cycle.
        x = cls.__new__(cls)
        x.hierarchy = hierarchy
        x.active = active
        return x

    @classmethod
    def initial(cls, hierarchy: CognitiveHierarchy) -> ActiveHierarchy:
        """The initial active hierarchy: every node with s⁰, π⁰ and no actions."""
        return cls._of(hierarchy, tuple(ActiveNode.initial(n) for n in hierarchy.nodes))

    def __getitem__(self, name: str) -> ActiveNode:
        """The active node of the node called ``name``."""
        return self.active[self.hierarchy.index[name]]

    def __iter__(self) -> Iterator[ActiveNode]:
        return iter(self.active)

    def belief(self, name: str) -> Any:
        """The current belief state of the node called ``name``."""
        return self[name].belief

    def actions(self, name: str) -> frozenset[Any]:
        """The current actions of the node called ``name``."""
        return self[name].actions

    def replace(self, name: str, active: ActiveNode) -> ActiveHierarchy:
        """X with Q_name replaced: (H, Q \\ {Q_name} ∪ {active})."""
        i = self.hierarchy.index[name]
        if active.node is not self.active[i].node:
            raise ValueError(f"the replacement for {name!r} is an active node of another node")
        return ActiveHierarchy._of(
            self.hierarchy, (*self.active[:i], active, *self.active[i + 1 :])
        )

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, ActiveHierarchy):
            return NotImplemented
        return self.hierarchy is other.hierarchy and self.active == other.active

    def __hash__(self) -> int:
        return hash((id(self.hierarchy), self.active))

    def __repr__(self) -> str:
        body = ", ".join(f"{q.node.name}: {q.belief!r}" for q in self.active)
        return f"ActiveHierarchy({body})"
