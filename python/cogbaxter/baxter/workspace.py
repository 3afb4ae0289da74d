"""What a run's robot is told about its workspace: the tables, its homes and the blocks' size.

A :class:`Workspace` is the robot's share of a world scenario (the rest, the calibration
error, the blocks' true positions, the human's script, the seeds, is the world's truth). The
simulated world is built from it, and the nodes above the world may read it.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field

from cogbaxter.baxter import layout
from cogbaxter.baxter.layout import ArmHome, Table


@dataclass(frozen=True)
class Workspace:
    """The tables, each arm's home and the blocks' edge.

    Attributes:
        tables: the tables by name (the layout's, or a scenario's overrides).
        homes: each arm's home (where it waits, and starts unless told otherwise).
        block_edge: the edge of every block, metres.
    """

    tables: Mapping[str, Table] = field(default_factory=lambda: dict(layout.TABLES))
    homes: Mapping[str, ArmHome] = field(default_factory=lambda: dict(layout.HOMES))
    block_edge: float = layout.REACH_BLOCK_EDGE


__all__ = ["Workspace"]
