"""Worlds and hierarchies the Controller tests share."""

from __future__ import annotations

from collections.abc import Callable

from cogbaxter.hierarchy import ActiveHierarchy, update
from cogbaxter.nodes.records import ControllerReport, Goal
from cogbaxter.nodes.scripted import SCRIPT, ScriptedGoals, scripted_hierarchy
from cogbaxter.world import BaxterWorld, CalibrationSettings, Stack, WorldScenario
from cogbaxter.world.cameras import CameraSettings
from cogbaxter.world.human import HumanEvent, HumanSettings

# The paper scenario's cameras: 640x400 at 20 Hz, one cycle of latency, sensor noise.
CAMERA = CameraSettings(mode=(640, 400), rate=20.0, latency=0.05, noise=1.8)
MISS = CalibrationSettings(miss=(0.01, 0.02), seed=1)

# Three blocks in the part of the left home camera's view the fingers do not hide.
LEFT_BLOCKS = (
    Stack("left_table", "A", position=(0.36, 0.66), yaw=0.2),
    Stack("left_table", "B", position=(0.40, 0.76), yaw=0.5),
    Stack("left_table", "C", position=(0.32, 0.75), yaw=-0.3),
)


def make_world(
    *stacks: Stack, events: tuple[HumanEvent, ...] = (), seed: int = 0, **changes: object
) -> BaxterWorld:
    scenario = WorldScenario(
        seed=seed,
        stacks=stacks,
        calibration=changes.pop("calibration", MISS),  # type: ignore[arg-type]
        camera=CAMERA,
        human=HumanSettings(script=events, seed=seed),
    )
    return BaxterWorld(scenario)


class Run:
    """A world with both controllers and a scripted goal node, stepped cycle by cycle."""

    def __init__(
        self, world: BaxterWorld, goals: dict[str, list[Goal]] | None = None, servo: bool = True
    ) -> None:
        self.world = world
        hierarchy, self.script = scripted_hierarchy(world, goals or {}, servo=servo)
        self.x = ActiveHierarchy.initial(hierarchy)

    def step(self) -> None:
        self.x = update(self.x)

    def report(self, arm: str = "left") -> ControllerReport:
        report = self.x.belief(SCRIPT).report(arm)
        assert report is not None
        return report

    def controller(self, arm: str = "left"):
        return self.x.belief(f"{arm}_controller")

    def until(self, time: float, each: Callable[[Run], None] | None = None) -> None:
        while self.world.time < time - 1e-9:
            self.step()
            if each is not None:
                each(self)

    def finish(self, limit: float) -> None:
        end = self.world.time + limit
        while self.world.time < end and not self.script.finished(self.x.belief(SCRIPT)):
            self.step()

    @property
    def outcomes(self) -> dict[str, tuple]:
        belief = self.x.belief(SCRIPT)
        return {arm: belief.done(arm) for arm in belief.arms}


def names(report: ControllerReport) -> set[str]:
    return {b.name for b in report.blocks}


__all__ = ["CAMERA", "LEFT_BLOCKS", "MISS", "Run", "ScriptedGoals", "make_world", "names"]
