"""Fixtures shared by every test suite: running the documentation's example files."""

from __future__ import annotations

import contextlib
import io
import runpy
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import pytest

ROOT = Path(__file__).resolve().parents[1]
EXAMPLES = ROOT / "docs" / "examples"


@dataclass(frozen=True)
class ExampleRun:
    """What an example file printed, and the names it defined."""

    output: str
    namespace: dict[str, Any]


@pytest.fixture
def run_example(monkeypatch: pytest.MonkeyPatch) -> Callable[[str], ExampleRun]:
    """Runs ``docs/examples/NAME`` as a script from the repository root, as a reader would."""

    def run(name: str) -> ExampleRun:
        monkeypatch.chdir(ROOT)
        out = io.StringIO()
        with contextlib.redirect_stdout(out):
            namespace = runpy.run_path(str(EXAMPLES / name), run_name="__main__")
        return ExampleRun(out.getvalue(), namespace)

    return run
