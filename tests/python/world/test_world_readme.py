"""The simulated world's examples (docs/examples/world.py, world_scenario.toml) run as written."""

from pathlib import Path

from cogbaxter.world.scenario_file import parse_scenario
from cogbaxter.world.simulation import BaxterWorld

SCENARIO = Path(__file__).resolve().parents[3] / "docs" / "examples" / "world_scenario.toml"


def test_the_worlds_example_runs(run_example):
    first, second = run_example("world.py").output.splitlines()
    assert first.startswith("0.0 (400, 640) ")  # exposed at 0, delivered 0.05 s later
    assert "'right_table': ['C', 'O']" in second


def test_the_example_scenario_file_is_a_valid_scenario():
    scenario = parse_scenario(SCENARIO.read_text(encoding="utf-8"), str(SCENARIO))
    assert scenario.goals == (("LAB", "right_table"),)
    assert BaxterWorld(scenario).truth.piles() == {"right_table": ["LAB"]}
