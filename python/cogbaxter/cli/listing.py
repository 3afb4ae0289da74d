"""``cogbaxter list``: the scenarios ``cogbaxter run`` knows."""

from __future__ import annotations

import argparse

from cogbaxter.cli.scenarios import SCENARIOS


def scenario_list() -> str:
    """The scenarios, one per line with its summary."""
    width = max(len(name) for name in SCENARIOS)
    rows = (f"  {s.name:<{width}}  {s.summary}" for s in SCENARIOS.values())
    return "scenarios:\n" + "\n".join(rows)


def add_parser(commands: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    """Adds ``list`` to the main command line."""
    command = commands.add_parser("list", help="list the scenarios")
    command.set_defaults(handler=main)


def main(args: argparse.Namespace) -> int:
    """Prints the scenarios."""
    print(scenario_list())
    return 0
