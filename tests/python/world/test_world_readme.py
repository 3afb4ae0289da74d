"""The README's example of the simulated world runs as written."""

import contextlib
import io
import re
from pathlib import Path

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
