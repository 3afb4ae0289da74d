"""Cognitive hierarchies (Definition 2): H = (N, N₀, F).

Nodes are connected by pairs ⟨φ_ij, ψ_ji⟩: the sensing function φ_ij carries observations up
from N_i to N_j, and the task parameter function ψ_ji carries N_j's actions down to N_i as task
parameters. The sensing graph must be a DAG whose unique source is the external node N₀; the
action graph is its converse (the same edges reversed), so N₀ is then its unique sink.

Construction validates all of this and precomputes the update orders, so that an update cycle
does no graph work.
"""

from __future__ import annotations

import heapq
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass
from typing import Any

from cogbaxter.hierarchy.errors import HierarchyError
from cogbaxter.hierarchy.node import CognitiveNode

SensingFunction = Callable[[Any], frozenset[Any]]
"""φ_ij: S_i → 2^(O_j), from the lower node's belief to the upper node's observations."""

TaskParameterFunction = Callable[[frozenset[Any]], frozenset[Any]]
"""ψ_ji: 2^(A_j) → 2^(T_i), from the upper node's actions to the lower node's task parameters."""


@dataclass(frozen=True)
class Connection:
    """One pair ⟨φ_ij, ψ_ji⟩ of F, connecting N_i (``lower``) to N_j (``upper``).

    Either function may be ``None``, the empty function, which always returns the empty set
    (a connection with actions but no sensing, or the reverse).

    Attributes:
        lower: the name of N_i, the node sensed and tasked.
        upper: the name of N_j, the node that senses and tasks.
        sensing: φ_ij, or None.
        task_parameters: ψ_ji, or None.
    """

    lower: str
    upper: str
    sensing: SensingFunction | None = None
    task_parameters: TaskParameterFunction | None = None

    def __str__(self) -> str:
        return f"{self.lower} -> {self.upper}"


class CognitiveHierarchy:
    """A validated cognitive hierarchy H = (N, N₀, F) (Definition 2).

    Args:
        nodes: the cognitive nodes N, with unique names, N₀ among them.
        external: N₀ (the node or its name), the proxy for the external world.
        connections: F, the connections between nodes.

    Raises:
        HierarchyError: naming the nodes involved, if names repeat, N₀ is missing, a
            connection names an unknown node, connects a node to itself or repeats another,
            N₀ senses another node, the sensing graph has a cycle (the cycle is named), or a
            node other than N₀ has no lower connection (N₀ must be the unique source).

    Attributes:
        nodes: the nodes in declaration order; node ``i`` of every per-node table.
        external: N₀.
        connections: F, in declaration order.
        sensing_order: node indices in a linear extension of the sensing graph (N₀ first).
        action_order: the same reversed, a linear extension of the action graph (N₀ last).
        lower: for each node index, ``(j, φ)`` for every connection from a lower node j.
        upper: for each node index, ``(j, ψ)`` for every connection to an upper node j.
    """

    def __init__(
        self,
        nodes: Iterable[CognitiveNode[Any, Any, Any, Any]],
        external: CognitiveNode[Any, Any, Any, Any] | str,
        connections: Iterable[Connection],
    ) -> None:
        self.nodes: tuple[CognitiveNode[Any, Any, Any, Any], ...] = tuple(nodes)
        self.connections: tuple[Connection, ...] = tuple(connections)
        self.index: dict[str, int] = {}
        for i, node in enumerate(self.nodes):
            if node.name in self.index:
                raise HierarchyError(f"two nodes are named {node.name!r}")
            self.index[node.name] = i
        external_name = external if isinstance(external, str) else external.name
        if external_name not in self.index:
            raise HierarchyError(
                f"the external node N₀ {external_name!r} is not one of the nodes "
                f"{sorted(self.index)}"
            )
        self.external = self.nodes[self.index[external_name]]
        self._check_connections()
        count = len(self.nodes)
        lower: list[list[tuple[int, SensingFunction | None]]] = [[] for _ in range(count)]
        upper: list[list[tuple[int, TaskParameterFunction | None]]] = [[] for _ in range(count)]
        for c in self.connections:
            i, j = self.index[c.lower], self.index[c.upper]
            lower[j].append((i, c.sensing))
            upper[i].append((j, c.task_parameters))
        self.lower = tuple(tuple(edges) for edges in lower)
        self.upper = tuple(tuple(edges) for edges in upper)
        self._check_acyclic()
        self._check_unique_source()
        self.sensing_order: tuple[int, ...] = self._topological_order()
        self.action_order: tuple[int, ...] = self.sensing_order[::-1]
        # What the process model needs of each node, built by it on first use and kept here
        # so that a cycle finds it with one attribute read.
        self._process_plan: Any = None

    def node(self, name: str) -> CognitiveNode[Any, Any, Any, Any]:
        """The node called ``name``.

        Raises:
            KeyError: if there is none.
        """
        try:
            return self.nodes[self.index[name]]
        except KeyError:
            raise KeyError(f"no node named {name!r} in the hierarchy") from None

    @property
    def names(self) -> tuple[str, ...]:
        """The node names in declaration order."""
        return tuple(node.name for node in self.nodes)

    def is_sensing_order(self, order: Sequence[str]) -> bool:
        """Whether ``order`` lists every node once, each after all the nodes below it.

        Such a sequence is what Definition 6 calls an order satisfying the partial ordering
        of the sensing graph; reversed, it satisfies that of the action graph (Definition 8).
        """
        if sorted(order) != sorted(self.index):
            return False
        position = {name: k for k, name in enumerate(order)}
        return all(position[c.lower] < position[c.upper] for c in self.connections)

    def _check_connections(self) -> None:
        seen: set[tuple[str, str]] = set()
        for c in self.connections:
            for end in (c.lower, c.upper):
                if end not in self.index:
                    raise HierarchyError(f"connection {c} names the unknown node {end!r}")
            if c.lower == c.upper:
                raise HierarchyError(f"connection {c} connects node {c.lower!r} to itself")
            if (c.lower, c.upper) in seen:
                raise HierarchyError(f"connection {c} is given twice")
            seen.add((c.lower, c.upper))
            if c.upper == self.external.name:
                raise HierarchyError(
                    f"connection {c}: the external node {self.external.name!r} senses no "
                    "other node (it must be the unique source of the sensing graph)"
                )

    def _check_acyclic(self) -> None:
        white, grey, black = 0, 1, 2
        colour = [white] * len(self.nodes)
        path: list[int] = []

        def visit(i: int) -> None:
            colour[i] = grey
            path.append(i)
            for j, _ in self.upper[i]:
                if colour[j] == grey:
                    cycle = [*path[path.index(j) :], j]
                    names = " -> ".join(self.nodes[k].name for k in cycle)
                    raise HierarchyError(f"the sensing graph has a cycle: {names}")
                if colour[j] == white:
                    visit(j)
            path.pop()
            colour[i] = black

        for i in range(len(self.nodes)):
            if colour[i] == white:
                visit(i)

    def _check_unique_source(self) -> None:
        sources = [n.name for i, n in enumerate(self.nodes) if not self.lower[i]]
        extra = [name for name in sources if name != self.external.name]
        if extra:
            raise HierarchyError(
                f"the sensing graph has sources other than the external node "
                f"{self.external.name!r}: {extra} (each node except N₀ needs a lower connection)"
            )

    def _topological_order(self) -> tuple[int, ...]:
        # Kahn's algorithm; ties go to declaration order so that the order is reproducible.
        pending = [len(edges) for edges in self.lower]
        ready = [i for i, n in enumerate(pending) if n == 0]
        heapq.heapify(ready)
        order: list[int] = []
        while ready:
            i = heapq.heappop(ready)
            order.append(i)
            for j, _ in self.upper[i]:
                pending[j] -= 1
                if pending[j] == 0:
                    heapq.heappush(ready, j)
        return tuple(order)

    def __repr__(self) -> str:
        return f"CognitiveHierarchy(nodes={list(self.names)}, external={self.external.name!r})"
