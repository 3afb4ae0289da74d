"""The formalism's example (docs/examples/thermostat.py, shown in the README) runs as written."""

from pathlib import Path

THERMOSTAT = Path(__file__).resolve().parents[2] / "docs" / "examples" / "thermostat.py"


def test_build_your_own_hierarchy_example_runs_and_holds_the_temperature(run_example):
    # Short enough to read at a glance: 16 lines of code under the line naming the file.
    assert len(THERMOSTAT.read_text(encoding="utf-8").strip().splitlines()) <= 17
    example = run_example("thermostat.py")
    assert abs(float(example.output) - 20.0) < 0.6
