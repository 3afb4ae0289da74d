"""The contract between fuzz targets and the runners that drive them.

A fuzz target exercises one public entry point with one generated input. Each area of the
project keeps its targets in a module of this folder (``kinematics.py``, ``vision.py``,
``tr.py``, ``scenario.py``, ...) that defines ``TARGETS``, a list of :class:`Target`. Two
runners use them: the bounded smoke test of the pytest suite (a few seconds per target) and the
long campaign (``scripts/fuzz``). Both run inputs in a child process, so that a crash (a signal),
a hang (over ``time_limit``) or a memory blow-up (over ``memory_limit``) is caught and reported
with the input that caused it, instead of taking the runner down.

A target passes on an input when ``run`` returns normally, or raises one of ``expected``: the
exception types its entry point documents for bad input. Anything else is a finding. ``run``
may also check what the entry point returned and raise ``AssertionError`` (a finding) when a
documented guarantee does not hold.

Target modules import this contract as ``from tests.fuzz.target import Target``; the runners
make that import work however they are started (``runner.py`` explains).
"""

from __future__ import annotations

import random
from collections.abc import Callable
from dataclasses import dataclass, field


@dataclass(frozen=True)
class Target:
    """One fuzzed entry point.

    Attributes:
        name: unique across all areas, ``<area>.<entry point>`` (``"kinematics.from_urdf"``).
        generate: one input from a seeded generator (usually a mutation of one of ``seeds``);
            inputs are bytes so that they can be saved, replayed and minimised.
        run: feeds one input to the entry point.
        expected: the documented exception types on bad input.
        seeds: valid inputs to mutate from (the corpus the campaign starts with).
        time_limit: seconds one input may take before it counts as a hang.
        memory_limit: bytes of address space the child may use before it counts as a blow-up.
        smoke_inputs: how many generated inputs (after the seeds) the smoke test runs, from a
            fixed seed so that it is deterministic; about two seconds' worth.
    """

    name: str
    generate: Callable[[random.Random], bytes]
    run: Callable[[bytes], None]
    expected: tuple[type[BaseException], ...]
    seeds: tuple[bytes, ...] = field(default=(), repr=False)
    time_limit: float = 5.0
    memory_limit: int = 4 << 30
    smoke_inputs: int = 40
