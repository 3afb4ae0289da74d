"""``cogbaxter tr check PROGRAM`` and ``cogbaxter tr run PROGRAM --world symbolic``.

``check`` loads a TR program and prints every load-time error with its file:line:column,
or ``ok`` and a summary of what it declares. ``run`` starts the given tasks against the
symbolic blocks world and prints each task's rule-firing timeline.
"""

from __future__ import annotations

import argparse
import random
import re
from collections.abc import Sequence

from cogbaxter.errors import CogbaxterError, read_source
from cogbaxter.scenarios.symbolic_run import LoopTask, TimelineEntry, run_towers
from cogbaxter.scenarios.towers_symbolic import scattered_layout
from cogbaxter.tr.naming import atom_to_name
from cogbaxter.tr.program import ProgramError, check_text, load_file
from cogbaxter.world.symbolic import TABLES, Human, SymbolicWorld, WorldConfig


def add_parser(commands: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    """Adds the ``tr`` command and its subcommands to the main command line."""
    tr = commands.add_parser(
        "tr",
        help="check or run TR (TeleoR) programs",
        description="Check or run TR (TeleoR) programs.",
    )
    sub = tr.add_subparsers(dest="tr_command", metavar="SUBCOMMAND", required=True)
    check = sub.add_parser("check", help="report every load-time error of a program")
    check.add_argument("program", metavar="PROGRAM", help="a TeleoR program file")
    check.add_argument(
        "--skip-unsupported",
        action="store_true",
        help="skip constructs outside the supported subset (with a warning)",
    )
    run = sub.add_parser("run", help="run tasks of a program against a world")
    run.add_argument("program", metavar="PROGRAM", help="a TeleoR program file")
    run.add_argument(
        "--world",
        choices=["symbolic"],
        default="symbolic",
        help="the world to run against (only the symbolic blocks world)",
    )
    run.add_argument(
        "--task",
        action="append",
        required=True,
        metavar="CALL",
        help="a task's procedure call, e.g. 'makeTower([a, b, c])' (repeatable)",
    )
    run.add_argument(
        "--layout",
        metavar="TABLE:PILES;...",
        help="initial piles, bottom block first, piles separated by '/', e.g. "
        "'left_table:AB/C;shared_table:D' (default: the blocks named in "
        "the tasks, scattered at random)",
    )
    run.add_argument("--seed", type=int, default=0, help="layout and human seed")
    run.add_argument("--rate", type=float, default=0.0, help="human interventions per second")
    run.add_argument("--interfere-until", type=float, default=30.0, metavar="SECONDS")
    run.add_argument("--dt", type=float, default=0.25, help="cycle period, seconds")
    run.add_argument("--until", type=float, default=300.0, help="stop after (s)")
    run.add_argument("--skip-unsupported", action="store_true")


def main(args: argparse.Namespace) -> int:
    """Runs ``tr check`` or ``tr run``; returns the exit status."""
    if args.tr_command == "check":
        return _check(args.program, args.skip_unsupported)
    return _run(args)


def _check(path: str, skip_unsupported: bool) -> int:
    text = read_source(path)
    errors, warnings, _, _ = check_text(text, path, skip_unsupported)
    for warning in warnings:
        print(warning)
    if errors:
        print(ProgramError(errors))
        return 1
    program = load_file(path, skip_unsupported)
    print(f"{path}: ok")
    print(program.summary())
    return 0


def parse_layout(text: str) -> dict[str, list[list[str]]]:
    """``left_table:AB/C;shared_table:D`` -> piles per table, bottom block first.

    Raises:
        ValueError: for an unknown table or a malformed pile.
    """
    layout: dict[str, list[list[str]]] = {}
    for part in filter(None, (p.strip() for p in text.split(";"))):
        table, _, piles = part.partition(":")
        if table not in TABLES:
            raise ValueError(f"unknown table {table!r} in the layout")
        for pile in piles.split("/"):
            if not re.fullmatch(r"[A-Z]+", pile):
                raise ValueError(f"pile {pile!r}: write capital block letters")
            layout.setdefault(table, []).append(list(pile))
    return layout


def _run(args: argparse.Namespace) -> int:
    program = load_file(args.program, args.skip_unsupported)
    tasks = [LoopTask(f"task{i}", call) for i, call in enumerate(args.task, start=1)]
    rng = random.Random(args.seed)
    if args.layout:
        layout = parse_layout(args.layout)
    else:
        blocks = sorted(
            {atom_to_name(a) for call in args.task for a in re.findall(r"\b[a-z]\b", call)}
        )
        layout = scattered_layout(blocks, rng)
    world = SymbolicWorld(layout, WorldConfig(), seed=args.seed)
    human = Human(rate=args.rate, until=args.interfere_until, seed=args.seed)
    try:
        run = run_towers(
            program, world, tasks, human=human, dt=args.dt, until=args.until, check_scheduling=True
        )
    except ValueError as exc:
        raise CogbaxterError(str(exc)) from exc
    _print_run(tasks, run.timeline, run.done, run.errors + run.violations)
    piles = [f"{table}: {'/'.join(table_piles)}" for table, table_piles in run.piles.items()]
    print(
        f"{run.cycles} cycles, {run.time:.2f} simulated s; final piles (bottom first): "
        + "; ".join(piles)
    )
    return 0 if len(run.done) == len(tasks) and not run.errors else 1


def _print_run(
    tasks: Sequence[LoopTask],
    timeline: Sequence[TimelineEntry],
    done: dict[str, float],
    problems: Sequence[str],
) -> None:
    for task in tasks:
        print(f"{task.name}: {task.call}")
        for entry in timeline:
            if entry.task == task.name:
                actions = ", ".join(entry.actions) or "()"
                print(f"  {entry.time:7.2f}  {' > '.join(entry.chain)}  [{actions}]")
        when = done.get(task.name)
        print(f"  goal reached at {when:.2f} s" if when is not None else "  goal not reached")
    for problem in problems:
        print(f"problem: {problem}")
