"""The README's Python examples run as written."""

import contextlib
import io
import re
from pathlib import Path

README = Path(__file__).resolve().parents[2] / "README.md"


def test_build_your_own_hierarchy_example_runs_and_holds_the_temperature():
    text = README.read_text(encoding="utf-8")
    section = text.split("### Build your own hierarchy", 1)[1]
    code = re.search(r"```python\n(.*?)```", section, re.DOTALL).group(1)
    assert len(code.strip().splitlines()) <= 16
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        exec(compile(code, "README.md", "exec"), {})
    assert abs(float(out.getvalue()) - 20.0) < 0.6
