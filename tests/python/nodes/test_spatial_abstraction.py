"""The abstraction's hysteresis: a relation starts within the tight bounds and holds until
the loose ones are passed, so a creeping or settling block does not flicker."""

from __future__ import annotations

import pytest

from cogbaxter.baxter.layout import TABLE_TOP_Z, TABLES
from cogbaxter.nodes.spatial import MindsEye, SpatialConfig
from cogbaxter.nodes.spatial.abstraction import facts_of, supports
from cogbaxter.nodes.spatial.belief import BlockPose

EDGE = 0.05


@pytest.fixture(scope="module")
def ws() -> MindsEye:
    return MindsEye(SpatialConfig())


def tower(dx: float, dz: float = 0.0) -> dict[str, BlockPose]:
    x, y, _ = TABLES["left_table"].top_centre
    z = TABLE_TOP_Z + EDGE / 2
    return {"B": BlockPose((x, y, z), 0.0), "A": BlockPose((x + dx, y, z + EDGE + dz), 0.0)}


def test_a_relation_starts_inside_the_tight_bounds_only(ws) -> None:
    assert supports(ws, tower(0.02), set(), {})["A"] == "B"
    assert "A" not in supports(ws, tower(0.03), set(), {})  # 3 cm off: not yet on B
    assert "A" not in supports(ws, tower(0.0, dz=0.015), set(), {})  # 1.5 cm above: airborne


def test_a_relation_holds_until_the_loose_bounds_are_passed(ws) -> None:
    previous = {"A": "B", "B": "left_table"}
    for dx in (0.0, 0.02, 0.03, 0.035, 0.04):  # creeping
        assert supports(ws, tower(dx), set(), previous)["A"] == "B"
    assert supports(ws, tower(0.0, dz=0.018), set(), previous)["A"] == "B"  # rocking
    assert "A" not in supports(ws, tower(0.045), set(), previous)  # it has slid off


def test_facts_name_letters_tables_and_obstacles(ws) -> None:
    support = {"A": "u1", "u1": "h2", "h2": "shared_table", "C": "floor"}
    facts = facts_of(support, {"left": "B"}, set(ws.tables))
    assert facts == {
        ("on_obstacle", "A", "u1"),
        ("obstacle", "u1", "shared_table"),
        ("obstacle", "h2", "shared_table"),
        ("on_table", "C", "floor"),
        ("holding", "left", "B"),
    }
