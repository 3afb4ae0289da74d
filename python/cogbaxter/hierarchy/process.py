"""The cognitive process model (Definitions 5-9): one update cycle of an active hierarchy.

``update(X) = action_update(sensing_update(X))``: observations flow up the sensing graph in a
linear extension of its partial order, revising beliefs; then actions flow down in the reverse
order, each node selecting its policy from the task parameters its upper nodes send it, acting,
and updating its belief from its own actions. Every function here is pure: it returns a new
:class:`ActiveHierarchy` and leaves its argument unchanged (except the external world itself,
which N₀'s action update advances: see :mod:`cogbaxter.hierarchy`).

Definitions 5 and 7 as printed state their boundary cases with the connection's indices
reversed (Definition 7, read literally, would make N₀ ignore every task parameter sent to it).
This module implements the reading that Section 3.4's prose describes:

- sensing update: a node with no lower connection (only N₀, the unique source) keeps its
  belief; every other node's belief becomes τ(O, s) with O the union of its lower
  connections' sensing functions applied to the lower nodes' beliefs;
- action update: a node with no upper connection (a top node) keeps its policy; every other
  node's policy becomes λ(T) with T the union of its upper connections' task parameter
  functions applied to the upper nodes' actions.
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from typing import Any

from cogbaxter.hierarchy.active import ActiveHierarchy, ActiveNode
from cogbaxter.hierarchy.errors import HierarchyError, LanguageError
from cogbaxter.hierarchy.hierarchy import CognitiveHierarchy
from cogbaxter.hierarchy.node import CognitiveNode, Policy
from cogbaxter.hierarchy.observer import Observer

_EMPTY: frozenset[Any] = frozenset()


def _as_set(values: Any) -> frozenset[Any]:
    return values if type(values) is frozenset else frozenset(values)


def _check_members(
    node: CognitiveNode[Any, Any, Any, Any], values: frozenset[Any], which: str, source: str
) -> None:
    domain = getattr(node.language, which)
    if domain.checked:
        for value in values:
            if value not in domain:
                raise LanguageError(
                    f"node {node.name!r}: {source} gave {value!r}, which is not in its {which} "
                    f"{domain}"
                )


def _check_belief(node: CognitiveNode[Any, Any, Any, Any], belief: Any, source: str) -> None:
    if node.language.belief_states.checked and belief not in node.language.belief_states:
        raise LanguageError(
            f"node {node.name!r}: {source} returned {belief!r}, which is not in its belief "
            f"states {node.language.belief_states}"
        )


def _sense(
    h: CognitiveHierarchy, q: Sequence[ActiveNode], i: int
) -> tuple[ActiveNode, frozenset[Any]] | None:
    """Definition 5 for node i: its new active node and the observations O, or None for N₀."""
    lowers = h.lower[i]
    if not lowers:
        return None
    qi = q[i]
    node = qi.node
    checked = node.language.checked
    observations = _EMPTY
    for j, phi in lowers:
        if phi is not None:
            o = _as_set(phi(q[j].belief))
            if checked:
                _check_members(node, o, "observations", f"φ({h.nodes[j].name} -> {node.name})")
            observations = observations | o if observations else o
    belief = node.observation_update(observations, qi.belief)
    if checked:
        _check_belief(node, belief, "its observation update τ")
    return ActiveNode(node, belief, qi.policy, qi.actions), observations


def _act(
    h: CognitiveHierarchy, q: Sequence[ActiveNode], i: int
) -> tuple[ActiveNode, frozenset[Any]]:
    """Definition 7 for node i: its new active node and the task parameters T."""
    qi = q[i]
    node = qi.node
    checked = node.language.checked
    uppers = h.upper[i]
    task_parameters = _EMPTY
    policy: Policy[Any, Any]
    if uppers:
        for j, psi in uppers:
            if psi is not None:
                t = _as_set(psi(q[j].actions))
                if checked:
                    _check_members(
                        node, t, "task_parameters", f"ψ({h.nodes[j].name} -> {node.name})"
                    )
                task_parameters = task_parameters | t if task_parameters else t
        policy = node.policy_for(task_parameters)
    else:
        policy = qi.policy
    actions = _as_set(policy(qi.belief))
    if checked:
        _check_members(node, actions, "actions", f"policy {policy.name!r}")
    belief = node.action_update(actions, qi.belief)
    if checked:
        _check_belief(node, belief, "its action update γ")
    return ActiveNode(node, belief, policy, actions), task_parameters


def _indices(x: ActiveHierarchy, order: Sequence[str] | None, reverse: bool) -> Sequence[int]:
    h = x.hierarchy
    if order is None:
        return h.sensing_order[::-1] if reverse else h.sensing_order
    sensing = list(order)[::-1] if reverse else list(order)
    if not h.is_sensing_order(sensing):
        graph = "action" if reverse else "sensing"
        raise HierarchyError(
            f"{list(order)} is not a linear extension of the {graph} graph's partial order"
        )
    return [h.index[name] for name in order]


def sensing_update_node(x: ActiveHierarchy, name: str) -> ActiveHierarchy:
    """SensingUpdate'(X, Q_name) (Definition 5): update one node's belief from below."""
    sensed = _sense(x.hierarchy, x.active, x.hierarchy.index[name])
    return x if sensed is None else x.replace(name, sensed[0])


def action_update_node(x: ActiveHierarchy, name: str) -> ActiveHierarchy:
    """ActionUpdate'(X, Q_name) (Definition 7): select one node's policy from above and act."""
    return x.replace(name, _act(x.hierarchy, x.active, x.hierarchy.index[name])[0])


def sensing_update(
    x: ActiveHierarchy, order: Sequence[str] | None = None, observer: Observer | None = None
) -> ActiveHierarchy:
    """SensingUpdate(X) (Definition 6): Definition 5 applied to every node, bottom up.

    Args:
        x: the active hierarchy.
        order: node names in any linear extension of the sensing graph's partial order (Lemma 1
            says they all give the same result); default: the order precomputed by the
            hierarchy.
        observer: told, for each node updated, the observations it received and its new belief.

    Raises:
        HierarchyError: if ``order`` is not a linear extension of the sensing graph.
        LanguageError: if a node receives or produces a value outside its language.
    """
    h = x.hierarchy
    q = list(x.active)
    for i in _indices(x, order, reverse=False):
        sensed = _sense(h, q, i)
        if sensed is not None:
            q[i] = sensed[0]
            if observer is not None:
                observer.on_sensing(h.nodes[i].name, sensed[1], sensed[0].belief)
    return ActiveHierarchy._of(h, tuple(q))


def action_update(
    x: ActiveHierarchy, order: Sequence[str] | None = None, observer: Observer | None = None
) -> ActiveHierarchy:
    """ActionUpdate(X) (Definition 8): Definition 7 applied to every node, top down.

    Args:
        x: the active hierarchy.
        order: node names in any linear extension of the action graph's partial order (top
            nodes first; Lemma 2 says they all give the same result); default: the reverse of
            the hierarchy's precomputed sensing order.
        observer: told, for each node, its task parameters, selected policy, actions and the
            belief its action update produced.

    Raises:
        HierarchyError: if ``order`` is not a linear extension of the action graph.
        LanguageError: if a node receives or produces a value outside its language.
    """
    h = x.hierarchy
    q = list(x.active)
    for i in _indices(x, order, reverse=True):
        acted, task_parameters = _act(h, q, i)
        q[i] = acted
        if observer is not None:
            observer.on_action(
                h.nodes[i].name, task_parameters, acted.policy, acted.actions, acted.belief
            )
    return ActiveHierarchy._of(h, tuple(q))


def update(x: ActiveHierarchy, observer: Observer | None = None) -> ActiveHierarchy:
    """Update(X) = ActionUpdate(SensingUpdate(X)) (Definition 9): one cycle of the system.

    Args:
        x: the active hierarchy.
        observer: told what every node observed, believed, selected and did, then given the
            new active hierarchy (``on_update``). ``None`` costs nothing.
    """
    y = action_update(sensing_update(x, observer=observer), observer=observer)
    if observer is not None:
        observer.on_update(y)
    return y


def run(x: ActiveHierarchy, cycles: int, observer: Observer | None = None) -> ActiveHierarchy:
    """Applies :func:`update` ``cycles`` times and returns the last active hierarchy."""
    for _ in range(cycles):
        x = update(x, observer)
    return x


def trajectory(x: ActiveHierarchy, observer: Observer | None = None) -> Iterator[ActiveHierarchy]:
    """X, Update(X), Update(Update(X)), ... without end (slice it with itertools.islice)."""
    while True:
        yield x
        x = update(x, observer)
