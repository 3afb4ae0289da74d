"""Inverse kinematics through the Python API: round trips, statuses with reasons, determinism,
the top-down grasp and its yaw symmetry.

Mirrors tests/cpp/kinematics/test_ik.cc.
"""

import dataclasses
import math
import threading

import numpy as np
import pytest
from cogbaxter._core import kinematics as _kin

from cogbaxter import kinematics
from cogbaxter.kinematics import IkOptions, IkSolver, IkStatus

DETERMINISTIC = IkOptions(timeout=math.inf, max_attempts=500)


def pose_error(X, X_target):
    """Max-abs component of the (position, rotation vector) error, the solver's criterion."""
    dp = X_target[:3, 3] - X[:3, 3]
    dR = X_target[:3, :3] @ X[:3, :3].T
    angle = math.acos(np.clip((np.trace(dR) - 1) / 2, -1, 1))
    axis = np.array([dR[2, 1] - dR[1, 2], dR[0, 2] - dR[2, 0], dR[1, 0] - dR[0, 1]])
    rotation = axis / (2 * math.sin(angle)) * angle if angle > 1e-12 else axis / 2
    return max(np.abs(dp).max(), np.abs(rotation).max())


@pytest.mark.parametrize("arm", kinematics.ARMS)
def test_round_trips_over_random_reachable_poses(arm):
    chain = kinematics.baxter_chain(arm)
    solver = IkSolver(chain)
    rng = np.random.default_rng(42)
    for _ in range(200):
        X = chain.fk(rng.uniform(chain.lower, chain.upper))
        result = solver.solve(X, chain.mid_configuration(), DETERMINISTIC)
        assert result.ok, result.message
        assert result.status is IkStatus.SUCCESS
        assert np.all(result.q >= chain.lower) and np.all(result.q <= chain.upper)
        assert pose_error(chain.fk(result.q), X) < 1e-5
        assert result.position_error < 2e-5
        assert result.attempts >= 1
        assert result.message == ""
        np.testing.assert_array_equal(result.X_BaseTarget, X)


def test_python_defaults_are_the_compiled_ones():
    compiled = _kin.IkOptions()
    for name in ("tolerance", "timeout", "max_attempts", "random_seed"):
        assert getattr(IkOptions(), name) == getattr(compiled, name), name
    chain = kinematics.baxter_chain("left")
    X = chain.fk(np.random.default_rng(5).uniform(chain.lower, chain.upper))
    result = IkSolver(chain).solve(X, chain.mid_configuration())
    assert result.status is IkStatus.SUCCESS, result.message


def test_the_attempt_budget_is_spent_exactly_when_no_answer_settles_it():
    # s0 = 2.5 rad is past the shoulder's limit: the limit-free attempts find it, and the
    # search keeps looking for a configuration within the limits until the budget is spent.
    shoulder = kinematics.baxter_chain("left", tip="upper_shoulder")
    X = shoulder.fk([2.5])
    solver = IkSolver(shoulder)
    for budget, status in (
        (1, IkStatus.TIMEOUT),
        (5, IkStatus.TIMEOUT),
        (12, IkStatus.JOINT_LIMITS),
        (40, IkStatus.JOINT_LIMITS),
    ):
        result = solver.solve(X, [0.0], IkOptions(timeout=math.inf, max_attempts=budget))
        assert (result.status, result.attempts) == (status, budget), result.message
    # A tolerance no configuration attains: every attempt stalls near the target, so nothing
    # but the budget ends the search.
    arm = kinematics.baxter_chain("right")
    X = arm.fk(np.random.default_rng(3).uniform(arm.lower, arm.upper))
    options = IkOptions(tolerance=1e-300, timeout=math.inf, max_attempts=25)
    result = IkSolver(arm).solve(X, arm.mid_configuration(), options)
    assert (result.status, result.attempts) == (IkStatus.TIMEOUT, 25)
    assert "attempt budget (25 attempts" in result.message


def test_a_solve_without_any_budget_is_refused():
    # This once ran for ever on the pose above (and on any pose no attempt attains), with the
    # GIL released and Ctrl-C unheard.
    with pytest.raises(ValueError, match=r"options\.timeout = inf with options\.max_attempts = 0"):
        IkOptions(timeout=math.inf, max_attempts=0)
    with pytest.raises(ValueError, match="max_attempts: expected fewer than 2\\*\\*31"):
        IkOptions(timeout=math.inf, max_attempts=2**31)
    with pytest.raises(TypeError, match="max_attempts: expected an integer, got float"):
        IkOptions(max_attempts=math.inf)
    with pytest.raises(TypeError, match="timeout: expected a real number, got str"):
        IkOptions(timeout="1")


def test_same_random_seed_same_answer():
    chain = kinematics.baxter_chain("left")
    rng = np.random.default_rng(7)
    targets = [chain.fk(rng.uniform(chain.lower, chain.upper)) for _ in range(30)]
    options = IkOptions(timeout=math.inf, max_attempts=500, random_seed=99)
    first = [IkSolver(chain).solve(X, chain.mid_configuration(), options) for X in targets]
    solver = IkSolver(chain)
    again = [solver.solve(X, chain.mid_configuration(), options) for X in targets]
    for a, b in zip(first, again, strict=True):
        np.testing.assert_array_equal(a.q, b.q)
        assert (a.attempts, a.iterations) == (b.attempts, b.iterations)


def test_nearby_target_from_a_nearby_seed_stays_near():
    chain = kinematics.baxter_chain("left")
    solver = IkSolver(chain)
    rng = np.random.default_rng(11)
    near = 0
    for _ in range(100):
        q_true = 0.8 * rng.uniform(chain.lower, chain.upper) + 0.2 * chain.mid_configuration()
        seed = q_true + rng.normal(0, 0.05, 7)
        result = solver.solve(chain.fk(q_true), seed, DETERMINISTIC)
        assert result.ok
        near += np.linalg.norm(result.q - q_true) < 0.3
    assert near >= 95


def test_unreachable_target_fails_fast_with_the_reason():
    chain = kinematics.baxter_chain("left")
    X = np.eye(4)
    X[:3, 3] = [2.0, 1.0, 0.5]
    result = IkSolver(chain).solve(X, chain.mid_configuration())
    assert result.status is IkStatus.UNREACHABLE
    assert not result.ok
    assert "beyond the chain's reach" in result.message
    assert result.attempts == 0  # ruled out before any attempt


def test_target_blocked_by_the_limits_says_so():
    shoulder = kinematics.baxter_chain("left", tip="upper_shoulder")
    X = shoulder.fk([2.5])
    # An attempt budget rather than a time one, so that a loaded machine cannot turn the
    # verdict into a timeout (the limit-free attempt that finds 2.5 rad is the sixth).
    result = IkSolver(shoulder).solve(X, [0.0], IkOptions(timeout=math.inf, max_attempts=12))
    assert result.status is IkStatus.JOINT_LIMITS
    assert "left_s0 = 2.5" in result.message
    assert result.q[0] == pytest.approx(shoulder.upper[0])


def test_exhausted_time_is_a_timeout():
    chain = kinematics.baxter_chain("right")
    X = chain.fk(np.random.default_rng(3).uniform(chain.lower, chain.upper))
    result = IkSolver(chain).solve(X, chain.mid_configuration(), IkOptions(timeout=1e-7))
    assert result.status is IkStatus.TIMEOUT
    assert "time budget" in result.message
    assert np.all(result.q >= chain.lower) and np.all(result.q <= chain.upper)


def test_top_down_grasp_points_down_at_the_yaw():
    chain = kinematics.baxter_chain("left")
    solver = IkSolver(chain)
    yaw = 0.4
    result = solver.solve_top_down([0.55, 0.6, -0.13], yaw, chain.mid_configuration())
    assert result.ok, result.message
    X = chain.fk(result.q)
    np.testing.assert_allclose(X[:3, 2], [0, 0, -1], atol=2e-5)
    np.testing.assert_allclose(X[:3, 0], [math.cos(yaw), math.sin(yaw), 0], atol=2e-5)
    np.testing.assert_allclose(X[:3, 3], [0.55, 0.6, -0.13], atol=1e-5)
    np.testing.assert_array_equal(
        result.X_BaseTarget, IkSolver.top_down_pose([0.55, 0.6, -0.13], yaw)
    )


def test_cube_symmetry_returns_the_yaw_nearest_the_seed():
    chain = kinematics.baxter_chain("right")
    solver = IkSolver(chain)
    p = [0.6, -0.4, -0.08]
    seed = solver.solve_top_down([0.6, -0.4, 0.1], 0.1, chain.mid_configuration()).q
    singles = [
        solver.solve_top_down(p, 0.1 + i * math.pi / 2, seed, options=DETERMINISTIC)
        for i in range(4)
    ]
    nearest = min(np.linalg.norm(r.q - seed) for r in singles if r.ok)
    result = solver.solve_top_down(
        p, 0.1 + math.pi / 2, seed, yaw_symmetry=4, options=DETERMINISTIC
    )
    assert result.ok
    assert np.linalg.norm(result.q - seed) == pytest.approx(nearest, abs=1e-9)
    R = result.X_BaseTarget[:3, :3]
    chosen = math.atan2(R[1, 0], R[0, 0])
    assert math.remainder(chosen - 0.1, math.pi / 2) == pytest.approx(0.0, abs=1e-9)


def test_results_and_options_are_frozen_values():
    result = IkSolver(kinematics.baxter_chain("left")).solve(np.eye(4), np.zeros(7))
    with pytest.raises(dataclasses.FrozenInstanceError):
        result.q = None
    with pytest.raises(dataclasses.FrozenInstanceError):
        IkOptions().timeout = 1.0
    assert {s.value for s in IkStatus} == {"success", "unreachable", "joint_limits", "timeout"}


def test_one_solver_shared_by_threads_gives_correct_answers():
    chain = kinematics.baxter_chain("left")
    solver = IkSolver(chain)
    rng = np.random.default_rng(17)
    targets = [chain.fk(rng.uniform(chain.lower, chain.upper)) for _ in range(40)]
    errors = []

    def work(offset):
        for X in targets[offset::2]:
            r = solver.solve(X, chain.mid_configuration(), DETERMINISTIC)
            if not r.ok or pose_error(chain.fk(r.q), X) >= 1e-5:
                errors.append(r.message or "wrong pose")

    threads = [threading.Thread(target=work, args=(i,)) for i in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert errors == []
