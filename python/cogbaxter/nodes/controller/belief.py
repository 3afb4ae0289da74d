"""The Controller node's belief state: an immutable value, replaced every half-cycle.

The paper's L_Controller = {(blockId, (x, y, z, p)), arm(x, y, z), gripper, effort}: here the
blocks in view are :class:`~cogbaxter.nodes.controller.persistence.Track` values, the arm is
the last commanded fingertip pose and joint targets with the measured joints, and the gripper
and effort are the newest reading's. What the paper leaves implicit is explicit too: the
readings kept to place frames in time, the newest processed frame, and the current goal's
:class:`Progress` (all of a behaviour's progress lives here, advanced by the action update γ).
"""

from __future__ import annotations

from dataclasses import dataclass, field

from cogbaxter.baxter.records import ArmReading
from cogbaxter.nodes.controller.perception import FrameView
from cogbaxter.nodes.controller.persistence import Track
from cogbaxter.nodes.records import Goal, GoalState, GoalStatus, Position


@dataclass(frozen=True)
class Progress:
    """How far the controller has come with its current goal.

    Attributes:
        goal: the goal (None before the first).
        state: running, succeeded or failed.
        stage: the behaviour's stage.
        since: when the stage began (s).
        reason: why it failed (empty otherwise).
        attempts: grasp attempts so far (a grasp that closed on nothing is retried).
        aim: the fingertip position the arm is driven to (``base``, the arm's model).
        yaw: the gripper's yaw at ``aim``.
        q_target: the joint targets attaining ``aim`` (None: hold still).
        close: the gripper command (None: none given yet).
        arrived: when the measured joints reached ``q_target`` (None while moving).
        servo_error: the last servoing error, metres (horizontal) .
        lost_since: since when the target has not been seen (None while it is).
        free_effort: the vertical effort in free air, measured before a put-down (N).
        offset: the hand-eye correction learned at the last servoed grasp: where the
            camera placed the block minus where the arm's model placed the fingertips on it.
        corrections: yaw corrections made to a put-down block so far.
        yaw_error: the put-down block's yaw error being corrected (rad).
    """

    goal: Goal | None = None
    state: GoalState = GoalState.SUCCEEDED
    stage: str = ""
    since: float = 0.0
    reason: str = ""
    attempts: int = 0
    aim: Position | None = None
    yaw: float = 0.0
    q_target: tuple[float, ...] | None = None
    close: bool | None = None
    arrived: float | None = None
    servo_error: float = 0.0
    lost_since: float | None = None
    free_effort: float = 0.0
    offset: tuple[float, float] = (0.0, 0.0)
    corrections: int = 0
    yaw_error: float = 0.0

    def status(self) -> GoalStatus:
        """The status record that goes up."""
        return GoalStatus(self.goal, self.state, self.stage, self.reason, self.attempts)


@dataclass(frozen=True, eq=False)
class ControllerBelief:
    """Everything one Controller node believes.

    Attributes:
        arm: ``left`` or ``right``.
        reading: the newest arm reading (None before the first).
        history: recent readings, oldest first.
        view: the newest processed frame (None before the first).
        reference: the newest undisturbed frame, for judging disturbance.
        disturbed_since: capture time of the first of the current run of disturbed frames.
        tracks: the blocks in view with their persistence.
        next_id: the number of the next generated id for an unknown symbol.
        commanded: the last joint targets sent (None before any).
        commanded_tip: the fingertip position the arm's model gives those targets.
        progress: the current goal's progress.
    """

    arm: str
    reading: ArmReading | None = None
    history: tuple[ArmReading, ...] = ()
    view: FrameView | None = None
    reference: FrameView | None = None
    disturbed_since: float | None = None
    tracks: tuple[Track, ...] = ()
    next_id: int = 1
    commanded: tuple[float, ...] | None = None
    commanded_tip: Position | None = None
    progress: Progress = field(default_factory=Progress)

    @property
    def time(self) -> float:
        """The newest reading's time (0 before the first)."""
        return 0.0 if self.reading is None else self.reading.time


__all__ = ["ControllerBelief", "Progress"]
