"""``cogbaxter run SCENARIO [options]``: runs one of :data:`~.scenarios.SCENARIOS`."""

from __future__ import annotations

import argparse
import sys

from cogbaxter.cli.listing import scenario_list
from cogbaxter.cli.output import USAGE
from cogbaxter.cli.scenarios import SCENARIOS


def add_parser(commands: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    """Adds ``run`` to the main command line."""
    command = commands.add_parser(
        "run",
        help="run a scenario",
        description="Run a scenario; the options after its name are the scenario's own.",
        epilog=scenario_list(),
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    command.add_argument("scenario", metavar="SCENARIO", help="one of: " + ", ".join(SCENARIOS))
    command.add_argument("args", nargs=argparse.REMAINDER, help="the scenario's options")
    command.set_defaults(handler=main)


def main(args: argparse.Namespace) -> int:
    """Runs the named scenario with its options; returns its exit status."""
    scenario = SCENARIOS.get(args.scenario)
    if scenario is None:
        print(
            f"cogbaxter run: unknown scenario '{args.scenario}'; known: {', '.join(SCENARIOS)}",
            file=sys.stderr,
        )
        return USAGE
    return scenario.load()(args.args)
