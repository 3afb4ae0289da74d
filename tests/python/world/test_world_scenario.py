"""Scenario files: the shipped ones load and build worlds; every bad field fails with a clear
message at its file:line:column; ``cogbaxter run world`` runs one and writes frames."""

import math
from pathlib import Path

import cv2
import numpy as np
import pytest

from cogbaxter.cli import main
from cogbaxter.errors import CogbaxterError, SourceError
from cogbaxter.world.human import EventKind
from cogbaxter.world.scenario import Stack, StackError, WorldScenario, placed_stacks
from cogbaxter.world.scenario_file import builtin_scenarios, load_scenario, parse_scenario
from cogbaxter.world.simulation import BaxterWorld


def test_the_shipped_scenarios_load_and_build_worlds():
    names = builtin_scenarios()
    assert {"paper", "quiet", "hostile", "poor_lighting", "unknown_block"} <= set(names)
    for name in names:
        scenario = load_scenario(name)
        assert scenario.name == name and scenario.description
        world = BaxterWorld(scenario)
        assert sorted(world.truth.blocks()) == sorted(scenario.letters)
        world.step()
        assert world.time == pytest.approx(0.05)


def test_the_papers_configuration():
    scenario = load_scenario("paper")
    assert sorted(scenario.letters) == sorted("ABCLTO")
    tables = {stack.table for stack in scenario.stacks}
    assert tables == {"left_table", "right_table", "shared_table"}
    assert set(scenario.goals) == {("LAB", "right_table"), ("COT", "left_table")}
    # Every block starts away from the tower it belongs to.
    where = {c: s.table for s in scenario.stacks for c in s.blocks}
    for tower, table in scenario.goals:
        assert all(where[c] != table for c in tower)
    assert scenario.camera.mode == (640, 400) and scenario.camera.latency == 0.05
    assert scenario.calibration.miss == (0.01, 0.02)
    assert {e.kind for e in scenario.human.script} == {EventKind.TAKE, EventKind.PUT}
    assert scenario.human.rates[EventKind.HAND] > 0


def test_a_full_scenario_file_is_read_field_by_field(tmp_path):
    path = tmp_path / "mine.toml"
    path.write_text(
        """
seed = 7
[physics]
rate = 480.0
cycle_rate = 30.0
[blocks]
mass = 0.2
[layout.shared_table]
centre = [0.60, 0.0]
size = [0.30, 0.30]
[arms]
speed_ratio = 0.5
acceleration = [2, 2, 2, 2, 6, 6, 6]
joint_noise = 0.0
[calibration]
left = [0.01, 0, 0, 0, 0, 0, 0]
right = [0, 0, 0, 0, 0, 0, -0.01]
[camera]
mode = "320x200"
rate = 30.0
latency = 0.1
color = true
[[stacks]]
table = "shared_table"
blocks = "QR"
[[human.events]]
time = 2.5
kind = "hand"
arm = "left"
duration = 0.5
[human.rates]
dim = 0.1
""",
        encoding="utf-8",
    )
    s = load_scenario(path)
    assert s.name == "mine" and s.seed == 7 and s.source == str(path)
    assert (s.physics.rate, s.physics.cycle_rate) == (480.0, 30.0)
    assert s.blocks.mass == 0.2
    assert s.workspace.tables["shared_table"].top_centre[:2] == (0.60, 0.0)
    assert s.arms.speed_ratio == 0.5 and s.arms.joint_noise == 0.0
    assert s.arms.acceleration == (2.0, 2.0, 2.0, 2.0, 6.0, 6.0, 6.0)
    assert s.calibration.offsets["right"][6] == -0.01
    assert s.camera.mode == (320, 200) and s.camera.color
    (stack,) = s.stacks
    assert stack.blocks == "QR" and stack.position is None
    ((_, x, y, _),) = placed_stacks(s)
    assert s.workspace.tables["shared_table"].contains(x, y, margin=0.025)
    (event,) = s.human.script
    assert (event.kind, event.arm, event.duration) == (EventKind.HAND, "left", 0.5)
    assert s.human.rates == {EventKind.DIM: 0.1}
    world = BaxterWorld(s)
    assert world.substeps_per_cycle == 16
    np.testing.assert_allclose(world.truth.offsets("left"), [0.01, 0, 0, 0, 0, 0, 0])


BAD = [
    ("sed = 1\n", 1, 1, "unknown key 'sed'; expected one of", "did you mean 'seed'?"),
    ('[camera]\nmode = "800x600"\n', 2, 1, "camera.mode: '800x600' is not one of", ""),
    ("[camera]\nrate = 7.0\n", 2, 1, "camera.rate: 7 Hz must divide the physics rate", ""),
    ("[physics]\ncycle_rate = 7\n", 2, 1, "physics.cycle_rate: 7 Hz must divide", ""),
    ("[physics]\nrate = -240\n", 2, 1, "physics.rate: must be greater than 0", ""),
    (
        "[physics]\nrate = 120\ncycle_rate = 20\n",
        2,
        1,
        "physics.rate: must be at least 220 Hz for the grippers' spring mount",
        "",
    ),
    (
        '[[stacks]]\ntable = "left_table"\nblocks = "ab"\n',
        3,
        1,
        "stacks[0].blocks: blocks must be capital letters A-Z, got 'ab'",
        "",
    ),
    (
        '[[stacks]]\ntable = "left_table"\nblocks = "AB"\n[[stacks]]\ntable = "right_table"'
        '\nblocks = "CA"\n',
        6,
        1,
        "stacks[1].blocks: block A is in another stack already",
        "",
    ),
    (
        '[[stacks]]\ntable = "kitchen_table"\nblocks = "A"\n',
        2,
        1,
        "stacks[0].table: 'kitchen_table' is not one of",
        "",
    ),
    (
        '[[stacks]]\ntable = "left_table"\nblocks = "A"\nposition = [0.9, 0.0]\n',
        1,
        1,
        "stacks[0]: the stack at (0.9, 0) is not wholly on left_table",
        "",
    ),
    (
        '[[stacks]]\ntable = "left_table"\nblocks = "A"\nposition = [0.4, 0.7]\n'
        '[[stacks]]\ntable = "left_table"\nblocks = "B"\nposition = [0.42, 0.7]\n',
        5,
        1,
        "stacks[1]: the stack overlaps stacks[0]",
        "",
    ),
    (
        '[[stacks]]\ntable = "left_table"\nblocks = "ABCDEF"\n',
        3,
        1,
        "a stack may have at most 5 blocks",
        "",
    ),
    (
        '[[human.events]]\ntime = 1.0\nkind = "juggle"\n',
        3,
        1,
        "human.events[0].kind: 'juggle' is not one of",
        "",
    ),
    (
        '[[human.events]]\ntime = 1.0\nkind = "move"\narm = "left"\n',
        4,
        1,
        "human.events[0].arm: unknown key 'arm'",
        "",
    ),
    ('[[human.events]]\nkind = "move"\n', 1, 1, "missing required key 'time'", ""),
    (
        '[[human.events]]\ntime = 1.0\nkind = "put"\nonto = "B"\nposition = [0.4, 0.7]\n',
        5,
        1,
        "a position needs onto = a table",
        "",
    ),
    ("[human.rates]\ntake = -0.5\n", 2, 1, "human.rates.take: must be at least 0", ""),
    ("[human.rates]\ntakes = 0.5\n", 2, 1, "unknown key 'takes'", "did you mean 'take'?"),
    (
        '[[stacks]]\ntable = "left_table"\nblocks = "A"\n[[goals]]\ntable = "right_table"\n'
        'tower = "AB"\n',
        6,
        1,
        "goals[0].tower: block B is in no stack",
        "",
    ),
    (
        "[arms]\nleft = [0, 0, 0, 0, 0, 0, 9]\n",
        2,
        1,
        "arms.left: start joints outside the limits: left_w2 = 9",
        "",
    ),
    (
        "[calibration]\nmiss = [0.01, 0.02]\nleft = [0, 0, 0, 0, 0, 0, 0]\n",
        3,
        1,
        "give either miss or per-arm offsets",
        "",
    ),
    ("[calibration]\nmiss = [0.03, 0.01]\n", 2, 1, "0 <= least <= most", ""),
    (
        # Accepted before, then the world failed to draw offsets, with no position.
        "[calibration]\nmiss = [0.015, 0.0151]\n",
        2,
        1,
        "calibration.miss: left arm: no calibration error in 200 draws",
        "widen the range",
    ),
    (
        "[layout.left_table]\ncentre = [1.2, 0.7]\n",
        1,
        1,
        "layout.left_table: the left arm cannot wait over left_table",
        "",
    ),
    ("[layout.dining_table]\ncentre = [1.2, 0.0]\n", 1, 1, "unknown table 'dining_table'", ""),
    ('[camera]\nnoise = "lots"\n', 2, 1, "camera.noise: expected a number, got a string", ""),
    ("seed = 1\n[camera\nmode = 1\n", 2, 8, "", ""),
]


@pytest.mark.parametrize(("text", "line", "column", "message", "hint"), BAD)
def test_a_bad_scenario_fails_at_its_file_line_and_column(text, line, column, message, hint):
    with pytest.raises(SourceError) as raised:
        parse_scenario(text, "bad.toml")
    error = raised.value
    assert (error.position.source, error.position.line) == ("bad.toml", line), str(error)
    assert error.position.column == column, str(error)
    assert str(error).startswith(f"bad.toml:{line}:{column}: ")
    assert message in error.message, error.message
    assert hint in error.message
    assert "^" in str(error).splitlines()[-1]  # the caret under the line


def test_a_layout_override_moves_the_home_with_the_table():
    s = parse_scenario("[layout.left_table]\ncentre = [0.42, 0.70]\n", "moved.toml")
    home = s.workspace.homes["left"]
    assert home.p_BaseGripper[:2] == (0.42, 0.70)
    world = BaxterWorld(s)
    p = world.simulated_arm("left").X_BaseGripper()[:3, 3]
    np.testing.assert_allclose(p, home.p_BaseGripper, atol=1e-6)
    assert (
        s.workspace.homes["right"].joints == load_scenario("quiet").workspace.homes["right"].joints
    )


def test_an_unknown_scenario_name_is_a_clear_error():
    with pytest.raises(CogbaxterError, match="no scenario 'nowhere': not a file, nor one of"):
        load_scenario("nowhere")


def test_cogbaxter_run_world_writes_frames(tmp_path, capsys):
    out = tmp_path / "frames"
    status = main(
        [
            "run",
            "world",
            "--scenario",
            "quiet",
            "--seconds",
            "0.6",
            "--frames",
            "2",
            "--visit",
            "left:0.45,0.70,-0.05",
            "--out",
            str(out),
        ]
    )
    assert status == 0
    text = capsys.readouterr().out
    assert "quiet: 0.60 simulated s" in text and "left arm: the model puts" in text
    pngs = sorted(p.name for p in out.glob("*.png"))
    assert pngs == [
        "quiet_left_0001.png",
        "quiet_left_0012.png",
        "quiet_overview.png",
        "quiet_right_0001.png",
        "quiet_right_0012.png",
    ]
    image = cv2.imread(str(out / "quiet_left_0012.png"), cv2.IMREAD_UNCHANGED)
    assert image.shape == (400, 640)


def test_cogbaxter_run_world_reports_a_bad_file(tmp_path, capsys):
    bad = tmp_path / "bad.toml"
    bad.write_text("[camera]\nrate = 7.0\n", encoding="utf-8")
    assert main(["run", "world", "--scenario", str(bad)]) == 1
    err = capsys.readouterr().err
    assert f"{bad}:2:1: camera.rate: 7 Hz must divide" in err


def test_scenario_times_are_checked():
    s = parse_scenario("[human]\nuntil = 5.0\n[human.rates]\nhand = 1.0\n", "x.toml")
    assert s.human.until == 5.0
    assert parse_scenario("", "empty.toml").human.until == math.inf
    assert Path(load_scenario("paper").source).name == "paper.toml"


@pytest.mark.parametrize(
    ("stack", "message"),
    [
        (Stack("attic", "A"), "there is no table 'attic'"),
        (Stack("left_table", "AA"), "block 'A': not a capital letter, or not unique"),
        (Stack("left_table", "a"), "not a capital letter"),
        (Stack("left_table", "ABCDEF"), "a stack has 1 to 5 blocks"),
    ],
)
def test_a_scenario_built_in_code_is_checked_too(stack, message):
    with pytest.raises(StackError, match=message):
        BaxterWorld(WorldScenario(stacks=(stack,)))


NON_FINITE = [
    # Each passed every range check (nan compares false with both bounds); the world then
    # failed with no position, or ran with no camera frames and nan effort.
    ("[physics]\nrate = nan\n", 2, "physics.rate"),
    ("[camera]\nnoise = nan\n", 2, "camera.noise"),
    ("[camera]\nrate = inf\n", 2, "camera.rate"),
    ("[arms]\neffort_noise = nan\n", 2, "arms.effort_noise"),
    ("[arms]\nspeed_ratio = -nan\n", 2, "arms.speed_ratio"),
    ("[arms]\nacceleration = [3, 3, 3, nan, 8, 8, 8]\n", 2, "arms.acceleration"),
    ("[blocks]\nedge = nan\n", 2, "blocks.edge"),
    ("[human]\nuntil = inf\n", 2, "human.until"),
    ("[human.rates]\nput = nan\n", 2, "human.rates.put"),
    ('[[stacks]]\ntable = "left_table"\nblocks = "A"\nyaw = nan\n', 4, "stacks[0].yaw"),
    (
        '[[stacks]]\ntable = "left_table"\nblocks = "A"\nposition = [nan, 0.7]\n',
        4,
        "stacks[0].position",
    ),
    ("[calibration]\nmiss = [0.01, nan]\n", 2, "calibration.miss"),
    ("[calibration]\nleft = [0, 0, 0, inf, 0, 0, 0]\n", 2, "calibration.left"),
    ("[arms]\nleft = [0, 0, 0, nan, 0, 0, 0]\n", 2, "arms.left"),
    ("[layout.shared_table]\ntop = nan\n", 2, "layout.shared_table.top"),
    ('[[human.events]]\ntime = nan\nkind = "take"\n', 2, "human.events[0].time"),
    ("[blocks]\ncolor = [nan, 0, 0]\n", 2, "blocks.color"),
]


@pytest.mark.parametrize(("text", "line", "key"), NON_FINITE)
def test_nan_and_infinity_are_refused_at_their_key(text, line, key):
    with pytest.raises(SourceError) as raised:
        parse_scenario(text, "odd.toml")
    error = raised.value
    assert str(error).startswith(f"odd.toml:{line}:1: {key}: "), str(error)
    assert "finite" in error.message, error.message


def test_an_acceleration_out_of_range_is_refused_at_its_key():
    with pytest.raises(SourceError) as raised:
        parse_scenario("[arms]\nacceleration = [3, 3, 3, 0, 8, 8, 8]\n", "odd.toml")
    assert str(raised.value).startswith("odd.toml:2:1: arms.acceleration: "), str(raised.value)
    assert "0.1 to 100" in raised.value.message


def test_a_long_value_is_read_and_keys_after_it_keep_their_positions():
    # Scanning a value was quadratic in its length: 40 kB took 27 s. A megabyte-long string
    # (a hundred minutes at that rate) and a long array of strings now read in linear time.
    long = "a" * 1_000_000
    text = f'description = "{long}"\ntags = ["{long}"]\n[camera]\nmode = 7\n'
    with pytest.raises(SourceError) as raised:
        parse_scenario(text, "long.toml")
    assert str(raised.value).startswith("long.toml:4:1: camera.mode: expected a string")
    assert parse_scenario(f'description = "{long}"\n', "long.toml").description == long


def test_a_camera_rate_too_small_to_divide_the_physics_rate_is_refused_at_its_key():
    # Found by the fuzz campaign: 240 / 1e-308 overflowed and escaped as an OverflowError.
    with pytest.raises(SourceError) as raised:
        parse_scenario("[camera]\nrate = 1e-308\n", "odd.toml")
    assert str(raised.value).startswith("odd.toml:2:1: camera.rate: "), str(raised.value)


def test_a_human_event_in_the_far_future_lets_the_world_step():
    # Found by the fuzz campaign: an event at 1e308 s overflowed the substep count it is due at.
    text = '[[human.events]]\ntime = 1e308\nkind = "add"\nblock = "Q"\nonto = "left_table"\n'
    world = BaxterWorld(parse_scenario(text, "far.toml"))
    for _ in range(3):
        world.advance()
    assert world.time > 0.1
    assert "Q" not in "".join("".join(p) for p in world.truth.piles().values())
