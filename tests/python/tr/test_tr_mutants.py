"""The outcome contract on mutated programs, in-process and bounded (the fuzz targets' check).

Every mutant of a shipped or reference program either fails to load with a ProgramError whose
every position lies inside the text, or loads and then runs (tasks from its procedures,
random percepts, several reactions) with failures only as TaskErrors, each within a time
bound. The mutations and the run are those of the ``tr.load`` fuzz target.
"""

from __future__ import annotations

import importlib.util
import random
import signal
import sys
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from types import FrameType, ModuleType

import pytest

from cogbaxter import tr
from cogbaxter.errors import SourceError, SourcePosition

_FUZZ = Path(__file__).resolve().parents[2] / "fuzz"
SECONDS_PER_MUTANT = 5.0
MUTANTS = 50


def _targets() -> ModuleType:
    sys.path.insert(0, str(_FUZZ))  # the targets import their contract as ``target``
    try:
        spec = importlib.util.spec_from_file_location("fuzz_tr_targets", _FUZZ / "tr.py")
        assert spec is not None and spec.loader is not None
        module = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(module)
    finally:
        sys.path.remove(str(_FUZZ))
    return module


targets = _targets()


class _TooSlowError(Exception):
    pass


@contextmanager
def _time_bound(seconds: float) -> Iterator[None]:
    def expire(signum: int, frame: FrameType | None) -> None:
        raise _TooSlowError

    previous = signal.signal(signal.SIGALRM, expire)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)


def test_the_targets_cover_programs_and_queries() -> None:
    names = [target.name for target in targets.TARGETS]
    assert names == ["tr.load", "tr.query"]
    assert len(targets.PROGRAMS) >= 8
    for seed in targets.PROGRAMS:
        targets.run_program(seed)  # every seed program loads and runs


@pytest.mark.parametrize("seed", range(MUTANTS))
def test_a_mutant_fails_with_a_located_error_or_runs(seed: int) -> None:
    rng = random.Random(seed)
    data = targets.mutate(rng, rng.choice(targets.PROGRAMS))
    text = data.decode("utf-8", errors="replace")
    try:
        with _time_bound(SECONDS_PER_MUTANT):
            program = tr.load(text, "<mutant>")
    except tr.ProgramError as error:
        targets.check_positions(error, text)
        return
    except _TooSlowError:
        pytest.fail(f"loading took over {SECONDS_PER_MUTANT} s:\n{text}")
    try:
        with _time_bound(SECONDS_PER_MUTANT):
            targets.exercise(program, random.Random(seed))
    except _TooSlowError:
        pytest.fail(f"running took over {SECONDS_PER_MUTANT} s:\n{text}")


def test_a_position_outside_the_text_is_caught() -> None:
    text = "rel r(int)\nr(a)\n"
    error = tr.ProgramError([SourceError.at("bad", "<t>", text, len(text))])
    targets.check_positions(error, text)
    error.errors[0].position = SourcePosition("<t>", 3, 2)
    with pytest.raises(AssertionError, match="outside the text"):
        targets.check_positions(error, text)
