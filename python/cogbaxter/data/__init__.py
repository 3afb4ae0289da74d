"""The files shipped with cogbaxter: world scenarios, TR programs and Baxter's URDF.

They live in this package's folder (``worlds/*.toml``, ``programs/*.qlg``, ``baxter.urdf``)
and are found through :mod:`importlib.resources`, so the same calls work in a checkout, an
editable install and an installed wheel. Code never computes paths to them by hand.

Example::

    from cogbaxter import data, tr

    program = tr.load_file(data.program_path("two_arm_towers"))
    print(data.scenario_names())      # ('hostile', 'paper', ...)
"""

from __future__ import annotations

from importlib import resources
from pathlib import Path

from cogbaxter.errors import CogbaxterError


def _folder(name: str = "") -> Path:
    return Path(str(resources.files(__name__))) / name


def _shipped(folder: str, suffix: str) -> tuple[str, ...]:
    return tuple(sorted(p.stem for p in _folder(folder).glob(f"*{suffix}")))


def _find(folder: str, suffix: str, name: str, what: str) -> Path:
    path = _folder(folder) / f"{name}{suffix}"
    if not path.is_file():
        raise CogbaxterError(
            f"no shipped {what} {name!r}; the shipped ones are "
            f"{', '.join(_shipped(folder, suffix)) or 'none'}"
        )
    return path


def scenario_names() -> tuple[str, ...]:
    """Names of the shipped world scenario files (their stems), sorted."""
    return _shipped("worlds", ".toml")


def scenario_path(name: str) -> Path:
    """The file of the shipped world scenario ``name`` (``"paper"`` -> ``.../paper.toml``).

    Raises:
        CogbaxterError: if no shipped scenario has that name.
    """
    return _find("worlds", ".toml", name, "scenario")


def program_names() -> tuple[str, ...]:
    """Names of the shipped TR programs (their stems), sorted."""
    return _shipped("programs", ".qlg")


def program_path(name: str) -> Path:
    """The file of the shipped TR program ``name`` (``"two_arm_towers"``).

    Raises:
        CogbaxterError: if no shipped program has that name.
    """
    return _find("programs", ".qlg", name, "TR program")


def program_text(name: str) -> str:
    """The source text of the shipped TR program ``name``.

    Raises:
        CogbaxterError: if no shipped program has that name.
    """
    return program_path(name).read_text(encoding="utf-8")


def urdf_path() -> Path:
    """Baxter's URDF (``baxter.urdf``), the one model kinematics, the world and the C++ tests
    read.

    Raises:
        CogbaxterError: if the installation lacks the file.
    """
    path = _folder() / "baxter.urdf"
    if not path.is_file():
        raise CogbaxterError(
            f"{path} is missing from the installed package; reinstall it (scripts/setup in a "
            "checkout)"
        )
    return path


__all__ = [
    "program_names",
    "program_path",
    "program_text",
    "scenario_names",
    "scenario_path",
    "urdf_path",
]
