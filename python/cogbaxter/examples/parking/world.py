"""N₀: the simulated car on a line, with a wall behind it.

The car's state is its true rear-to-wall distance and the step count. It moves by the
actuator setting δ ∈ {-0.01, 0, +0.01} m each step; a move is perturbed by Gaussian process
noise, the wall stops the car at 0, and a stopped car (δ = 0) stands still. Its camera and
laser report the distance with independent Gaussian noise; readings are never negative.

Randomness is a pure function of (seed, step, stream), so the world's state is an immutable
value and the same seed replays the same run.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from cogbaxter.hierarchy import (
    CognitiveLanguage,
    CognitiveNode,
    FiniteSet,
    LanguageError,
    OfType,
    Policy,
)

MOVES = (-0.01, 0.0, 0.01)
"""The actuator settings, metres per step: backwards (towards the wall), stop, forwards."""


class Gaussian(NamedTuple):
    """A distance estimate ⟨x, σ_x⟩: the mean and standard deviation, metres."""

    mean: float
    std: float


class CameraLaser(NamedTuple):
    """One observation ⟨c, l⟩ of N₁: a camera and a laser distance reading."""

    camera: Gaussian
    laser: Gaussian


@dataclass(frozen=True)
class CarSensors:
    """The car's sensor and motion noise.

    Attributes:
        camera_std: σ of the camera's distance reading, metres.
        laser_std: σ of the laser's distance reading, metres.
        move_std: σ of the process noise added to every non-zero move, metres.
        seed: seeds every random draw of the run.
    """

    camera_std: float = 0.02
    laser_std: float = 0.005
    move_std: float = 0.001
    seed: int = 0


class CarState(NamedTuple):
    """N₀'s state: the true rear-to-wall distance (m) and the number of steps taken."""

    position: float
    step: int


_CAMERA, _LASER, _MOTION = 0, 1, 2


def _normal(sensors: CarSensors, step: int, stream: int) -> float:
    return float(np.random.default_rng((sensors.seed, step, stream)).standard_normal())


def sense(sensors: CarSensors, state: CarState) -> CameraLaser:
    """The camera and laser readings the car's sensors give in ``state``."""
    camera = state.position + sensors.camera_std * _normal(sensors, state.step, _CAMERA)
    laser = state.position + sensors.laser_std * _normal(sensors, state.step, _LASER)
    return CameraLaser(
        Gaussian(max(camera, 0.0), sensors.camera_std), Gaussian(max(laser, 0.0), sensors.laser_std)
    )


def move(sensors: CarSensors, delta: float, state: CarState) -> CarState:
    """The state after one step with actuator setting ``delta``."""
    position = state.position
    if delta != 0.0:
        position += delta + sensors.move_std * _normal(sensors, state.step, _MOTION)
    return CarState(max(position, 0.0), state.step + 1)


WORLD = "world"
"""N₀'s name in the parking hierarchy."""


def car_node(sensors: CarSensors, start: float, name: str = WORLD) -> CognitiveNode:
    """N₀ as a cognitive node.

    Its task parameters are the actuator settings; λ₀ selects the policy that applies the one
    it is given (or stops, given none), and γ₀ advances the world by one step.
    """
    policies = {d: Policy(f"move {d:+.2f}", lambda s, d=d: frozenset({d})) for d in MOVES}

    def select(settings: frozenset[float]) -> Policy:
        if not settings:
            return policies[0.0]
        if len(settings) == 1:
            (delta,) = settings
            return policies[delta]
        raise LanguageError(f"N₀: contradictory actuator settings {sorted(settings)}")

    def advance(actions: frozenset[float], state: CarState) -> CarState:
        (delta,) = actions
        return move(sensors, delta, state)

    return CognitiveNode(
        name=name,
        language=CognitiveLanguage(
            belief_states=OfType(CarState),
            actions=FiniteSet(MOVES),
            task_parameters=FiniteSet(MOVES),
            observations=FiniteSet(()),
        ),
        initial_belief=CarState(start, 0),
        initial_policy=policies[0.0],
        policies=policies.values(),
        select_policy=select,
        observation_update=lambda observations, state: state,
        action_update=advance,
    )
