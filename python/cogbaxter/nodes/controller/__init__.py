"""The arm Controller nodes: blocks seen with visual persistence, visually servoed pick-up,
effort-sensed put-down (the paper's Section 4).

- :mod:`~cogbaxter.nodes.controller.persistence`: tracks and their persistence p in 0..4;
- :mod:`~cogbaxter.nodes.controller.perception`: frames into blocks in ``base``;
- :mod:`~cogbaxter.nodes.controller.belief`: the belief state;
- :mod:`~cogbaxter.nodes.controller.motion`: IK of top-down fingertip poses;
- :mod:`~cogbaxter.nodes.controller.behaviours`: the stages of home, pick, put, look;
- :mod:`~cogbaxter.nodes.controller.node`: the cognitive node.
"""

from cogbaxter.nodes.controller.belief import ControllerBelief, Progress
from cogbaxter.nodes.controller.node import (
    Controller,
    controller_name,
    controller_node,
    report_of,
)
from cogbaxter.nodes.controller.persistence import FULL, Sighting, Track, reported, update_tracks

__all__ = [
    "FULL",
    "Controller",
    "ControllerBelief",
    "Progress",
    "Sighting",
    "Track",
    "controller_name",
    "controller_node",
    "report_of",
    "reported",
    "update_tracks",
]
