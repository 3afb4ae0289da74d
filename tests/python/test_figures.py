"""scripts/figures.py draws the README's two pictures (where matplotlib is installed)."""

import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


def test_figures_script_draws_both_pictures(tmp_path):
    pytest.importorskip("matplotlib")
    subprocess.run(
        [sys.executable, str(ROOT / "scripts" / "figures.py"), "--out", str(tmp_path)],
        check=True,
        capture_output=True,
    )
    for name in ("hierarchy.png", "layout.png"):
        data = (tmp_path / name).read_bytes()
        assert data.startswith(b"\x89PNG") and len(data) > 20_000, name
