"""Charts with matplotlib, an optional dependency (``pip install cogbaxter[plots]``).

:func:`pyplot` imports matplotlib on first use, with the Agg backend so that charts are
written to files without a display; without matplotlib it raises a
:class:`PlotsUnavailableError` that says how to install it.
"""

from __future__ import annotations

import importlib
from pathlib import Path
from types import ModuleType
from typing import Any

from cogbaxter.errors import CogbaxterError

INSTALL = "pip install cogbaxter[plots]"


class PlotsUnavailableError(CogbaxterError):
    """matplotlib is not installed."""


def pyplot() -> ModuleType:
    """``matplotlib.pyplot`` on the Agg backend.

    Raises:
        PlotsUnavailableError: if matplotlib is not installed.
    """
    try:
        matplotlib = importlib.import_module("matplotlib")
    except ImportError as exc:
        raise PlotsUnavailableError(
            f"charts need matplotlib, which is not installed: {INSTALL}"
        ) from exc
    matplotlib.use("Agg")
    return importlib.import_module("matplotlib.pyplot")


def save(figure: Any, path: Path) -> Path:
    """Writes ``figure`` to ``path`` (its extension gives the format), creating the folder,
    and closes it; returns the path.

    Raises:
        OSError: if the file cannot be written.
    """
    path.parent.mkdir(parents=True, exist_ok=True)
    try:
        figure.savefig(path, dpi=100)
    finally:
        pyplot().close(figure)
    return path


FORMATS = (".png", ".pdf", ".svg")
"""The file extensions charts are written with."""
