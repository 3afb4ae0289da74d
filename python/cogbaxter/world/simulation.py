"""The simulated Baxter blocks world: physics, arms, cameras and a human, one cycle at a time.

A :class:`BaxterWorld` is built from a :class:`~cogbaxter.world.scenario.WorldScenario`:
Baxter at the origin of ``base``, a floor, the workspace's tables, both arms' links (the
URDF's primitives) and spring-mounted grippers (:func:`cogbaxter.baxter.scene.build_scene`),
lettered blocks in their stacks, two hand cameras and the human, in one Bullet scene
(:mod:`cogbaxter.spatial`).

Each cycle (1/20 s by default) the world takes actuator settings (:meth:`apply`: joint
targets and gripper commands; an arm given no targets holds where it is) and advances
(:meth:`advance`) in physics substeps (240 Hz by default). Within the cycle the arms move
towards their targets at their velocity limits, their bodies posed from the *true* joint
angles (encoders + calibration offsets); the human acts between substeps; the cameras expose
frames at their rate. At the end of the cycle the sensors are read: measured joints
(encoders + noise), the gripper's state from its fingers, the effort (the contact force on
the hand, averaged over the cycle, + noise), and the frames delivered by then.

What the robot senses (:meth:`reading`, :meth:`frame`, :meth:`observations`) is kept apart
from the ground truth (:attr:`truth`), which tests, benchmarks and video read.
"""

from __future__ import annotations

import math
import time as _time
from collections.abc import Iterable
from dataclasses import dataclass, fields

import numpy as np
from numpy.typing import NDArray

from cogbaxter import vision
from cogbaxter.baxter.names import ARMS
from cogbaxter.baxter.placement import yaw_pose
from cogbaxter.baxter.records import (
    ActuatorSetting,
    ArmReading,
    CameraFrame,
    GripperCommand,
    JointTargets,
)
from cogbaxter.baxter.robot import WORLD_GRIPPER
from cogbaxter.baxter.scene import FLOOR, build_scene, snapshot_boxes
from cogbaxter.spatial import SceneConfig
from cogbaxter.world.arm import SimulatedArm
from cogbaxter.world.calibration import world_offsets
from cogbaxter.world.cameras import HandCamera
from cogbaxter.world.human import Human
from cogbaxter.world.scenario import WorldScenario, placed_stacks
from cogbaxter.world.truth import GroundTruth


@dataclass
class WorldTiming:
    """Wall-clock seconds spent in each part of the world's steps since the last reset.

    Attributes:
        physics: Bullet substeps and the gripper readings after them.
        rendering: scene snapshots and camera frames.
        kinematics: joint servos, arm body poses (FK of every link), camera poses.
        human: the human's events and hand motion.
        sensors: the readings at the end of each cycle.
        cycles: cycles stepped.
    """

    physics: float = 0.0
    rendering: float = 0.0
    kinematics: float = 0.0
    human: float = 0.0
    sensors: float = 0.0
    cycles: int = 0

    @property
    def total(self) -> float:
        """Seconds in all the parts."""
        return self.physics + self.rendering + self.kinematics + self.human + self.sensors

    def reset(self) -> None:
        """Sets every figure to zero."""
        for f in fields(self):
            setattr(self, f.name, 0 if f.name == "cycles" else 0.0)


class BaxterWorld:
    """The simulated world: N₀ of the Baxter hierarchy (see :mod:`cogbaxter.world.node`).

    The world is a mutable simulation: :meth:`advance` changes it in place.

    Args:
        scenario: what the world starts as (default: the layout, no blocks, a quiet human).

    Raises:
        ValueError: for a scenario whose rates do not divide the physics rate, whose stacks
            do not fit, or whose calibration range cannot be met.
    """

    def __init__(self, scenario: WorldScenario | None = None) -> None:
        sc = scenario if scenario is not None else WorldScenario()
        self.scenario = sc
        self.arms: tuple[str, ...] = ARMS
        self.substeps_per_cycle = sc.substeps(sc.physics.cycle_rate)
        self.substeps_per_frame = sc.substeps(sc.camera.rate)
        self._substep = 1.0 / sc.physics.rate
        self._count = 0  # substeps since the start: the exact clock
        self.timing = WorldTiming()
        ws = sc.workspace
        offsets = world_offsets(sc.calibration, ws)
        starts = {
            arm: np.array(sc.arms.start.get(arm, ws.homes[arm].joints), dtype=np.float64)
            for arm in self.arms
        }
        built = build_scene(
            ws.tables.values(),
            {arm: starts[arm] + offsets[arm] for arm in self.arms},
            SceneConfig(
                substep_rate=sc.physics.rate, solver_iterations=sc.physics.solver_iterations
            ),
            WORLD_GRIPPER,
        )
        self.scene = built.scene
        self._arms: dict[str, SimulatedArm] = {
            arm: SimulatedArm(
                arm,
                built.arms[arm],
                starts[arm],
                offsets[arm],
                sc.arms.speed_ratio,
                acceleration=sc.arms.acceleration,
                step=self._substep,
            )
            for arm in self.arms
        }
        b, edge = sc.blocks, ws.block_edge
        for stack, x, y, yaw in placed_stacks(sc):
            top = ws.tables[stack.table].top_centre[2]
            for k, letter in enumerate(reversed(stack.blocks)):
                X = yaw_pose(x, y, top + edge / 2 + k * edge, yaw)
                self.scene.add_block(
                    letter, X, size=edge, mass=b.mass, friction=b.friction, color=b.color
                )
        self.cameras = {
            arm: HandCamera(arm, sc.camera, seed=sc.seed * 2 + k) for k, arm in enumerate(ARMS)
        }
        # Two substeps before the clock starts (Bullet reports a resting contact from the
        # second), so that the contact queries (what rests on what, the grippers' state)
        # describe the initial scene.
        self.scene.step(2)
        self.human = Human(sc.human, ws, sc.blocks, self.arms, floor=FLOOR, gripper=WORLD_GRIPPER)
        self._noise = np.random.default_rng([sc.seed, 5])
        self._effort = {arm: np.zeros(3) for arm in self.arms}
        self._next_capture = 0
        self._capture()
        self._next_capture = self.substeps_per_frame
        self._deliver()
        self._readings = {arm: self._read(arm, np.zeros(3)) for arm in self.arms}
        self.truth = GroundTruth(self)

    # -- time -------------------------------------------------------------------------------

    @property
    def time(self) -> float:
        """Simulated seconds since the start."""
        return self._count * self._substep

    @property
    def cycle_period(self) -> float:
        """Simulated seconds per cycle."""
        return self.substeps_per_cycle * self._substep

    # -- actuators ----------------------------------------------------------------------------

    def apply(self, settings: Iterable[ActuatorSetting]) -> None:
        """Takes the actuator settings for the next cycle. An arm with no joint targets holds
        where it is; a gripper with no command keeps its last one.

        Raises:
            TypeError: for something that is not a :class:`JointTargets` or
                :class:`GripperCommand`.
            ValueError: for two different settings of one actuator.
        """
        targets: dict[str, JointTargets] = {}
        grips: dict[str, GripperCommand] = {}
        for setting in settings:
            if isinstance(setting, JointTargets):
                chosen: dict[str, JointTargets] | dict[str, GripperCommand] = targets
            elif isinstance(setting, GripperCommand):
                chosen = grips
            else:
                raise TypeError(
                    f"expected JointTargets or GripperCommand, got {type(setting).__name__}"
                )
            previous = chosen.get(setting.arm)
            if previous is not None and previous != setting:
                raise ValueError(f"two settings for one actuator: {previous} and {setting}")
            chosen[setting.arm] = setting  # type: ignore[assignment]
        for arm, simulated in self._arms.items():
            if arm in targets:
                simulated.set_target(targets[arm].positions)
            else:
                simulated.hold()
            command = grips.get(arm)
            if command is not None and command.close != simulated.gripper_closed:
                self.scene.command_gripper(arm, command.close)
                simulated.gripper_closed = command.close

    # -- stepping -----------------------------------------------------------------------------

    def advance(self, cycles: int = 1) -> None:
        """Advances the world by ``cycles`` cycles, in physics substeps."""
        for _ in range(cycles):
            self._cycle()

    def step(self, settings: Iterable[ActuatorSetting] = (), cycles: int = 1) -> None:
        """:meth:`apply` then :meth:`advance`, for code outside a hierarchy."""
        self.apply(settings)
        self.advance(cycles)

    def _cycle(self) -> None:
        timing = self.timing
        scene = self.scene
        end = self._count + self.substeps_per_cycle
        for effort in self._effort.values():
            effort[:] = 0.0
        rate = self.scenario.physics.rate
        while self._count < end:
            t0 = _time.perf_counter()
            due = self.human.next_due(self.time)
            # An event far beyond this cycle (up to 1e308 s) must not overflow the ceiling.
            due_count = due * rate
            human_stop = math.ceil(due_count - 1e-6) if due_count < end else end
            stop = min(end, self._next_capture, max(human_stop, self._count + 1))
            n = stop - self._count
            t_stop = stop * self._substep
            self.human.move_hands(scene, t_stop)
            t1 = _time.perf_counter()
            for simulated in self._arms.values():
                simulated.advance(n * self._substep)
                simulated.pose(scene)
            t2 = _time.perf_counter()
            scene.step(n)
            for arm, effort in self._effort.items():
                np.add(effort, n * scene.gripper(arm).effort, out=effort)
            t3 = _time.perf_counter()
            self._count = stop
            self.human.act(scene, self.time, self._camera_pose)
            t4 = _time.perf_counter()
            timing.human += (t1 - t0) + (t4 - t3)
            timing.kinematics += t2 - t1
            timing.physics += t3 - t2
            if stop == self._next_capture:
                self._capture()
                self._next_capture += self.substeps_per_frame
        t5 = _time.perf_counter()
        self._deliver()
        for arm, effort in self._effort.items():
            self._readings[arm] = self._read(arm, effort / self.substeps_per_cycle)
        timing.sensors += _time.perf_counter() - t5
        timing.cycles += 1

    def _camera_pose(self, arm: str) -> NDArray[np.float64]:
        return self._arms[arm].X_BaseCamera()

    def _capture(self) -> None:
        t0 = _time.perf_counter()
        poses = {arm: simulated.X_BaseCamera() for arm, simulated in self._arms.items()}
        t1 = _time.perf_counter()
        snapshot = self.scene.snapshot()
        # The floor, the first row, is left out: what the hand cameras see past the tables is
        # the renderer's background, its "distant floor".
        boxes = snapshot_boxes(snapshot, first_row=1)
        dimming = self.human.dimming(self.time)
        for arm, camera in self.cameras.items():
            camera.capture(self.time, poses[arm], boxes, snapshot, first_row=1, dimming=dimming)
        t2 = _time.perf_counter()
        self.timing.kinematics += t1 - t0
        self.timing.rendering += t2 - t1

    def _deliver(self) -> None:
        for camera in self.cameras.values():
            camera.deliver(self.time)

    def _read(self, arm: str, effort: NDArray[np.float64]) -> ArmReading:
        settings = self.scenario.arms
        simulated = self._arms[arm]
        q = simulated.encoder + self._noise.normal(0.0, settings.joint_noise, 7)
        force = effort + self._noise.normal(0.0, settings.effort_noise, 3)
        fx, fy, fz = force.tolist()
        return ArmReading(
            arm, self.time, tuple(q.tolist()), self.scene.gripper(arm).state, (fx, fy, fz)
        )

    # -- sensors ------------------------------------------------------------------------------

    def reading(self, arm: str) -> ArmReading:
        """The arm's joints, gripper state and effort as read at the end of the last cycle.

        Raises:
            KeyError: for an unknown arm.
        """
        return self._readings[arm]

    def frame(self, arm: str) -> CameraFrame | None:
        """The newest frame of the arm's camera delivered by now (None before the first)."""
        return self.cameras[arm].frame

    def camera_model(self, arm: str) -> vision.CameraModel:
        """The arm's camera model (mode, intrinsics, distortion): the robot knows it."""
        return self.cameras[arm].model

    def observations(self, arm: str) -> frozenset[ArmReading | CameraFrame]:
        """What the arm's controller senses this cycle: its reading and newest frame."""
        frame = self.cameras[arm].frame
        reading = self._readings[arm]
        return frozenset((reading,) if frame is None else (reading, frame))

    # -- for the truth and the node -----------------------------------------------------------

    def simulated_arm(self, arm: str) -> SimulatedArm:
        """The arm's simulation (true and encoder angles, offsets): ground truth."""
        return self._arms[arm]

    def __repr__(self) -> str:
        return (
            f"BaxterWorld({self.scenario.name!r}, t={self.time:.3f} s, "
            f"{len(self.scene.block_ids())} blocks)"
        )


__all__ = ["BaxterWorld", "WorldTiming"]
