"""The README's examples of the simulated world run as written."""

import contextlib
import io
import re
from pathlib import Path

from cogbaxter.world.scenario_file import parse_scenario
from cogbaxter.world.simulation import BaxterWorld

README = Path(__file__).resolve().parents[3] / "README.md"


def test_the_worlds_readme_example_runs():
    section = README.read_text(encoding="utf-8").split("## The simulated Baxter world", 1)[1]
    code = re.search(r"```python\n(.*?)```", section, re.DOTALL).group(1)
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        exec(compile(code, "README.md", "exec"), {})
    first, second = out.getvalue().splitlines()
    assert first.startswith("0.0 (400, 640) ")  # exposed at 0, delivered 0.05 s later
    assert "'right_table': ['C', 'O']" in second


def test_the_readmes_scenario_example_is_a_valid_scenario():
    section = README.read_text(encoding="utf-8").split("## The simulated Baxter world", 1)[1]
    text = re.search(r"```toml\n(.*?)```", section, re.DOTALL).group(1)
    scenario = parse_scenario(text, "README.md")
    assert scenario.goals == (("LAB", "right_table"),)
    assert BaxterWorld(scenario).truth.piles() == {"right_table": ["LAB"]}
