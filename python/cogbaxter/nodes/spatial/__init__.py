"""The Spatial node: a Bullet "mind's eye" between the arm Controllers and the TR node.

Modules, one idea each: :mod:`.belief` (the belief value and settings), :mod:`.mind_scene`
(the robot's known workspace as a scene), :mod:`.minds_eye` (beliefs meet Bullet),
:mod:`.sensing` (τ), :mod:`.abstraction` and :mod:`.percepts` (φ up), :mod:`.goals` and
:mod:`.prediction` (π_θ, ψ down), :mod:`.node` (the cognitive node). See docs/spatial-node.md.
"""

from cogbaxter.nodes.spatial.belief import SpatialBelief, SpatialConfig
from cogbaxter.nodes.spatial.minds_eye import MindsEye
from cogbaxter.nodes.spatial.node import SPATIAL, GoalChoice, goals_for, percepts, spatial_node
from cogbaxter.nodes.spatial.percepts import PERCEPTS, declared_in

__all__ = [
    "PERCEPTS",
    "SPATIAL",
    "GoalChoice",
    "MindsEye",
    "SpatialBelief",
    "SpatialConfig",
    "declared_in",
    "goals_for",
    "percepts",
    "spatial_node",
]
