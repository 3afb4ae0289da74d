"""The README's TR example runs as written and prints what its comments say."""

import contextlib
import io
import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[3]


def test_the_tr_language_example_runs_and_prints_what_it_says(monkeypatch):
    section = (ROOT / "README.md").read_text(encoding="utf-8").split("## The TR language", 1)[1]
    code = re.search(r"```python\n(.*?)```", section, re.DOTALL).group(1)
    expected = [
        line.split("# ", 1)[1].strip()
        for line in code.splitlines()
        if line.startswith("print(") and "# " in line
    ]
    monkeypatch.chdir(ROOT)
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        exec(compile(code, "README.md", "exec"), {})
    printed = out.getvalue().splitlines()
    assert len(printed) == len(expected) == 2
    assert printed[0] == expected[0]
    prefix = expected[1].replace("...", "").split(")")[0]
    assert printed[1].startswith(prefix) and printed[1].endswith(expected[1].split(") ")[-1])
