"""Fuzz targets of the scenario files: mutated shipped scenarios through the file reader.

Every input is one scenario file's bytes, a few mutations away from a shipped scenario. The
contract (checked by ``run``, so that a breach is a finding): the reader either refuses the
file with a :class:`~cogbaxter.errors.SourceError` whose position is inside the file (or a
:class:`~cogbaxter.errors.CogbaxterError` naming the file for bytes that are not UTF-8 text),
or returns a scenario that builds a world which steps a few cycles.
"""

from __future__ import annotations

import random
import re
import tempfile
from pathlib import Path

from tests.fuzz.target import Target

from cogbaxter import data
from cogbaxter.errors import CogbaxterError, SourceError
from cogbaxter.world import BaxterWorld, load_scenario

SEEDS = tuple(data.scenario_path(name).read_bytes() for name in data.scenario_names())

CYCLES = 3
"""Cycles a scenario that loads must step through."""

_NUMBER = re.compile(rb"(?<![A-Za-z_\"])-?\d+(?:\.\d+)?(?:[eE][-+]?\d+)?")
_STRING = re.compile(rb'"[^"\n]*"')
_KEY = re.compile(rb"^\s*([A-Za-z_]+)\s*=", re.MULTILINE)
_HOSTILE_NUMBERS = (
    b"nan",
    b"inf",
    b"-inf",
    b"+nan",
    b"-0.0",
    b"0",
    b"-1",
    b"1e308",
    b"1e-308",
    b"9223372036854775807",
    b"99999999999999999999999",
    b"0.5",
    b"3",
)
_WORDS = (
    b"left_table",
    b"right_table",
    b"shared_table",
    b"left",
    b"right",
    b"A",
    b"take",
    b"put",
    b"hand",
    b"dim",
    b"add",
    b"640x400",
    b"",
    b"ZZ",
)


def _replace_one(rng: random.Random, text: bytes, pattern: re.Pattern[bytes], new: bytes) -> bytes:
    found = list(pattern.finditer(text))
    if not found:
        return text
    match = rng.choice(found)
    return text[: match.start()] + new + text[match.end() :]


_HEADERS = (
    b"[physics]",
    b"[[stacks]]",
    b"[human.rates]",
    b"[camera]",
    b"[[human.events]]",
    b"[layout.left_table]",
    b"[nowhere]",
)
_KEYS = (b"rate =", b"seed =", b"colour =", b"x =")


def _hostile_number(rng: random.Random, text: bytes) -> bytes:
    return _replace_one(rng, text, _NUMBER, rng.choice(_HOSTILE_NUMBERS))


def _other_string(rng: random.Random, text: bytes) -> bytes:
    # Sometimes a long one: reading must stay linear in its length.
    long = rng.random() < 0.2
    value = b"A" * rng.choice((1, 100, 40_000)) if long else rng.choice(_WORDS)
    return _replace_one(rng, text, _STRING, b'"' + value + b'"')


def _misspelt_key(rng: random.Random, text: bytes) -> bytes:
    return _replace_one(rng, text, _KEY, rng.choice(_KEYS))


def _random_bytes(rng: random.Random, text: bytes) -> bytes:
    # Not UTF-8, brackets, quotes, control characters.
    at = rng.randrange(len(text) + 1)
    return text[:at] + bytes(rng.randrange(256) for _ in range(rng.randint(1, 8))) + text[at:]


def _truncated(rng: random.Random, text: bytes) -> bytes:
    return text[: rng.randrange(len(text) + 1)]


def _lines_changed(rng: random.Random, text: bytes) -> bytes:
    lines = text.split(b"\n")
    k, j = rng.randrange(len(lines)), rng.randrange(len(lines))
    change = rng.randrange(4)
    if change == 0:  # a line goes
        del lines[k]
    elif change == 1:  # a line is repeated
        lines.insert(k, lines[k])
    elif change == 2:  # two lines swap
        lines[k], lines[j] = lines[j], lines[k]
    else:  # a section header appears
        lines.insert(k, rng.choice(_HEADERS))
    return b"\n".join(lines)


MUTATIONS = (
    _hostile_number,
    _other_string,
    _misspelt_key,
    _random_bytes,
    _truncated,
    _lines_changed,
    _lines_changed,
)


def generate(rng: random.Random) -> bytes:
    """A shipped scenario with one to four mutations."""
    text = rng.choice(SEEDS)
    for _ in range(rng.randint(1, 4)):
        text = rng.choice(MUTATIONS)(rng, text)
    return text


def _check_position(error: SourceError, path: Path, text: bytes) -> None:
    position = error.position
    lines = text.decode("utf-8").splitlines() or [""]
    if position.source != str(path):
        raise AssertionError(f"the error names {position.source!r}, not the file {path}") from error
    if not 1 <= position.line <= len(lines) + 1 or position.column < 1:
        raise AssertionError(f"position {position} is outside the file") from error
    if not str(error).startswith(f"{path}:{position.line}:{position.column}: "):
        raise AssertionError(f"the message does not start with file:line:column: {error}")


def run(text: bytes) -> None:
    """Loads ``text`` as a scenario file; a scenario that loads builds a world and steps it.

    Raises:
        SourceError: for a bad file, positioned inside it (checked).
        CogbaxterError: for bytes that are not UTF-8 text (checked to name the file).
        AssertionError: for a breach of the contract (a finding).
    """
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "fuzzed.toml"
        path.write_bytes(text)
        try:
            scenario = load_scenario(path)
        except SourceError as error:
            _check_position(error, path, text)
            raise
        except CogbaxterError as error:
            if str(path) not in str(error) or "UTF-8" not in str(error):
                raise AssertionError(f"an error without a position: {error}") from error
            raise
    world = BaxterWorld(scenario)
    world.advance(CYCLES)


TARGETS = [
    Target(
        name="scenario.load",
        generate=generate,
        run=run,
        expected=(SourceError, CogbaxterError),
        seeds=SEEDS,
        time_limit=30.0,
    ),
]
