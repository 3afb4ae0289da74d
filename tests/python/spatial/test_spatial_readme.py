"""The README's Spatial example runs as written and picks the block up."""

import contextlib
import io
import re
from pathlib import Path

README = Path(__file__).resolve().parents[3] / "README.md"


def test_spatial_example_picks_up_the_block():
    text = README.read_text(encoding="utf-8")
    section = text.split("## The Bullet scene: `cogbaxter.spatial`", 1)[1]
    code = re.search(r"```python\n(.*?)```", section, re.DOTALL).group(1)
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        exec(compile(code, "README.md", "exec"), {})
    assert out.getvalue().split() == ["HOLDING", "A"]
