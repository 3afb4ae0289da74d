"""Argument types for the command line: each checks one kind of value when it is parsed.

A bad value makes argparse print one line naming the option and the problem, and exit with
status 2, before anything runs: ``--seconds nan``, an ``--out`` folder that cannot be
written, a ``--plot`` file whose extension names no image format.
"""

from __future__ import annotations

import argparse
import math
import os
from collections.abc import Callable, Sequence
from pathlib import Path

Error = argparse.ArgumentTypeError


def _number(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise Error(f"expected a number, got {text!r}") from None
    if not math.isfinite(value):
        raise Error(f"expected a finite number, got {text!r}")
    return value


def bounded_float(low: float, high: float) -> Callable[[str], float]:
    """A number in [low, high] (a physical quantity with a sensible range)."""

    def parse(text: str) -> float:
        value = _number(text)
        if not low <= value <= high:
            raise Error(f"expected a number from {low:g} to {high:g}, got {text!r}")
        return value

    parse.__name__ = "number"
    return parse


def probability(text: str) -> float:
    """A number in [0, 1)."""
    value = _number(text)
    if not 0 <= value < 1:
        raise Error(f"expected a number in [0, 1), got {text!r}")
    return value


def _integer(text: str) -> int:
    try:
        return int(text)
    except ValueError:
        raise Error(f"expected a whole number, got {text!r}") from None


def seed(text: str) -> int:
    """A random seed: a whole number from 0 to 2**63 - 1."""
    value = _integer(text)
    if not 0 <= value < 2**63:
        raise Error(f"expected a whole number from 0 to 2**63 - 1, got {text!r}")
    return value


def bounded_int(low: int, high: int) -> Callable[[str], int]:
    """A whole number in [low, high]."""

    def parse(text: str) -> int:
        value = _integer(text)
        if not low <= value <= high:
            raise Error(f"expected a whole number from {low} to {high}, got {text!r}")
        return value

    parse.__name__ = "whole number"
    return parse


def _writable_folder(path: Path) -> str | None:
    """Why files cannot be made in the folder ``path`` (created if missing), or None."""
    probe = path
    while not probe.exists():
        if probe.parent == probe:
            return f"{path}: no existing folder to create it in"
        probe = probe.parent
    where = f"{path}: " if probe != path else ""
    if not probe.is_dir():
        return f"{where}{probe} is not a folder"
    if not os.access(probe, os.W_OK | os.X_OK):
        return f"{where}{probe} is not writable"
    return None


def writable_folder(text: str) -> Path:
    """A folder that exists and is writable, or can be created."""
    if not text:
        raise Error("expected a folder, got ''")
    path = Path(text)
    problem = _writable_folder(path)
    if problem is not None:
        raise Error(problem)
    return path


def writable_file(extensions: Sequence[str]) -> Callable[[str], Path]:
    """A file to write, with one of ``extensions`` (``".png"``), in a writable folder.

    The folder may not exist yet (it is created when the file is written).
    """

    def parse(text: str) -> Path:
        path = Path(text)
        if not text or text.endswith(("/", os.sep)) or path.is_dir():
            raise Error(f"{text!r} is a folder, not a file")
        if path.suffix.lower() not in extensions:
            raise Error(
                f"{text!r}: the file name must end in {', '.join(extensions)} "
                "(it says which format to write)"
            )
        if path.exists() and not os.access(path, os.W_OK):
            raise Error(f"{text}: the file is not writable")
        problem = _writable_folder(path.parent)
        if problem is not None:
            raise Error(problem)
        return path

    parse.__name__ = "file name"
    return parse


def readable_file(text: str) -> Path:
    """A file that exists and can be read (not a folder)."""
    path = Path(text)
    if not text:
        raise Error("expected a file, got ''")
    if not path.exists():
        raise Error(f"{text}: no such file")
    if path.is_dir():
        raise Error(f"{text} is a folder, not a file")
    if not os.access(path, os.R_OK):
        raise Error(f"{text}: the file is not readable")
    return path
