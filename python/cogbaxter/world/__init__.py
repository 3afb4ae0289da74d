"""The simulated Baxter world: N₀ of the Baxter hierarchy.

A :class:`BaxterWorld` simulates the physics, both arms (with their calibration error), the
hand cameras and a human, from a :class:`WorldScenario` (read from a scenario file with
:func:`load_scenario`). As a cognitive node (:func:`world_node`) it is reached only through
the sensing and task-parameter functions of its edges (:func:`arm_sensing`,
:func:`arm_settings`); :attr:`BaxterWorld.truth` (a :class:`GroundTruth`) is for tests,
benchmarks and video.

What is exported here is the package's public API: code outside this package imports only
``cogbaxter.world``, never its modules. What the robot may know (names, the layout, the
records crossing the world's edges, the scene builder) is in :mod:`cogbaxter.baxter`.

Modules: :mod:`~cogbaxter.world.simulation` (the world), :mod:`~cogbaxter.world.arm` (one
arm's servo and calibration error), :mod:`~cogbaxter.world.cameras`,
:mod:`~cogbaxter.world.human`, :mod:`~cogbaxter.world.calibration`,
:mod:`~cogbaxter.world.scenario` (the scenario model), :mod:`~cogbaxter.world.scenario_file`
(scenario files), :mod:`~cogbaxter.world.truth`, :mod:`~cogbaxter.world.node` (N₀) and
:mod:`~cogbaxter.world.demo` (a one-node hierarchy reaching waypoints).
"""

from cogbaxter.world.cameras import MODES, CameraSettings
from cogbaxter.world.demo import Waypoint, reach_hierarchy
from cogbaxter.world.human import BlockStyle, EventKind, HumanEvent, HumanSettings
from cogbaxter.world.node import WORLD, arm_sensing, arm_settings, world_node
from cogbaxter.world.scenario import (
    ArmSettings,
    CalibrationSettings,
    PhysicsSettings,
    Stack,
    WorldScenario,
)
from cogbaxter.world.scenario_file import (
    builtin_scenarios,
    load_scenario,
    parse_scenario,
    scenario_path,
)
from cogbaxter.world.simulation import BaxterWorld, WorldTiming
from cogbaxter.world.truth import GroundTruth

__all__ = [
    "MODES",
    "WORLD",
    "ArmSettings",
    "BaxterWorld",
    "BlockStyle",
    "CalibrationSettings",
    "CameraSettings",
    "EventKind",
    "GroundTruth",
    "HumanEvent",
    "HumanSettings",
    "PhysicsSettings",
    "Stack",
    "Waypoint",
    "WorldScenario",
    "WorldTiming",
    "arm_sensing",
    "arm_settings",
    "builtin_scenarios",
    "load_scenario",
    "parse_scenario",
    "reach_hierarchy",
    "scenario_path",
    "world_node",
]
