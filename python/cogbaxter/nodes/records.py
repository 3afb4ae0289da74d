"""What crosses the edges between the Controller nodes and the Spatial node.

Upwards (sensing, φ controller → spatial), one :class:`ControllerReport` per arm and cycle:
the blocks the controller sees with full visual persistence (p = 4), the pose and model of the
hand camera that saw them (so the Spatial node can tell what that camera *should* see), the
fingertip pose, the gripper state and effort, and the status of the current goal.

Downwards (task parameters, ψ spatial → controller): one quantitative goal per arm,
:class:`Home`, :class:`Pick`, :class:`Put` or :class:`Look`, in Baxter's ``base`` frame. Goals
are durative: the controller keeps pursuing a goal while the *same* goal (an equal value)
arrives, and starts afresh when a different one does. A goal's outcome comes back in
:attr:`ControllerReport.status`, which names the goal it is about.

Every record is an immutable, hashable value (the formalism's observations and task parameters
are sets). Positions are (x, y, z) tuples in metres; yaws are radians, folded modulo a quarter
turn into [-π/4, π/4) because a cube looks the same after a quarter turn.
"""

from __future__ import annotations

import enum
import math
from dataclasses import dataclass

from cogbaxter.spatial import GripperState

Position = tuple[float, float, float]
"""(x, y, z) in ``base``, metres."""

QUARTER_TURN = math.pi / 2


def fold_yaw(yaw: float) -> float:
    """``yaw`` modulo a quarter turn, in [-π/4, π/4)."""
    return (yaw + QUARTER_TURN / 2) % QUARTER_TURN - QUARTER_TURN / 2


def _position(owner: str, value: object) -> Position:
    try:
        p = tuple(float(v) for v in value)  # type: ignore[union-attr]
    except (TypeError, ValueError):
        raise ValueError(f"{owner}: position must be 3 numbers, got {value!r}") from None
    if len(p) != 3 or not all(math.isfinite(v) for v in p):
        raise ValueError(f"{owner}: position must be 3 finite numbers, got {value!r}")
    return p  # type: ignore[return-value]


def _finite(owner: str, what: str, value: object) -> float:
    try:
        v = float(value)  # type: ignore[arg-type]
    except (TypeError, ValueError):
        raise ValueError(f"{owner}: {what} must be a number, got {value!r}") from None
    if not math.isfinite(v):
        raise ValueError(f"{owner}: {what} must be finite, got {v}")
    return v


# ----------------------------------------------------------------------------------------------
# Upwards: what a controller reports
# ----------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class SeenBlock:
    """A block a controller sees with full visual persistence.

    Attributes:
        name: its letter (``"A"``) when the label was read as a letter of the alphabet, else a
            generated id (``"?3"``) that the controller keeps for it while it stays in view,
            matched by position from frame to frame.
        known: True when ``name`` is a letter of the alphabet, False for an unknown symbol.
        position: the block's centre in ``base`` (as this arm's camera and joint encoders
            place it, so with that arm's calibration error).
        yaw: the block's yaw about ``base`` z, folded into [-π/4, π/4).
        last_seen: capture time of the newest frame it was identified in (s).
    """

    name: str
    known: bool
    position: Position
    yaw: float
    last_seen: float

    def __post_init__(self) -> None:
        object.__setattr__(self, "position", _position(f"SeenBlock({self.name})", self.position))
        yaw = _finite(f"SeenBlock({self.name})", "yaw", self.yaw)
        object.__setattr__(self, "yaw", fold_yaw(yaw))


@dataclass(frozen=True)
class CameraView:
    """Where an arm's hand camera was when it took the frame the blocks were seen in.

    Attributes:
        arm: ``left`` or ``right``.
        capture_time: when the frame was exposed (s).
        X_BaseCamera: the camera's pose in ``base`` as 16 numbers, row-major (the OpenCV
            optical frame: z along the view, x right, y down), from FK of the joints measured
            at the capture time.
        intrinsics: (width, height, fx, fy, cx, cy) of the pinhole model, pixels.
    """

    arm: str
    capture_time: float
    X_BaseCamera: tuple[float, ...]
    intrinsics: tuple[float, float, float, float, float, float]


class GoalState(enum.Enum):
    """Where a goal stands."""

    RUNNING = "running"
    SUCCEEDED = "succeeded"
    FAILED = "failed"


@dataclass(frozen=True)
class GoalStatus:
    """The progress or outcome of the goal a controller was last given.

    Attributes:
        goal: the goal it is about (None when the controller has been given none yet).
        state: running, succeeded or failed.
        stage: the behaviour's current stage (``"approach"``, ``"servo"``, ``"descend"``, ...).
        reason: for a failure, why (``"target lost from view"``, ``"grasp closed on
            nothing"``, ``"unreachable: ..."``); empty otherwise.
        attempts: how many times the goal has been tried (a failed grasp is retried).
    """

    goal: Goal | None
    state: GoalState
    stage: str = ""
    reason: str = ""
    attempts: int = 0


@dataclass(frozen=True)
class ControllerReport:
    """φ(``<arm>_controller`` → spatial): everything one controller tells the Spatial node.

    Attributes:
        arm: ``left`` or ``right``.
        time: simulated time of the arm reading this report is based on (s).
        blocks: the blocks seen with persistence 4, sorted by name.
        camera: the camera pose and model of the newest processed frame (None before the
            first frame).
        fingertip: the fingertip (``<arm>_gripper``) position in ``base``, from FK of the
            measured joints.
        fingertip_yaw: the gripper's yaw about ``base`` z (rad, not folded).
        gripper: the gripper state as the fingers report it.
        effort: the measured contact force (N, ``base``).
        status: the current goal's status.
    """

    arm: str
    time: float
    blocks: tuple[SeenBlock, ...]
    camera: CameraView | None
    fingertip: Position
    fingertip_yaw: float
    gripper: GripperState
    effort: tuple[float, float, float]
    status: GoalStatus


# ----------------------------------------------------------------------------------------------
# Downwards: the goals the Spatial node gives a controller
# ----------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Home:
    """Go to the arm's home pose over its own table (``layout.HOMES``) and wait there."""

    arm: str


@dataclass(frozen=True)
class Pick:
    """Pick up ``block``, believed to stand with its centre at ``position`` and yaw ``yaw``.

    The controller approaches from above, servos on the block in its camera image, grasps,
    checks that it holds something, lifts and returns home.
    """

    arm: str
    block: str
    position: Position
    yaw: float

    def __post_init__(self) -> None:
        object.__setattr__(self, "position", _position(f"Pick({self.block})", self.position))
        object.__setattr__(self, "yaw", fold_yaw(_finite(f"Pick({self.block})", "yaw", self.yaw)))


@dataclass(frozen=True)
class Put:
    """Put the held block down so that its centre ends at ``position`` with yaw ``yaw``.

    ``on`` names the block it is put on (None for a table spot), so that the controller can
    centre on that block by vision where it sees it. The controller descends until the effort
    shows contact, opens, lifts and returns home.
    """

    arm: str
    position: Position
    yaw: float
    on: str | None = None

    def __post_init__(self) -> None:
        object.__setattr__(self, "position", _position("Put", self.position))
        object.__setattr__(self, "yaw", fold_yaw(_finite("Put", "yaw", self.yaw)))


@dataclass(frozen=True)
class Look:
    """Move the hand camera over ``position`` (looking down) to refresh the model there."""

    arm: str
    position: Position

    def __post_init__(self) -> None:
        object.__setattr__(self, "position", _position("Look", self.position))


Goal = Home | Pick | Put | Look
"""A quantitative goal for one arm (a task parameter of its Controller node)."""


__all__ = [
    "QUARTER_TURN",
    "CameraView",
    "ControllerReport",
    "Goal",
    "GoalState",
    "GoalStatus",
    "Home",
    "Look",
    "Pick",
    "Position",
    "Put",
    "SeenBlock",
    "fold_yaw",
]
