"""Cognitive nodes (Definition 1): N = (L, Π, λ, τ, γ, s⁰, π⁰).

A node is a specification: its functions and initial values never change. What changes from
cycle to cycle (belief, policy, actions) lives in an :class:`~cogbaxter.hierarchy.ActiveNode`.
The functions must be pure: everything a node remembers between cycles is in its belief state.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from typing import Any, Generic, TypeVar

from cogbaxter.hierarchy.errors import LanguageError
from cogbaxter.hierarchy.language import ANYTHING, A, CognitiveLanguage, Domain, O, S, T

P = TypeVar("P")  # the parameter of a policy family


@dataclass(frozen=True, eq=False)
class Policy(Generic[S, A]):
    """A policy π: S → 2^A, with a name for traces.

    A policy made on its own compares by identity: two such policies with the same name are
    different policies. A member π_θ of a :class:`PolicyFamily` equals every other π_θ of that
    family with an equal parameter θ.

    Attributes:
        name: shown in traces and error messages.
        act: maps a belief state to the set of actions to take.
        family: the family the policy belongs to, if any.
        parameter: θ, for a member of a family.
    """

    name: str
    act: Callable[[S], frozenset[A]]
    family: PolicyFamily[Any, S, A] | None = field(default=None, repr=False)
    parameter: Any = field(default=None, repr=False)

    def __call__(self, belief: S) -> frozenset[A]:
        return self.act(belief)

    def __eq__(self, other: object) -> bool:
        if self is other:
            return True
        if not isinstance(other, Policy) or self.family is None:
            return False
        return self.family is other.family and self.parameter == other.parameter

    def __hash__(self) -> int:
        return id(self) if self.family is None else hash((id(self.family), self.parameter))

    def __repr__(self) -> str:
        return f"Policy({self.name!r})"


class PolicyFamily(Domain, Generic[P, S, A]):
    """A set of policies indexed by a parameter: Π = {π_θ | θ ∈ Θ}, π_θ(s) = act(θ, s).

    For a node whose policy depends on a task parameter drawn from a large or infinite set
    (a goal pose, the towers asked for), where Π cannot be listed. ``family(θ)`` is π_θ; the
    family is a :class:`Domain`, so it can stand for Π in :class:`CognitiveNode`.

    When the node's action update needs θ (to advance the progress the policy makes towards
    it), let π_θ include θ in its actions, as an action that only the node itself reads; the
    task parameter functions of the connections below leave it out.

    Args:
        name: the family's name; a member is shown as ``name(label(θ))``.
        act: computes π_θ(s) from θ and s.
        parameters: Θ; a parameter outside it is a :class:`LanguageError`.
        label: how θ is shown (default ``repr``).
    """

    def __init__(
        self,
        name: str,
        act: Callable[[P, S], frozenset[A]],
        parameters: Domain = ANYTHING,
        label: Callable[[P], str] = repr,
    ) -> None:
        self.name = name
        self.act = act
        self.parameters = parameters
        self.label = label

    def __call__(self, parameter: P) -> Policy[S, A]:
        """π_θ for θ = ``parameter``.

        Raises:
            LanguageError: if θ is not in the family's parameter set.
        """
        if self.parameters.checked and parameter not in self.parameters:
            raise LanguageError(
                f"policy family {self.name!r}: {parameter!r} is not in its parameters "
                f"{self.parameters}"
            )
        act = self.act
        return Policy(
            f"{self.name}({self.label(parameter)})",
            lambda belief: act(parameter, belief),
            self,
            parameter,
        )

    def __contains__(self, item: object) -> bool:
        return isinstance(item, Policy) and item.family is self

    def __str__(self) -> str:
        return f"{{{self.name}(θ) | θ ∈ {self.parameters}}}"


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
        policies: Π: the policies, listed (``initial_policy`` is added if missing; defaults
            to {π⁰}), or a :class:`Domain` of them such as a :class:`PolicyFamily`, which
            must then contain π⁰.
        select_policy: λ: 2^T → Π with λ({}) = π⁰; defaults to the constant π⁰.

    Raises:
        LanguageError: if s⁰ ∉ S, π⁰ ∉ Π, λ({}) ≠ π⁰, or λ({}) fails.
    """

    name: str
    language: CognitiveLanguage[S, A, T, O] = field(default_factory=CognitiveLanguage)
    initial_belief: S
    initial_policy: Policy[S, A]
    observation_update: Callable[[frozenset[O], S], S]
    action_update: Callable[[frozenset[A], S], S] = keep_belief
    policies: Iterable[Policy[S, A]] | Domain = ()
    select_policy: Callable[[frozenset[T]], Policy[S, A]] | None = None

    def __post_init__(self) -> None:
        if isinstance(self.policies, Domain):
            if self.initial_policy not in self.policies:
                raise LanguageError(
                    f"node {self.name!r}: the initial policy {self.initial_policy!r} is not "
                    f"in Π = {self.policies}"
                )
        else:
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
        if selected != self.initial_policy:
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
        self.check_policy(policy, task_parameters)
        return policy

    def check_policy(self, policy: Policy[S, A], task_parameters: frozenset[T]) -> None:
        """Checks that ``policy``, selected for ``task_parameters``, is one of Π.

        Raises:
            LanguageError: if it is not one of the node's policies.
        """
        if policy not in self.policies:  # type: ignore[operator]
            raise LanguageError(
                f"node {self.name!r}: policy selection returned {policy!r} for task "
                f"parameters {set(task_parameters)!r}, which is not one of its policies"
            )

    def __repr__(self) -> str:
        return f"CognitiveNode({self.name!r})"
