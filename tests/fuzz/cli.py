"""Fuzz targets for the ``cogbaxter`` command line (see :mod:`target` for the contract).

An input is an argument vector, its strings joined by NUL bytes. :func:`generate` mutates one
of the valid vectors of :data:`SEEDS`: it replaces, inserts, deletes or repeats arguments,
using values a careless user types (``nan``, ``inf``, ``-1``, ``''``, ``1e-320``) and paths
that are wrong in every way (missing, a folder, a file where a folder should be, empty,
not text, no extension). The vector runs in-process through ``main(argv)``, in a fresh
temporary folder so that what the commands write stays there.

Expected: ``main`` returns, or exits through ``SystemExit``, with status 0, 1 or 2 (the
statuses the command line documents); any other exception, or any other status, is a
finding. Valid vectors that would run for minutes (a benchmark, hours of simulated time) are
not generated: a slow command is not a crash.
"""

from __future__ import annotations

import contextlib
import io
import os
import random
import tempfile
from importlib import resources
from pathlib import Path

from tests.fuzz.target import Target

from cogbaxter.cli import main
from cogbaxter.cli.bench import BENCHMARKS

PROGRAMS = resources.files("cogbaxter") / "data" / "programs"
NILSSON = str(PROGRAMS / "nilsson_tower.qlg")
TWO_ARMS = str(PROGRAMS / "two_arm_towers.qlg")

SEEDS: tuple[tuple[str, ...], ...] = (
    ("list",),
    ("--help",),
    ("bench",),
    ("run", "parking", "--steps", "20", "--no-plot"),
    ("run", "parking", "--steps", "10", "--start", "0.5", "--plot", "out/p.png", "--table"),
    ("run", "towers-symbolic", "--quiet", "--until", "5", "--seed", "2"),
    ("run", "towers-symbolic", "--tower", "left:AB", "--extra", "", "--rate", "0.5"),
    ("tr", "check", NILSSON),
    ("tr", "run", NILSSON, "--task", "makeTower([a, b])", "--until", "5"),
    (
        "tr",
        "run",
        TWO_ARMS,
        "--task",
        "makeTower(left, [a], left_table)",
        "--layout",
        "right_table:A",
    ),
    ("run", "world", "--seconds", "0.1", "--frames", "1", "--out", "out/w"),
)

OPTIONS = (
    "--steps", "--start", "--seed", "--camera-std", "--laser-std", "--plot", "--no-plot",
    "--table", "--tower", "--extra", "--rate", "--interfere-until", "--failure-rate", "--dt",
    "--until", "--program", "--quiet", "--task", "--layout", "--world", "--skip-unsupported",
    "--seconds", "--visit", "--frames", "--out", "--scenario", "--help", "--version",
)  # fmt: skip

VALUES = (
    "nan", "inf", "-inf", "-1", "0", "1", "0.1", "1e309", "1e-320", "abc", "", " ", "0x10",
    "2**70", "9" * 30, "left:AB", "middle:AB", "left:ab", "left_table:AB/C", "nowhere:A",
    "left_table:A;right_table:A", "makeTower(", "fly()", "makeTower([a, b])", "left:0.5,0.6,0",
    "left:nan,0,0", "symbolic", "paper", "no-such-scenario", "é", "\x00x", "-", "--",
)  # fmt: skip

PATHS = (
    "missing.qlg", "adir", "adir/", "file", "file/sub", "file/sub/x.png", "empty.qlg",
    "binary.qlg", "bad.toml", "out/chart", "out/chart.jpgx", "out/chart.svg", "/dev/null", "/",
    ".", "", NILSSON,
)  # fmt: skip


def _fixtures(folder: Path) -> None:
    (folder / "adir").mkdir()
    (folder / "file").write_text("not a folder\n")
    (folder / "empty.qlg").write_text("")
    (folder / "binary.qlg").write_bytes(b"\xff\xfe\x00\x01tel_percept")
    (folder / "bad.toml").write_text("name = \n[physics\n")


def _token(rng: random.Random) -> str:
    pool = rng.choice((OPTIONS, VALUES, PATHS))
    return rng.choice(pool)


def _slow(argv: list[str]) -> bool:
    """Whether ``argv`` would run a benchmark (minutes), which a fuzz input must not."""
    return (
        len(argv) > 1
        and argv[0] == "bench"
        and argv[1] in BENCHMARKS
        and not {"-h", "--help"} & set(argv[2:])
    )


def generate(rng: random.Random) -> bytes:
    """One mutated argument vector."""
    while True:
        argv = list(rng.choice(SEEDS))
        for _ in range(rng.randint(1, 3)):
            kind = rng.randrange(5)
            position = rng.randrange(len(argv) + 1)
            if kind == 0 and position < len(argv):
                argv[position] = _token(rng)
            elif kind == 1:
                argv[position:position] = [rng.choice(OPTIONS), _token(rng)]
            elif kind == 2 and position < len(argv) and len(argv) > 1:
                del argv[position]
            elif kind == 3 and position < len(argv):
                argv.insert(position, argv[position])
            else:
                argv.insert(position, _token(rng))
        if not _slow(argv):
            return "\x00".join(argv).encode("utf-8", "surrogateescape")


def run(data: bytes) -> None:
    """Runs ``cogbaxter`` with the vector in a fresh folder.

    Raises:
        AssertionError: if the command ends with a status other than 0, 1 or 2.
    """
    argv = data.decode("utf-8", "surrogateescape").split("\x00") if data else []
    start = os.getcwd()
    with tempfile.TemporaryDirectory() as folder:
        _fixtures(Path(folder))
        os.chdir(folder)
        try:
            with (
                contextlib.redirect_stdout(io.StringIO()),
                contextlib.redirect_stderr(io.StringIO()),
            ):
                try:
                    status: object = main(argv)
                except SystemExit as exc:
                    status = 0 if exc.code is None else exc.code
        finally:
            os.chdir(start)
    if status not in (0, 1, 2):
        raise AssertionError(f"cogbaxter {argv!r} ended with status {status!r}")


TARGETS = [
    Target(
        name="cli.main",
        generate=generate,
        run=run,
        expected=(),
        seeds=tuple("\x00".join(argv).encode() for argv in SEEDS),
        time_limit=60.0,
    )
]
