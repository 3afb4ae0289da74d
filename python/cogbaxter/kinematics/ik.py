"""Inverse kinematics within the joint limits: 6-D poses and top-down grasps."""

from __future__ import annotations

import enum
import numbers
import threading
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike, NDArray

from cogbaxter._core import kinematics as _kin
from cogbaxter.kinematics.chain import Chain


class IkStatus(enum.Enum):
    """How a solve ended. Only ``SUCCESS`` comes with a solution."""

    SUCCESS = "success"
    """The configuration attains the target within the tolerance and respects the limits."""
    UNREACHABLE = "unreachable"
    """No configuration attains the target, even ignoring the joint limits: the target is
    beyond the chain's reach, or several limit-free attempts all stalled away from it."""
    JOINT_LIMITS = "joint_limits"
    """Configurations outside the joint limits attain the target; none inside was found."""
    TIMEOUT = "timeout"
    """The time or attempt budget ran out before either answer was established."""


@dataclass(frozen=True)
class IkOptions:
    """Settings of one solve.

    A solve always ends: with a solution, with a verdict (``UNREACHABLE``, ``JOINT_LIMITS``) or
    when a budget runs out. On a target attained only outside the limits, or not at all, the
    random restarts have no end of their own, so at least one budget must be finite:
    ``timeout=math.inf`` with ``max_attempts=0`` is refused. Ctrl-C waits for the budget to
    run out (the solve runs in C++ with the GIL released).

    Attributes:
        tolerance: success when every component of the pose error is below it: position in
            metres and the rotation vector in radians, both in the base frame (KDL's and
            TRAC-IK's criterion).
        timeout: wall-clock budget in seconds (``math.inf`` for none).
        max_attempts: budget of attempts (the first from the seed, then random restarts; each
            at most 61 iterations); 0 for no limit. With ``timeout=math.inf`` it makes every
            solve deterministic.
        random_seed: seeds the generator of restart configurations, afresh at each solve: the
            same inputs and seed give the same answer unless the solve ends by timeout.

    Raises:
        TypeError: for an option of the wrong type (``max_attempts`` and ``random_seed`` are
            integers, the others real numbers).
        ValueError: for an option out of range, or no finite budget; the message names it.
    """

    tolerance: float = 1e-5
    timeout: float = 5e-3
    max_attempts: int = 0
    random_seed: int = 0
    _core: _kin.IkOptions = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        for name, kind in _OPTION_TYPES.items():
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, kind):
                raise TypeError(f"{name}: expected {_KIND_NAMES[kind]}, got {type(value).__name__}")
        if not 0 <= self.random_seed < 2**64:
            raise ValueError(f"random_seed: expected 0 <= seed < 2**64, got {self.random_seed}")
        if self.max_attempts >= 2**31:
            raise ValueError(f"max_attempts: expected fewer than 2**31, got {self.max_attempts}")
        core = _kin.IkOptions(
            tolerance=float(self.tolerance),
            timeout=float(self.timeout),
            max_attempts=int(self.max_attempts),
            random_seed=int(self.random_seed),
        )
        object.__setattr__(self, "_core", core)


_OPTION_TYPES: dict[str, type] = {
    "tolerance": numbers.Real,
    "timeout": numbers.Real,
    "max_attempts": numbers.Integral,
    "random_seed": numbers.Integral,
}
_KIND_NAMES: dict[type, str] = {numbers.Real: "a real number", numbers.Integral: "an integer"}
_DEFAULT_OPTIONS = IkOptions()


@dataclass(frozen=True)
class IkResult:
    """The outcome of a solve.

    Attributes:
        status: how it ended.
        q: the solution on success; otherwise the configuration within the limits that came
            closest to the target (the seed if none was tried).
        X_BaseTarget: the 4x4 pose solved for; for a top-down solve, at the yaw chosen.
        position_error: distance from the tip at ``q`` to the target, metres.
        rotation_error: angle between the tip's and the target's orientation, radians.
        attempts: attempts made (1: solved from the seed; 0: ruled out before trying).
        iterations: Levenberg-Marquardt iterations over all attempts.
        elapsed: wall-clock seconds spent.
        message: why it failed, in words (empty on success).
    """

    status: IkStatus
    q: NDArray[np.float64]
    X_BaseTarget: NDArray[np.float64]
    position_error: float
    rotation_error: float
    attempts: int
    iterations: int
    elapsed: float
    message: str

    @property
    def ok(self) -> bool:
        """True for a success."""
        return self.status is IkStatus.SUCCESS

    @classmethod
    def _from_core(cls, r: _kin.IkResult) -> IkResult:
        return cls(
            status=IkStatus(r.status.name),
            q=r.q,
            X_BaseTarget=r.X_BaseTarget,
            position_error=r.position_error,
            rotation_error=r.rotation_error,
            attempts=r.attempts,
            iterations=r.iterations,
            elapsed=r.elapsed,
            message=r.message,
        )


class IkSolver:
    """Inverse kinematics of one chain, with its own workspace.

    Solutions respect the chain's joint limits. The search starts from the seed (so the
    answer is the solution the seed leads to, usually the one nearest it: seed with the
    current joints for smooth motion), then restarts from pseudo-random configurations. It
    combines Levenberg-Marquardt steps under three treatments of the limits: projected, a
    smooth change of variables, and ignored (which also tells "blocked by the limits" from
    "unreachable").

    A solver may be shared between threads (calls are serialised; the GIL is released while
    solving), but one solver per thread is faster. Bad arguments raise ``ValueError`` or
    ``TypeError``; a failure to solve is a result with a status, never an exception.
    """

    def __init__(self, chain: Chain) -> None:
        """Creates the workspace for ``chain`` (which it keeps alive)."""
        if not isinstance(chain, Chain):
            raise TypeError(f"chain: expected a kinematics.Chain, got {type(chain).__name__}")
        self._chain = chain
        self._core = _kin.IkSolver(chain._core)
        self._lock = threading.Lock()

    @property
    def chain(self) -> Chain:
        """The chain solved for."""
        return self._chain

    def solve(
        self,
        X_BaseTarget: ArrayLike,
        seed: ArrayLike,
        options: IkOptions | None = None,
    ) -> IkResult:
        """Finds q within the limits with ``chain.fk(q)`` equal to ``X_BaseTarget``.

        Args:
            X_BaseTarget: the 4x4 target pose of the tip in the base frame (a rigid transform).
            seed: where the search starts, within the limits (values up to 1e-9 outside are
                taken as the limit).
            options: tolerance and budgets; the defaults are the TRAC-IK protocol's (1e-5,
                5 ms).
        """
        core_options = (options or _DEFAULT_OPTIONS)._core
        with self._lock:
            result = self._core.solve(X_BaseTarget, seed, core_options)
        return IkResult._from_core(result)

    def solve_top_down(
        self,
        p_BaseTip: ArrayLike,
        yaw: float,
        seed: ArrayLike,
        *,
        yaw_symmetry: int = 1,
        options: IkOptions | None = None,
    ) -> IkResult:
        """Top-down grasp: the tip at ``p_BaseTip`` with its z axis straight down.

        The tip's x axis is at angle ``yaw`` from the base x axis, about the base z axis, so
        the fingers close along ``(sin yaw, -cos yaw, 0)`` (see :meth:`top_down_pose`).

        Args:
            p_BaseTip: (3,) tip position in the base frame.
            yaw: radians.
            seed: as for :meth:`solve`.
            yaw_symmetry: k > 1 accepts every yaw ``yaw + 2 pi i / k``: 4 for a cube, 2 for a
                box. The solution nearest the seed (Euclidean in joint space) among those found
                is returned; each candidate yaw gets an equal share of the timeout and the
                whole attempt budget.
            options: as for :meth:`solve`.
        """
        if not isinstance(yaw_symmetry, int) or isinstance(yaw_symmetry, bool):
            raise TypeError(f"yaw_symmetry: expected an int, got {type(yaw_symmetry).__name__}")
        core_options = (options or _DEFAULT_OPTIONS)._core
        with self._lock:
            result = self._core.solve_top_down(
                p_BaseTip, float(yaw), yaw_symmetry, seed, core_options
            )
        return IkResult._from_core(result)

    @staticmethod
    def top_down_pose(p_BaseTip: ArrayLike, yaw: float) -> NDArray[np.float64]:
        """The target of :meth:`solve_top_down`: ``Rz(yaw) Rx(pi)`` at ``p_BaseTip``.

        Its columns are x = (cos yaw, sin yaw, 0), y = (sin yaw, -cos yaw, 0), z = (0, 0, -1).
        """
        return _kin.IkSolver.top_down_pose(p_BaseTip, float(yaw))


__all__ = ["IkOptions", "IkResult", "IkSolver", "IkStatus"]
