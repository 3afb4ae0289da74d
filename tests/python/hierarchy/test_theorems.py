"""Lemma 1, Lemma 2 and Theorem 3 as properties over random hierarchies.

For random DAG hierarchies with deterministic but order-sensitive node functions, every linear
extension of the sensing graph's partial order gives the same SensingUpdate (Lemma 1), every
linear extension of the action graph's gives the same ActionUpdate (Lemma 2), and therefore
Update is well defined (Theorem 3). A counter-example shows that the order does matter when it
violates the partial order, so the properties are not vacuous.
"""

from hypothesis import given, settings
from hypothesis import strategies as st

from cogbaxter.hierarchy import (
    ActiveHierarchy,
    CognitiveHierarchy,
    CognitiveNode,
    Connection,
    Policy,
    action_update,
    sensing_update,
    sensing_update_node,
    update,
)

MODULUS = 1_000_003


def make_node(k: int) -> CognitiveNode:
    policies = [
        Policy(f"p{k}.{m}", lambda s, m=m, k=k: frozenset({(s * (m + 1) + k) % 11, m}))
        for m in range(3)
    ]
    return CognitiveNode(
        name=f"n{k}",
        initial_belief=k + 1,
        initial_policy=policies[0],
        policies=policies,
        select_policy=lambda t, policies=policies: policies[sum(t) % 3],
        observation_update=lambda o, s, k=k: (s * 31 + sum(x * 7 for x in o) + k) % MODULUS,
        action_update=lambda a, s: (s * 5 + 3 * sum(a) + 1) % MODULUS,
    )


def make_connection(i: int, j: int) -> Connection:
    return Connection(
        f"n{i}",
        f"n{j}",
        lambda s, i=i, j=j: frozenset({(s * (i + 2) + j) % 101, (s + i * j) % 53}),
        lambda a, j=j: frozenset((x + j) % 5 for x in a),
    )


@st.composite
def hierarchies(draw):
    """A random DAG hierarchy whose unique source is n0, declared in a shuffled order."""
    count = draw(st.integers(2, 9))
    connections = []
    for k in range(1, count):
        lower = draw(st.sets(st.integers(0, k - 1), min_size=1, max_size=min(k, 3)))
        connections += [make_connection(i, k) for i in sorted(lower)]
    nodes = draw(st.permutations([make_node(k) for k in range(count)]))
    connections = draw(st.permutations(connections))
    return CognitiveHierarchy(nodes, "n0", connections)


def draw_linear_extension(data, h: CognitiveHierarchy) -> list[str]:
    """A random linear extension of the sensing graph's partial order."""
    pending = {n.name: len(h.lower[h.index[n.name]]) for n in h.nodes}
    order: list[str] = []
    while pending:
        ready = sorted(name for name, count in pending.items() if count == 0)
        name = data.draw(st.sampled_from(ready))
        del pending[name]
        order.append(name)
        for j, _ in h.upper[h.index[name]]:
            pending[h.nodes[j].name] -= 1
    return order


def advanced(h: CognitiveHierarchy, cycles: int) -> ActiveHierarchy:
    x = ActiveHierarchy.initial(h)
    for _ in range(cycles):
        x = update(x)
    return x


@settings(max_examples=150, deadline=None)
@given(hierarchies(), st.integers(0, 3), st.data())
def test_lemma1_every_linear_extension_gives_the_same_sensing_update(h, cycles, data):
    x = advanced(h, cycles)
    first, second = draw_linear_extension(data, h), draw_linear_extension(data, h)
    assert sensing_update(x, order=first) == sensing_update(x, order=second) == sensing_update(x)


@settings(max_examples=150, deadline=None)
@given(hierarchies(), st.integers(0, 3), st.data())
def test_lemma2_every_linear_extension_gives_the_same_action_update(h, cycles, data):
    x = sensing_update(advanced(h, cycles))
    first = draw_linear_extension(data, h)[::-1]
    second = draw_linear_extension(data, h)[::-1]
    assert action_update(x, order=first) == action_update(x, order=second) == action_update(x)


@settings(max_examples=100, deadline=None)
@given(hierarchies(), st.data())
def test_theorem3_update_is_well_defined(h, data):
    x = y = ActiveHierarchy.initial(h)
    for _ in range(3):
        x = update(x)
        order = draw_linear_extension(data, h)
        y = action_update(sensing_update(y, order=order), order=order[::-1])
        assert x == y


def test_violating_the_partial_order_changes_the_result():
    h = CognitiveHierarchy(
        [make_node(k) for k in range(3)],
        "n0",
        [make_connection(0, 1), make_connection(1, 2)],
    )
    x = advanced(h, 1)
    proper = sensing_update(x)
    improper = x
    for name in ("n0", "n2", "n1"):  # n2 before n1: n2 would sense n1's stale belief
        improper = sensing_update_node(improper, name)
    assert improper != proper
