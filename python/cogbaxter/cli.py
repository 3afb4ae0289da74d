"""The ``cogbaxter`` command: ``cogbaxter run SCENARIO [options]``."""

from __future__ import annotations

import argparse
import ast
import os
import runpy
import sys
from pathlib import Path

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
    bench = commands.add_parser(
        "bench",
        help="run a benchmark from bench/ (source checkouts)",
        description="Run bench/NAME.py with the given options; without NAME, list them.",
    )
    bench.add_argument("name", nargs="?", metavar="NAME")
    bench.add_argument("args", nargs=argparse.REMAINDER, help="the benchmark's options")
    return parser


def _bench_dir() -> Path | None:
    # Benchmarks live beside the package in a source checkout (python/cogbaxter -> bench/).
    folder = Path(__file__).resolve().parents[2] / "bench"
    return folder if folder.is_dir() else None


def _summary(script: Path) -> str:
    doc = ast.get_docstring(ast.parse(script.read_text(encoding="utf-8"))) or ""
    return doc.strip().splitlines()[0] if doc.strip() else ""


def _bench(name: str | None, args: list[str]) -> int:
    folder = _bench_dir()
    if folder is None:
        print("cogbaxter: benchmarks come with the source checkout (bench/)", file=sys.stderr)
        return 2
    # A benchmark is a script; modules the scripts share have no __main__ block.
    scripts = {
        p.stem: p
        for p in sorted(folder.glob("*.py"))
        if '__name__ == "__main__"' in p.read_text(encoding="utf-8")
    }
    if name is None:
        width = max(map(len, scripts), default=0)
        print(
            "benchmarks:\n"
            + "\n".join(f"  {n:<{width}}  {_summary(p)}" for n, p in scripts.items())
        )
        return 0
    if name not in scripts:
        print(
            f"cogbaxter: unknown benchmark '{name}'; known: {', '.join(scripts)}", file=sys.stderr
        )
        return 2
    sys.argv = [str(scripts[name]), *args]
    runpy.run_path(str(scripts[name]), run_name="__main__")
    return 0


def main(argv: list[str] | None = None) -> int:
    """Runs the command line; returns the process exit status."""
    args = _parser().parse_args(argv)
    if args.command == "list":
        print(_scenario_list())
        return 0
    if args.command == "bench":
        return _bench(args.name, args.args)
    scenario = SCENARIOS.get(args.scenario) if args.command == "run" else None
    if args.command == "run" and scenario is None:
        print(
            f"cogbaxter: unknown scenario '{args.scenario}'; known: {', '.join(SCENARIOS)}",
            file=sys.stderr,
        )
        return 2
    try:
        return tr_command.main(args) if scenario is None else scenario.load()(args.args)
    except CogbaxterError as exc:
        print(f"cogbaxter: {exc}", file=sys.stderr)
        return 1
    except BrokenPipeError:
        # The reader went away (`cogbaxter run parking --table | head`): nothing is wrong.
        # Point stdout at /dev/null so that flushing it at exit does not fail a second time.
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 0


if __name__ == "__main__":
    sys.exit(main())
