"""Definition 2: a malformed hierarchy is rejected with a message naming the nodes."""

import itertools

import pytest

from cogbaxter.hierarchy import (
    CognitiveHierarchy,
    CognitiveLanguage,
    CognitiveNode,
    Connection,
    FiniteSet,
    HierarchyError,
    LanguageError,
    Policy,
)

from .helpers import STOP, passive


def chain(*names):
    return [Connection(a, b) for a, b in itertools.pairwise(names)]


def test_a_valid_layered_hierarchy_gets_a_topological_order():
    nodes = [passive(n) for n in ("top", "left", "right", "world")]
    connections = [
        Connection("world", "left"),
        Connection("world", "right"),
        Connection("left", "top"),
        Connection("right", "top"),
    ]
    h = CognitiveHierarchy(nodes, "world", connections)
    order = [h.nodes[i].name for i in h.sensing_order]
    assert order[0] == "world" and order[-1] == "top"
    assert h.is_sensing_order(order)
    assert not h.is_sensing_order(order[::-1])


def test_a_cycle_is_rejected_and_named():
    nodes = [passive(n) for n in ("world", "a", "b", "c")]
    connections = [*chain("world", "a", "b", "c"), Connection("c", "a")]
    with pytest.raises(HierarchyError, match=r"cycle: a -> b -> c -> a"):
        CognitiveHierarchy(nodes, "world", connections)


def test_two_sources_are_rejected():
    nodes = [passive(n) for n in ("world", "camera", "top")]
    connections = [Connection("world", "top"), Connection("camera", "top")]
    with pytest.raises(
        HierarchyError,
        match=r"sources other than the external node 'world'.*"
        r"\['camera'\]",
    ):
        CognitiveHierarchy(nodes, "world", connections)


def test_a_missing_external_node_is_rejected():
    with pytest.raises(HierarchyError, match=r"external node N₀ 'world' is not one of the nodes"):
        CognitiveHierarchy([passive("a")], "world", [])


def test_a_dangling_connection_is_rejected():
    nodes = [passive("world"), passive("a")]
    with pytest.raises(HierarchyError, match=r"connection a -> ghost names the unknown node"):
        CognitiveHierarchy(nodes, "world", [Connection("world", "a"), Connection("a", "ghost")])


def test_the_external_node_senses_nothing():
    nodes = [passive("world"), passive("a")]
    with pytest.raises(HierarchyError, match=r"'world' senses no other node"):
        CognitiveHierarchy(nodes, "world", [Connection("world", "a"), Connection("a", "world")])


def test_self_loops_duplicates_and_repeated_names_are_rejected():
    with pytest.raises(HierarchyError, match="connects node 'a' to itself"):
        CognitiveHierarchy([passive("w"), passive("a")], "w", [Connection("a", "a")])
    with pytest.raises(HierarchyError, match="given twice"):
        CognitiveHierarchy([passive("w"), passive("a")], "w", [Connection("w", "a")] * 2)
    with pytest.raises(HierarchyError, match="two nodes are named 'a'"):
        CognitiveHierarchy([passive("w"), passive("a"), passive("a")], "w", [])


def test_initial_values_must_belong_to_the_language():
    language = CognitiveLanguage(belief_states=FiniteSet({"near", "far"}))
    with pytest.raises(LanguageError, match=r"initial belief 'nowhere' is not in S"):
        CognitiveNode(
            name="n",
            language=language,
            initial_belief="nowhere",
            initial_policy=STOP,
            observation_update=lambda o, s: s,
        )


def test_policy_selection_of_no_task_parameters_must_give_the_initial_policy():
    other = Policy("other", lambda s: frozenset())
    with pytest.raises(LanguageError, match=r"λ\(\{\}\) selects Policy\('other'\)"):
        CognitiveNode(
            name="n",
            initial_belief=0,
            initial_policy=STOP,
            policies=[other],
            select_policy=lambda t: other,
            observation_update=lambda o, s: s,
        )
