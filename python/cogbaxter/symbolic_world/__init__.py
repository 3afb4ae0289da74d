"""The symbolic blocks world: N₀ of the symbolic runs (see :mod:`cogbaxter.symbolic_world.world`).

Arms, tables and lettered blocks with no geometry or physics, fast enough to drive TR programs
through thousands of cycles a second. It needs no compiled code.
"""

from cogbaxter.symbolic_world.world import (
    ARMS,
    HOME,
    REACH,
    TABLES,
    Action,
    Event,
    Fact,
    Human,
    PerceptNames,
    SymbolicWorld,
    WorldConfig,
)

__all__ = [
    "ARMS",
    "HOME",
    "REACH",
    "TABLES",
    "Action",
    "Event",
    "Fact",
    "Human",
    "PerceptNames",
    "SymbolicWorld",
    "WorldConfig",
]
