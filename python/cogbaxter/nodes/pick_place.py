"""Picking and placing blocks of a world scenario with the arm Controllers (``cogbaxter run
pick-place``).

Each ``--move ARM:BLOCK:TARGET`` is done in turn by the scripted goal node
(:mod:`cogbaxter.nodes.scripted`), standing in for the Spatial node: the arm looks over its
own table and the shared table (a few looks each), takes the block's position from its own
report, picks it up and puts it on ``TARGET``: a block's letter (seen the same way) or ``X,Y``
on a table (in ``base``, as the arm perceives it). What each controller reported and how each
goal ended is printed, then where the blocks really are (the world's ground truth, for the
reader).
"""

from __future__ import annotations

from dataclasses import dataclass

from cogbaxter.baxter.layout import reachable_tables
from cogbaxter.nodes.records import GoalState, Home, Look, Pick, Put, SeenBlock
from cogbaxter.nodes.scripted import run_goals
from cogbaxter.world import BaxterWorld

EDGE = 0.05
MOVE_LIMIT = 60.0
"""Simulated seconds one move may take."""


@dataclass(frozen=True)
class Move:
    """Pick ``block`` with ``arm`` and put it on ``target`` (a letter or an (x, y) spot)."""

    arm: str
    block: str
    target: str | tuple[float, float]


SURVEY_OFFSETS = (-0.08, 0.0, 0.08)
"""Offsets along x (m) of the looks over each table: the fingers hide part of each view."""


def survey(world: BaxterWorld, arm: str) -> dict[str, SeenBlock]:
    """What ``arm`` sees looking over its tables (its own and the shared one) at a few
    places each, then back home."""
    blocks: dict[str, SeenBlock] = {}
    for table in reachable_tables(arm):
        cx, cy, cz = table.top_centre
        for dx in SURVEY_OFFSETS:
            report = run_goals(world, {arm: [Look(arm, (cx + dx, cy, cz))]}, 10.0).report(arm)
            if report is not None:
                blocks.update({b.name: b for b in report.blocks})
    run_goals(world, {arm: [Home(arm)]}, 10.0)
    return blocks


def do_move(world: BaxterWorld, move: Move, servo: bool) -> list[str]:
    """Does one move; returns what happened, in lines."""
    seen_blocks = survey(world, move.arm)
    lines = [
        f"{move.arm} sees: "
        + ", ".join(
            f"{b.name} ({b.position[0]:.3f}, {b.position[1]:.3f}, {b.position[2]:.3f})"
            for b in seen_blocks.values()
        )
    ]
    block = seen_blocks.get(move.block)
    if block is None:
        return [*lines, f"  {move.block}: not seen by the {move.arm} arm; move skipped"]
    if isinstance(move.target, tuple):
        x, y = move.target
        put = Put(move.arm, (x, y, block.position[2]), 0.0)
    else:
        below = seen_blocks.get(move.target)
        if below is None:
            return [*lines, f"  {move.target}: not seen by the {move.arm} arm; move skipped"]
        p = below.position
        put = Put(move.arm, (p[0], p[1], p[2] + EDGE), below.yaw, on=below.name)
    goals = [Pick(move.arm, block.name, block.position, block.yaw), put]
    belief = run_goals(world, {move.arm: goals}, MOVE_LIMIT, servo=servo)
    for status in belief.done(move.arm):
        outcome = status.state.value
        if status.state is GoalState.FAILED:
            outcome += f" at {status.stage}: {status.reason}"
        lines.append(f"  {status.goal}: {outcome} (attempts {status.attempts})")
    if len(belief.done(move.arm)) < len(goals) and all(
        s.state is not GoalState.FAILED for s in belief.done(move.arm)
    ):
        lines.append(f"  unfinished after {MOVE_LIMIT:g} s")
    return lines


__all__ = ["EDGE", "MOVE_LIMIT", "Move", "do_move", "survey"]
