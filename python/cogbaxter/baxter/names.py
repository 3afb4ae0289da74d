"""The names of Baxter's parts and places, written once for the whole project.

Arms, tables and joints are named as ARCHITECTURE.md fixes them; every package (kinematics,
the simulated and the symbolic world, the nodes) takes them from here. This module imports
nothing, so that even the symbolic world, which needs no compiled code, can use it.
"""

from __future__ import annotations

from types import MappingProxyType

ARMS: tuple[str, ...] = ("left", "right")
"""Baxter's arms, the prefix of every link and joint of that arm in the URDF."""

TABLES: tuple[str, ...] = ("left_table", "right_table", "shared_table")
"""The three tables around Baxter."""

OWN_TABLE: MappingProxyType[str, str] = MappingProxyType(
    {"left": "left_table", "right": "right_table"}
)
"""Each arm's own table: only that arm reaches it."""

REACH: MappingProxyType[str, tuple[str, ...]] = MappingProxyType(
    {arm: (table, "shared_table") for arm, table in OWN_TABLE.items()}
)
"""The tables each arm reaches: its own, then the shared one in front of Baxter."""

JOINTS: tuple[str, ...] = ("s0", "s1", "e0", "e1", "w0", "w1", "w2")
"""An arm's joints, in the order of every configuration (``<arm>_s0`` ... ``<arm>_w2``)."""


def check_arm(arm: str) -> str:
    """Returns ``arm`` if it names one of Baxter's arms.

    Raises:
        ValueError: for anything else, naming the arms.
    """
    if arm not in ARMS:
        raise ValueError(f"arm: expected one of {ARMS}, got {arm!r}")
    return arm


__all__ = ["ARMS", "JOINTS", "OWN_TABLE", "REACH", "TABLES", "check_arm"]
