"""Cognitive nodes (Definition 1): N = (L, Π, λ, τ, γ, s⁰, π⁰).

A node is a specification: its functions and initial values never change. What changes from
cycle to cycle (belief, policy, actions) lives in an :class:`~cogbaxter.hierarchy.ActiveNode`.
The functions must be pure: everything a node remembers between cycles is in its belief state.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from typing import Any, Generic

from cogbaxter.hierarchy.errors import LanguageError
from cogbaxter.hierarchy.language import A, CognitiveLanguage, O, S, T


@dataclass(frozen=True, eq=False)
class Policy(Generic[S, A]):
    """A policy π: S → 2^A, with a name for traces.

    Policies compare by identity: two policies with the same name are different policies.

    Attributes:
        name: shown in traces and error messages.
        act: maps a belief state to the set of actions to take.
    """

    name: str
    act: Callable[[S], frozenset[A]]

    def __call__(self, belief: S) -> frozenset[A]:
        return self.act(belief)

    def __repr__(self) -> str:
        return f"Policy({self.name!r})"


def keep_belief(actions: frozenset[Any], belief: S) -> S:
    """The action update γ(a, s) = s of a node whose actions change nothing it believes."""
    return belief


def replace_with_observation(observations: frozenset[S], belief: S) -> S:
    """The observation update τ({x}, s) = x of a node whose observations are beliefs.

    With no observation the belief is kept; more than one is a contradiction.

    Raises:
        LanguageError: if more than one observation arrives.
    """
    if not observations:
        return belief
    if len(observations) > 1:
        raise LanguageError(f"expected one observation, got {sorted(map(repr, observations))}")
    (observation,) = observations
    return observation


@dataclass(frozen=True, eq=False, kw_only=True)
class CognitiveNode(Generic[S, A, T, O]):
    """A cognitive node N = (L, Π, λ, τ, γ, s⁰, π⁰) (Definition 1).

    Attributes:
        name: the node's name in its hierarchy.
        language: L = (S, A, T, O).
        initial_belief: s⁰ ∈ S.
        initial_policy: π⁰ ∈ Π.
        observation_update: τ: 2^O × S → S.
        action_update: γ: 2^A × S → S; defaults to :func:`keep_belief`.
        policies: Π; defaults to {π⁰}. ``initial_policy`` is added if missing.
        select_policy: λ: 2^T → Π with λ({}) = π⁰; defaults to the constant π⁰.

    Raises:
        LanguageError: if s⁰ ∉ S, λ({}) ≠ π⁰, or λ({}) fails.
    """

    name: str
    language: CognitiveLanguage[S, A, T, O] = field(default_factory=CognitiveLanguage)
    initial_belief: S
    initial_policy: Policy[S, A]
    observation_update: Callable[[frozenset[O], S], S]
    action_update: Callable[[frozenset[A], S], S] = keep_belief
    policies: Iterable[Policy[S, A]] = ()
    select_policy: Callable[[frozenset[T]], Policy[S, A]] | None = None

    def __post_init__(self) -> None:
        policies = frozenset(self.policies) | {self.initial_policy}
        object.__setattr__(self, "policies", policies)
        if self.select_policy is None:
            initial = self.initial_policy
            object.__setattr__(self, "select_policy", lambda _task_parameters: initial)
        if self.initial_belief not in self.language.belief_states:
            raise LanguageError(
                f"node {self.name!r}: initial belief {self.initial_belief!r} is not in "
                f"S = {self.language.belief_states}"
            )
        try:
            selected = self.policy_for(frozenset())
        except LanguageError as exc:
            raise LanguageError(f"node {self.name!r}: λ({{}}) must be π⁰: {exc}") from exc
        if selected is not self.initial_policy:
            raise LanguageError(
                f"node {self.name!r}: λ({{}}) selects {selected!r}, but must select the "
                f"initial policy {self.initial_policy!r} (Definition 1)"
            )

    def policy_for(self, task_parameters: frozenset[T]) -> Policy[S, A]:
        """λ(T), checked: the selected policy must be one of Π.

        Raises:
            LanguageError: if λ returns something that is not one of the node's policies.
        """
        assert self.select_policy is not None  # set in __post_init__
        policy = self.select_policy(task_parameters)
        if policy not in self.policies:  # type: ignore[operator]
            raise LanguageError(
                f"node {self.name!r}: policy selection returned {policy!r} for task "
                f"parameters {set(task_parameters)!r}, which is not one of its policies"
            )
        return policy

    def __repr__(self) -> str:
        return f"CognitiveNode({self.name!r})"
