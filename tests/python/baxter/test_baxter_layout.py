"""The workspace layout is a kinematic fact: proved with the IK solver over the table tops.

Each arm reaches, top-down and from its home configuration, every block position of its own
table and of the shared table, for every block of stacks up to REACH_STACK_HEIGHT 5 cm cubes,
at any yaw (a cube's yaw matters modulo 90 degrees); and the other arm's table at none of
them. A block position is a block centre half an edge or more inside the table's edges.
"""

import itertools
import math

import numpy as np
import pytest

from cogbaxter import kinematics
from cogbaxter.baxter import layout
from cogbaxter.kinematics import IkOptions, IkSolver, IkStatus

EDGE = layout.REACH_BLOCK_EDGE
HEIGHTS = [layout.TABLE_TOP_Z + EDGE / 2 + k * EDGE for k in range(layout.REACH_STACK_HEIGHT)]
# With yaw_symmetry=4 each of these covers four yaws: 16 yaws around the circle.
YAWS = [i * math.pi / 8 for i in range(4)]
# A budget of attempts, not of time: the verdicts do not depend on the machine's load, and
# a generous one, so that "unreachable" is never a lack of search in disguise.
OPTIONS = IkOptions(timeout=math.inf, max_attempts=400)
ARM_LINKS = (
    "lower_shoulder",
    "upper_elbow",
    "lower_elbow",
    "upper_forearm",
    "lower_forearm",
    "wrist",
)


def block_positions(table):
    return table.grid(spacing=EDGE, margin=EDGE / 2)


def other_arm_table(arm):
    return layout.TABLES[layout.OWN_TABLE["right" if arm == "left" else "left"]]


def test_tables_stand_apart_at_the_simulator_height():
    assert set(layout.TABLES) == {"left_table", "right_table", "shared_table"}
    for table in layout.TABLES.values():
        assert table.top_centre[2] == layout.TABLE_TOP_Z == -0.155
        assert table.height == pytest.approx(0.775)
        np.testing.assert_allclose(
            table.X_BaseBox[:3, 3], [*table.top_centre[:2], (-0.155 - 0.93) / 2]
        )
    for a, b in itertools.combinations(layout.TABLES.values(), 2):
        apart_x = abs(a.top_centre[0] - b.top_centre[0]) >= (a.size[0] + b.size[0]) / 2
        apart_y = abs(a.top_centre[1] - b.top_centre[1]) >= (a.size[1] + b.size[1]) / 2
        assert apart_x or apart_y, (a.name, b.name)
    # Clear of the pedestal's base (box x in [-0.5, 0.42], |y| <= 0.415 in the URDF).
    for table in layout.TABLES.values():
        x0 = table.top_centre[0] - table.size[0] / 2
        y0 = abs(table.top_centre[1]) - table.size[1] / 2
        assert x0 > 0.42 or y0 > 0.415, table.name


def test_grid_covers_the_inset_top_including_its_corners():
    points = block_positions(layout.SHARED_TABLE)
    assert all(layout.SHARED_TABLE.contains(x, y, margin=EDGE / 2 - 1e-12) for x, y in points)
    cx, cy, _ = layout.SHARED_TABLE.top_centre
    hx, hy = (s / 2 - EDGE / 2 for s in layout.SHARED_TABLE.size)
    for corner in [(cx + sx * hx, cy + sy * hy) for sx in (-1, 1) for sy in (-1, 1)]:
        assert np.min(np.linalg.norm(points - corner, axis=1)) < 1e-12
    assert np.max(np.diff(np.unique(points[:, 0]))) <= EDGE + 1e-12
    with pytest.raises(ValueError, match="leaves nothing"):
        layout.SHARED_TABLE.grid(0.05, 0.3)


@pytest.mark.parametrize("arm", kinematics.ARMS)
def test_home_is_a_top_down_pose_over_the_own_table_seen_by_the_camera(arm):
    home = layout.HOMES[arm]
    chain = kinematics.baxter_chain(arm)
    q = np.array(home.joints)
    assert np.all(q >= chain.lower) and np.all(q <= chain.upper)
    np.testing.assert_allclose(chain.fk(q), home.X_BaseGripper, atol=1e-8)
    table = layout.TABLES[home.table]
    assert home.table == layout.OWN_TABLE[arm]
    assert table.contains(*home.p_BaseGripper[:2])
    # The whole table top is inside the hand camera's field of view (77 x 53 degrees).
    X_BaseCamera = kinematics.baxter_chain(arm, tip="hand_camera").fk(q)
    cx, cy, cz = table.top_centre
    for sx, sy in itertools.product((-1, 1), repeat=2):
        corner = np.array([cx + sx * table.size[0] / 2, cy + sy * table.size[1] / 2, cz])
        p_CameraCorner = X_BaseCamera[:3, :3].T @ (corner - X_BaseCamera[:3, 3])
        assert p_CameraCorner[2] > 0
        assert abs(math.degrees(math.atan2(p_CameraCorner[0], p_CameraCorner[2]))) < 77 / 2
        assert abs(math.degrees(math.atan2(p_CameraCorner[1], p_CameraCorner[2]))) < 53 / 2


@pytest.mark.parametrize("arm", kinematics.ARMS)
def test_each_arm_reaches_its_own_and_the_shared_table_top_down(arm):
    chain = kinematics.baxter_chain(arm)
    solver = IkSolver(chain)
    seed = np.array(layout.HOMES[arm].joints)
    links = [chain.link_index(f"{arm}_{name}") for name in ARM_LINKS]
    failures, lowest = [], math.inf
    for table in layout.reachable_tables(arm):
        for (x, y), z, yaw in itertools.product(block_positions(table), HEIGHTS, YAWS):
            result = solver.solve_top_down([x, y, z], yaw, seed, yaw_symmetry=4, options=OPTIONS)
            if not result.ok:
                failures.append((table.name, x, y, z, yaw, result.message))
                continue
            lowest = min(lowest, chain.link_poses(result.q)[links, 2, 3].min())
    assert failures == []
    # And the arm reaches over the table, not into it: every joint from the shoulder to the
    # wrist stays well above the top (the arm's cylinders have a 0.06 m radius).
    assert lowest - layout.TABLE_TOP_Z > 0.2


@pytest.mark.slow
@pytest.mark.parametrize("arm", kinematics.ARMS)
def test_no_arm_reaches_the_other_arms_table(arm):
    chain = kinematics.baxter_chain(arm)
    solver = IkSolver(chain)
    seed = np.array(layout.HOMES[arm].joints)
    table = other_arm_table(arm)
    verdicts = {}
    for (x, y), z, yaw in itertools.product(block_positions(table), HEIGHTS, YAWS):
        result = solver.solve_top_down([x, y, z], yaw, seed, yaw_symmetry=4, options=OPTIONS)
        assert not result.ok, (table.name, x, y, z, yaw)
        verdicts[result.status] = verdicts.get(result.status, 0) + 1
    # Every point was settled by the search, not abandoned for lack of time.
    assert set(verdicts) <= {IkStatus.UNREACHABLE, IkStatus.JOINT_LIMITS}, verdicts


def test_reachable_tables_are_the_own_and_the_shared():
    assert [t.name for t in layout.reachable_tables("left")] == ["left_table", "shared_table"]
    assert [t.name for t in layout.reachable_tables("right")] == ["right_table", "shared_table"]
    with pytest.raises(ValueError, match="arm: expected one of"):
        layout.reachable_tables("both")
