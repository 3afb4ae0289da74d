"""``cogbaxter run pick-place``: the arm Controllers pick and place blocks of a world scenario.

The moves are made by :func:`cogbaxter.nodes.pick_place.do_move`; this parses the moves,
prints what each controller reported and how each goal ended, then where the blocks really are
(the world's ground truth, for the reader).
"""

from __future__ import annotations

import argparse
from collections.abc import Sequence
from dataclasses import replace

from cogbaxter.baxter.names import ARMS
from cogbaxter.nodes.pick_place import Move, do_move
from cogbaxter.world import BaxterWorld, builtin_scenarios, load_scenario


def parse_move(text: str) -> Move:
    """``left:A:L`` or ``right:C:0.40,-0.70``.

    Raises:
        argparse.ArgumentTypeError: for anything else.
    """
    parts = text.split(":")
    if len(parts) != 3 or parts[0] not in ARMS:
        raise argparse.ArgumentTypeError(f"expected ARM:BLOCK:TARGET, got {text!r}")
    arm, block, target = parts
    if "," in target:
        try:
            x, y = (float(v) for v in target.split(","))
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected X,Y for the spot, got {target!r}") from None
        return Move(arm, block, (x, y))
    return Move(arm, block, target)


def parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="cogbaxter run pick-place",
        description="The arm Controllers pick and place blocks in the simulated world.",
        epilog="shipped scenarios: " + ", ".join(builtin_scenarios()),
    )
    parser.add_argument("--scenario", default="paper", metavar="NAME|FILE")
    parser.add_argument(
        "--move",
        action="append",
        type=parse_move,
        default=[],
        metavar="ARM:BLOCK:TARGET",
        help="pick BLOCK with ARM, put it on TARGET (a block's letter or X,Y); repeatable "
        "(default: left:A:L right:C:O)",
    )
    parser.add_argument("--no-servo", action="store_true", help="pick by dead reckoning")
    parser.add_argument("--human", action="store_true", help="keep the scenario's human")
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Runs the command; returns the exit status (1 if a goal failed)."""
    args = parser().parse_args(argv)
    scenario = load_scenario(args.scenario)
    if not args.human:
        scenario = replace(scenario, human=replace(scenario.human, script=(), rates={}))
    world = BaxterWorld(scenario)
    moves = args.move or [Move("left", "A", "L"), Move("right", "C", "O")]
    failed = False
    for move in moves:
        for line in do_move(world, move, servo=not args.no_servo):
            failed |= "failed" in line or "skipped" in line
            print(line)
    print(f"after {world.time:.1f} simulated s, piles (ground truth):")
    for table, piles in world.truth.piles().items():
        print(f"  {table}: {' '.join(piles)}")
    return 1 if failed else 0
