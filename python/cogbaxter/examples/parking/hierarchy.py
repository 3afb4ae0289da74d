"""The parking hierarchy of Figure 2(b): N₀ → N₁ → N₂, with φ₀₁, ψ₁₀, φ₁₂ and ψ₂₁.

φ₁₂ abstracts the estimate's mean. The paper leaves its boundaries open (x < 0.2 and
0.2 < x ≤ 0.3); here x = 0.2 counts as on target, so on_target is exactly the closed interval
[0.2, 0.3] the task asks for.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from cogbaxter.examples.parking import estimator, symbolic
from cogbaxter.examples.parking.estimator import ESTIMATOR, estimator_node
from cogbaxter.examples.parking.symbolic import SYMBOLIC, symbolic_node
from cogbaxter.examples.parking.world import (
    WORLD,
    CarSensors,
    CarState,
    Gaussian,
    car_node,
    sense,
)
from cogbaxter.hierarchy import CognitiveHierarchy, Connection, LanguageError

TARGET = (0.2, 0.3)
"""The parking interval, metres from the wall."""


def classify(distance: float) -> str:
    """The symbolic state φ₁₂ gives an estimated distance (see the module docstring)."""
    low, high = TARGET
    if distance < low:
        return symbolic.TOO_CLOSE
    if distance <= high:
        return symbolic.ON_TARGET
    return symbolic.TOO_FAR


_COMMANDS = {
    frozenset(): frozenset(),
    frozenset({symbolic.FORWARDS}): frozenset({estimator.FORWARDS}),
    frozenset({symbolic.BACKWARDS}): frozenset({estimator.BACKWARDS}),
}


def psi_21(actions: frozenset[str]) -> frozenset[str]:
    """ψ₂₁: {F₂} ↦ {F₁}, {B₂} ↦ {B₁}, {} ↦ {}."""
    try:
        return _COMMANDS[actions]
    except KeyError:
        raise LanguageError(f"ψ₂₁ is undefined for {sorted(actions)}") from None


@dataclass(frozen=True)
class ParkingSettings:
    """Everything that defines a parking run.

    Attributes:
        start: the car's true initial distance from the wall, metres.
        sensors: sensor and motion noise, and the seed.
        initial_belief: N₁'s s⁰; by default ⟨start, 0.1⟩, the paper's "known starting
            position" with σ = 0.1 m.
        growth: v, the increase of N₁'s σ per step.
    """

    start: float = 0.8
    sensors: CarSensors = field(default_factory=CarSensors)
    initial_belief: Gaussian | None = None
    growth: float = 0.002


def parking_hierarchy(settings: ParkingSettings) -> CognitiveHierarchy:
    """The cognitive hierarchy H = ({N₀, N₁, N₂}, N₀, F) of the parking example."""
    sensors = settings.sensors
    initial = settings.initial_belief or Gaussian(settings.start, 0.1)

    def phi_01(state: CarState) -> frozenset:
        return frozenset({sense(sensors, state)})

    def phi_12(belief: Gaussian) -> frozenset[str]:
        return frozenset({classify(belief.mean)})

    world = car_node(sensors, settings.start)
    return CognitiveHierarchy(
        [world, estimator_node(initial, settings.growth), symbolic_node()],
        world,
        [
            Connection(WORLD, ESTIMATOR, phi_01, frozenset),  # ψ₁₀: {δ} ↦ {δ}
            Connection(ESTIMATOR, SYMBOLIC, phi_12, psi_21),
        ],
    )
