"""The Spatial node between the world and the TR node, scheduled by the formalism's update.

No Controller nodes here (they are built elsewhere): the world's sensing towards the Spatial
node is report_maker.py's ControllerReports made from the truth, and the goals the Spatial
node sends down go no further, so the arms stay at home. What is checked is the wiring and
the meaning: the TR node's program sees the Spatial node's percepts (those it declares) and
its robotic action becomes the left arm's quantitative goal at the block's true place.
"""

from __future__ import annotations

import math
from pathlib import Path

from report_maker import ReportMaker

from cogbaxter.hierarchy import (
    ActiveHierarchy,
    CognitiveHierarchy,
    CognitiveNode,
    Connection,
    OfType,
    PolicyFamily,
    run,
)
from cogbaxter.nodes.records import Home, Pick
from cogbaxter.nodes.spatial import PERCEPTS, SPATIAL, declared_in, percepts, spatial_node
from cogbaxter.tr.node import TaskRequest, robotic_actions, tr_node
from cogbaxter.tr.program import load_file
from cogbaxter.world import BaxterWorld, CalibrationSettings, Stack, WorldScenario
from cogbaxter.world.cameras import CameraSettings

PROGRAM = Path(__file__).resolve().parents[3] / "python/cogbaxter/data/programs/two_arm_towers.qlg"


def world_node(world: BaxterWorld) -> CognitiveNode:
    """N0: the world, advanced one cycle per update (no actuator settings: no controllers)."""
    hold = PolicyFamily("hold", lambda settings, w: frozenset(), OfType(frozenset))

    def advance(actions: frozenset, w: BaxterWorld) -> BaxterWorld:
        w.advance()
        return w

    return CognitiveNode(
        name="world",
        initial_belief=world,
        initial_policy=hold(frozenset()),
        policies=hold,
        select_policy=lambda t: hold(frozenset()),
        observation_update=lambda o, w: w,
        action_update=advance,
    )


def test_tr_actions_become_goals_and_percepts_reach_the_program() -> None:
    world = BaxterWorld(
        WorldScenario(
            stacks=(Stack("left_table", "A", (0.32, 0.80)), Stack("left_table", "B", (0.32, 0.66))),
            calibration=CalibrationSettings(miss=(0.01, 0.02)),
            camera=CameraSettings(mode=(640, 400), rate=5.0, noise=0.0),
        )
    )
    maker = ReportMaker(world)
    program = load_file(PROGRAM)
    tower = TaskRequest("t1", "makeTower(left, [a, b], left_table)")
    declared = {(name, arity) for name, arity in PERCEPTS.items()} & {
        ("on", 2),
        ("on_table", 2),
        ("holding", 2),
    }
    hierarchy = CognitiveHierarchy(
        [world_node(world), spatial_node(), tr_node(program, initial=[tower])],
        "world",
        [
            Connection("world", SPATIAL, lambda w: maker.reports(), lambda a: frozenset()),
            Connection(
                SPATIAL, "tr", lambda b: declared_in(percepts(b), declared), robotic_actions
            ),
        ],
    )
    x = run(ActiveHierarchy.initial(hierarchy), 20)
    facts = x.belief(SPATIAL).facts
    assert {("on_table", "A", "left_table"), ("on_table", "B", "left_table")} <= facts
    goals = x.actions(SPATIAL)
    (pick,) = [g for g in goals if isinstance(g, Pick)]
    assert pick.arm == "left" and pick.block == "A"
    truth = world.truth.block_pose("A")[:3, 3]
    assert math.dist(pick.position, truth) < 0.04  # the left camera's bias: 1-2 cm
    assert Home("right") in goals
