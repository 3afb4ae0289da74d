"""The scenarios ``cogbaxter run NAME`` knows, each loaded only when it is run.

A scenario is a program with its own command-line options: its entry point takes the
arguments that follow its name and returns an exit status.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable
from dataclasses import dataclass

ScenarioMain = Callable[[list[str]], int]


@dataclass(frozen=True)
class Scenario:
    """A named, runnable scenario.

    Attributes:
        name: what ``cogbaxter run`` calls it.
        summary: one line for ``--help``.
        entry: ``"package.module:function"``; the function takes argv and returns a status.
    """

    name: str
    summary: str
    entry: str

    def load(self) -> ScenarioMain:
        """Imports the scenario's module and returns its entry point."""
        module_name, _, function = self.entry.partition(":")
        main: ScenarioMain = getattr(importlib.import_module(module_name), function)
        return main


SCENARIOS: dict[str, Scenario] = {
    s.name: s
    for s in (
        Scenario(
            "parking",
            "the paper's running example: a car parks 0.2-0.3 m from a wall (Section 3)",
            "cogbaxter.examples.parking.scenario:main",
        ),
        Scenario(
            "pick-place",
            "the arm Controllers pick and place blocks in the simulated world, servoing by camera",
            "cogbaxter.nodes.pick_place:main",
        ),
        Scenario(
            "towers-symbolic",
            "two arms build towers in the symbolic blocks world under a TR program",
            "cogbaxter.scenarios.towers_symbolic:main",
        ),
        Scenario(
            "world",
            "the simulated Baxter world of a scenario file, run open-loop; writes camera frames",
            "cogbaxter.scenarios.world_run:main",
        ),
    )
}
