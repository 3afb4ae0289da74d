"""The Spatial node: a Bullet "mind's eye" between the arm Controllers and the TR node.

Modules, one idea each: :mod:`.belief` (the belief value and settings), :mod:`.mind_scene`
(the robot's known workspace as a scene), :mod:`.workspace` (beliefs meet Bullet),
:mod:`.sensing` (τ), :mod:`.abstraction` and :mod:`.percepts` (φ up). See docs/spatial-node.md.
"""

from cogbaxter.nodes.spatial.belief import SpatialBelief, SpatialConfig
from cogbaxter.nodes.spatial.percepts import PERCEPTS, declared_in
from cogbaxter.nodes.spatial.workspace import Workspace

__all__ = ["PERCEPTS", "SpatialBelief", "SpatialConfig", "Workspace", "declared_in"]
