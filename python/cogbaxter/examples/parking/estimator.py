"""N₁: the stochastic node, a Kalman filter over the car's distance to the wall.

Belief ⟨x, σ_x⟩; actions δ ∈ {-0.01, 0, 0.01}; task parameters F₁ (forwards) and B₁
(backwards); observations camera-laser pairs. Policies π_F, π_B, π_S move forwards, backwards
or stop whatever the belief; λ₁ maps {F₁}, {B₁}, {} to them.

The observation update fuses the prediction with the two readings by inverse-variance
weighting. The paper prints the right mean but a wrong standard deviation,
σ' = σ_c²σ_l²σ_x² / (σ_c² + σ_l² + σ_x²), which is not even a length; the fused variance of
independent Gaussians is 1/σ'² = 1/σ_x² + 1/σ_c² + 1/σ_l², used here.
"""

from __future__ import annotations

from cogbaxter.examples.parking.world import MOVES, CameraLaser, Gaussian
from cogbaxter.hierarchy import (
    CognitiveLanguage,
    CognitiveNode,
    FiniteSet,
    LanguageError,
    OfType,
    Policy,
)

FORWARDS, BACKWARDS = "F1", "B1"

PI_F = Policy("π_F", lambda s: frozenset({0.01}))
PI_B = Policy("π_B", lambda s: frozenset({-0.01}))
PI_S = Policy("π_S", lambda s: frozenset({0.0}))

E = OfType(Gaussian, lambda g: g.mean >= 0.0, "E = {⟨x, σ⟩ | x ≥ 0}")
"""The paper's set of position estimates (its σ is unconstrained)."""


def fuse(prior: Gaussian, observation: CameraLaser) -> Gaussian:
    """τ₁ for one observation: the inverse-variance fusion of three independent Gaussians."""
    weights = [1.0 / g.std**2 for g in (prior, observation.camera, observation.laser)]
    means = (prior.mean, observation.camera.mean, observation.laser.mean)
    total = sum(weights)
    return Gaussian(sum(w * m for w, m in zip(weights, means, strict=True)) / total, total**-0.5)


def observation_update(observations: frozenset[CameraLaser], belief: Gaussian) -> Gaussian:
    """τ₁(O, s): fuses every observation in O (none leaves the belief as it is)."""
    for observation in sorted(observations):
        belief = fuse(belief, observation)
    return belief


def select_policy(task_parameters: frozenset[str]) -> Policy:
    """λ₁: {F₁} ↦ π_F, {B₁} ↦ π_B, {} ↦ π_S (other sets are outside λ₁'s definition)."""
    if not task_parameters:
        return PI_S
    if task_parameters == {FORWARDS}:
        return PI_F
    if task_parameters == {BACKWARDS}:
        return PI_B
    raise LanguageError(f"N₁: λ₁ is undefined for {sorted(task_parameters)}")


ESTIMATOR = "estimator"
"""N₁'s name in the parking hierarchy."""


def estimator_node(initial: Gaussian, growth: float, name: str = ESTIMATOR) -> CognitiveNode:
    """N₁ with initial belief ``initial`` and σ growing by ``growth`` per step.

    The action update is the paper's γ₁({δ}, ⟨x, σ⟩) = ⟨x + δ, σ + v⟩ with v = ``growth``,
    except that the prediction never goes behind the wall (x stays in E).
    """

    def predict(actions: frozenset[float], belief: Gaussian) -> Gaussian:
        (delta,) = actions
        return Gaussian(max(belief.mean + delta, 0.0), belief.std + growth)

    return CognitiveNode(
        name=name,
        language=CognitiveLanguage(
            belief_states=E,
            actions=FiniteSet(MOVES),
            task_parameters=FiniteSet({FORWARDS, BACKWARDS}),
            observations=OfType(CameraLaser),
        ),
        initial_belief=initial,
        initial_policy=PI_S,
        policies=(PI_F, PI_B, PI_S),
        select_policy=select_policy,
        observation_update=observation_update,
        action_update=predict,
    )
