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
from typing import Any, NamedTuple

from cogbaxter.hierarchy.active import ActiveHierarchy, ActiveNode
from cogbaxter.hierarchy.errors import HierarchyError, LanguageError
from cogbaxter.hierarchy.hierarchy import (
    CognitiveHierarchy,
    SensingFunction,
    TaskParameterFunction,
)
from cogbaxter.hierarchy.language import Domain
from cogbaxter.hierarchy.node import CognitiveNode, Policy
from cogbaxter.hierarchy.observer import Observer

_EMPTY: frozenset[Any] = frozenset()


class _NodePlan(NamedTuple):
    """What the update loop needs of one node, looked up once per hierarchy.

    A domain is None when the node does not constrain it, so an unchecked node pays nothing.
    """

    node: CognitiveNode[Any, Any, Any, Any]
    lower: tuple[tuple[int, SensingFunction | None], ...]
    upper: tuple[tuple[int, TaskParameterFunction | None], ...]
    beliefs: Domain | None
    actions: Domain | None
    task_parameters: Domain | None
    observations: Domain | None


def _plan(h: CognitiveHierarchy) -> tuple[_NodePlan, ...]:
    plan: tuple[_NodePlan, ...] | None = h._process_plan
    if plan is None:

        def checked(domain: Domain) -> Domain | None:
            return domain if domain.checked else None

        plan = tuple(
            _NodePlan(
                node,
                h.lower[i],
                h.upper[i],
                checked(node.language.belief_states),
                checked(node.language.actions),
                checked(node.language.task_parameters),
                checked(node.language.observations),
            )
            for i, node in enumerate(h.nodes)
        )
        h._process_plan = plan
    return plan


def _reject(domain: Domain, bad: tuple[Any], node: str, which: str, source: str) -> None:
    """Raises the LanguageError for ``bad[0]``, a value from ``source`` outside ``domain``."""
    raise LanguageError(
        f"node {node!r}: {source} gave {bad[0]!r}, which is not in its {which} {domain}"
    )


def _reject_belief(domain: Domain, belief: Any, node: str, source: str) -> None:
    raise LanguageError(
        f"node {node!r}: {source} returned {belief!r}, which is not in its belief states {domain}"
    )


# The checks below test membership inline and format a message only on failure: they run
# for every declared set of every node in every cycle.


def _sense(
    h: CognitiveHierarchy, p: _NodePlan, q: Sequence[ActiveNode], i: int
) -> tuple[ActiveNode, frozenset[Any]] | None:
    """Definition 5 for node i: its new active node and the observations O, or None for N₀."""
    if not p.lower:
        return None
    qi = q[i]
    node = p.node
    observations = _EMPTY
    for j, phi in p.lower:
        if phi is not None:
            o = phi(q[j].belief)
            if type(o) is not frozenset:
                o = frozenset(o)
            if p.observations is not None and (bad := p.observations.outsider(o)) is not None:
                source = f"φ({h.nodes[j].name} -> {node.name})"
                _reject(p.observations, bad, node.name, "observations", source)
            observations = observations | o if observations else o
    belief = node.observation_update(observations, qi.belief)
    if p.beliefs is not None and belief not in p.beliefs:
        _reject_belief(p.beliefs, belief, node.name, "its observation update τ")
    return ActiveNode(node, belief, qi.policy, qi.actions), observations


def _act(
    h: CognitiveHierarchy, p: _NodePlan, q: Sequence[ActiveNode], i: int
) -> tuple[ActiveNode, frozenset[Any]]:
    """Definition 7 for node i: its new active node and the task parameters T."""
    qi = q[i]
    node = p.node
    task_parameters = _EMPTY
    policy: Policy[Any, Any]
    if p.upper:
        for j, psi in p.upper:
            if psi is not None:
                t = psi(q[j].actions)
                if type(t) is not frozenset:
                    t = frozenset(t)
                domain = p.task_parameters
                if domain is not None and (bad := domain.outsider(t)) is not None:
                    source = f"ψ({h.nodes[j].name} -> {node.name})"
                    _reject(domain, bad, node.name, "task parameters", source)
                task_parameters = task_parameters | t if task_parameters else t
        assert node.select_policy is not None  # set by CognitiveNode
        policy = node.select_policy(task_parameters)
        if policy is not qi.policy:  # the current policy is known to be one of Π
            node.check_policy(policy, task_parameters)
    else:
        policy = qi.policy
    actions = policy.act(qi.belief)
    if type(actions) is not frozenset:
        actions = frozenset(actions)
    if p.actions is not None and (bad := p.actions.outsider(actions)) is not None:
        _reject(p.actions, bad, node.name, "actions", f"policy {policy.name!r}")
    belief = node.action_update(actions, qi.belief)
    if p.beliefs is not None and belief not in p.beliefs:
        _reject_belief(p.beliefs, belief, node.name, "its action update γ")
    return ActiveNode(node, belief, policy, actions), task_parameters


def _indices(x: ActiveHierarchy, order: Sequence[str] | None, reverse: bool) -> Sequence[int]:
    h = x.hierarchy
    if order is None:
        return h.action_order if reverse else h.sensing_order
    sensing = list(order)[::-1] if reverse else list(order)
    if not h.is_sensing_order(sensing):
        graph = "action" if reverse else "sensing"
        raise HierarchyError(
            f"{list(order)} is not a linear extension of the {graph} graph's partial order"
        )
    return [h.index[name] for name in order]


def _sensing_pass(
    h: CognitiveHierarchy,
    plan: tuple[_NodePlan, ...],
    q: list[ActiveNode],
    indices: Sequence[int],
    observer: Observer | None,
) -> None:
    """Definition 5 for each node of ``indices`` in turn, replacing its entry of ``q``."""
    for i in indices:
        sensed = _sense(h, plan[i], q, i)
        if sensed is not None:
            q[i] = sensed[0]
            if observer is not None:
                observer.on_sensing(h.nodes[i].name, sensed[1], sensed[0].belief)


def _action_pass(
    h: CognitiveHierarchy,
    plan: tuple[_NodePlan, ...],
    q: list[ActiveNode],
    indices: Sequence[int],
    observer: Observer | None,
) -> None:
    """Definition 7 for each node of ``indices`` in turn, replacing its entry of ``q``."""
    for i in indices:
        acted, task_parameters = _act(h, plan[i], q, i)
        q[i] = acted
        if observer is not None:
            observer.on_action(
                h.nodes[i].name, task_parameters, acted.policy, acted.actions, acted.belief
            )


def sensing_update_node(x: ActiveHierarchy, name: str) -> ActiveHierarchy:
    """SensingUpdate'(X, Q_name) (Definition 5): update one node's belief from below."""
    h = x.hierarchy
    i = h.index[name]
    sensed = _sense(h, _plan(h)[i], x.active, i)
    return x if sensed is None else x.replace(name, sensed[0])


def action_update_node(x: ActiveHierarchy, name: str) -> ActiveHierarchy:
    """ActionUpdate'(X, Q_name) (Definition 7): select one node's policy from above and act."""
    h = x.hierarchy
    i = h.index[name]
    return x.replace(name, _act(h, _plan(h)[i], x.active, i)[0])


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
    _sensing_pass(h, _plan(h), q, _indices(x, order, reverse=False), observer)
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
    _action_pass(h, _plan(h), q, _indices(x, order, reverse=True), observer)
    return ActiveHierarchy._of(h, tuple(q))


def update(x: ActiveHierarchy, observer: Observer | None = None) -> ActiveHierarchy:
    """Update(X) = ActionUpdate(SensingUpdate(X)) (Definition 9): one cycle of the system.

    Args:
        x: the active hierarchy.
        observer: told what every node observed, believed, selected and did, then given the
            new active hierarchy (``on_update``). ``None`` costs nothing.
    """
    # Both passes over one list of active nodes: the same as composing the two functions
    # (Theorem 3's test checks it) without building the intermediate hierarchy.
    h = x.hierarchy
    plan = _plan(h)
    q = list(x.active)
    _sensing_pass(h, plan, q, h.sensing_order, observer)
    _action_pass(h, plan, q, h.action_order, observer)
    y = ActiveHierarchy._of(h, tuple(q))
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
