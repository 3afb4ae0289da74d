"""The ``cogbaxter`` command: ``cogbaxter run SCENARIO [options]``."""

from __future__ import annotations

import argparse
import sys

from cogbaxter import __version__
from cogbaxter.errors import CogbaxterError
from cogbaxter.scenarios import SCENARIOS, tr_command


def _scenario_list() -> str:
    if not SCENARIOS:
        return "scenarios: none installed"
    width = max(len(name) for name in SCENARIOS)
    rows = (f"  {s.name:<{width}}  {s.summary}" for s in SCENARIOS.values())
    return "scenarios:\n" + "\n".join(rows)


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="cogbaxter",
        description="Cognitive hierarchies of symbolic and sub-symbolic nodes (IJCAI 2016).",
        epilog=_scenario_list() + "\n\n'cogbaxter run SCENARIO --help' lists its options.",
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument("--version", action="version", version=f"cogbaxter {__version__}")
    commands = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)
    run = commands.add_parser(
        "run",
        help="run a scenario",
        description="Run a scenario; the options after its name are the scenario's own.",
        epilog=_scenario_list(),
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    run.add_argument("scenario", metavar="SCENARIO", help="one of: " + ", ".join(SCENARIOS))
    run.add_argument("args", nargs=argparse.REMAINDER, help="the scenario's options")
    commands.add_parser("list", help="list the scenarios")
    tr_command.add_parser(commands)
    return parser


def main(argv: list[str] | None = None) -> int:
    """Runs the command line; returns the process exit status."""
    args = _parser().parse_args(argv)
    if args.command == "list":
        print(_scenario_list())
        return 0
    if args.command == "tr":
        try:
            return tr_command.main(args)
        except CogbaxterError as exc:
            print(f"cogbaxter: {exc}", file=sys.stderr)
            return 1
    scenario = SCENARIOS.get(args.scenario)
    if scenario is None:
        print(
            f"cogbaxter: unknown scenario '{args.scenario}'; known: {', '.join(SCENARIOS)}",
            file=sys.stderr,
        )
        return 2
    try:
        return scenario.load()(args.args)
    except CogbaxterError as exc:
        print(f"cogbaxter: {exc}", file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main())
