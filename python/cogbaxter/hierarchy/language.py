"""Cognitive languages (Definition 1): the sets S, A, T and O a node speaks.

The sets may be infinite (Gaussian estimates, camera frames), so a set is represented by its
membership test, a :class:`Domain`, never by enumeration. A node that declares finite sets
(:class:`FiniteSet`) gets every value it produces or receives checked against them; a node
whose sets are :data:`ANYTHING` pays nothing for checks.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Iterator
from dataclasses import dataclass
from typing import Any, Generic, TypeVar

S = TypeVar("S")  # belief states
A = TypeVar("A")  # actions
T = TypeVar("T")  # task parameters
O = TypeVar("O")  # observations  # noqa: E741 (the paper's name)


class Domain:
    """A set given by a membership test.

    Subclasses implement ``__contains__`` and ``__str__`` (used in error messages).
    """

    def __contains__(self, item: object) -> bool:
        raise NotImplementedError

    @property
    def checked(self) -> bool:
        """Whether membership is worth checking; False only for :data:`ANYTHING`."""
        return True

    def outsider(self, values: frozenset[Any]) -> tuple[Any] | None:
        """``(v,)`` for some element v of ``values`` outside the set, or None if all are in."""
        for value in values:
            if value not in self:
                return (value,)
        return None


class _Anything(Domain):
    def __contains__(self, item: object) -> bool:
        return True

    @property
    def checked(self) -> bool:
        return False

    def __str__(self) -> str:
        return "anything"

    def __repr__(self) -> str:
        return "ANYTHING"


ANYTHING: Domain = _Anything()
"""The unconstrained set: every value is a member and nothing is checked."""


class FiniteSet(Domain):
    """A finite set, given by its elements (which must be hashable)."""

    def __init__(self, elements: Iterable[Any]) -> None:
        self.elements: frozenset[Any] = frozenset(elements)

    def __contains__(self, item: object) -> bool:
        try:
            return item in self.elements
        except TypeError:  # unhashable: cannot be an element
            return False

    def __iter__(self) -> Iterator[Any]:
        return iter(self.elements)

    def outsider(self, values: frozenset[Any]) -> tuple[Any] | None:
        # A subset test runs in C; only a failure looks for the culprit.
        return None if values <= self.elements else super().outsider(values)

    def __len__(self) -> int:
        return len(self.elements)

    def __str__(self) -> str:
        return "{" + ", ".join(sorted(map(repr, self.elements))) + "}"

    def __repr__(self) -> str:
        return f"FiniteSet({self})"


class OfType(Domain):
    """The values of a type (or tuple of types) that satisfy an optional predicate.

    Example: the paper's position estimates E, ``OfType(Gaussian, lambda g: g.mean >= 0)``.
    """

    def __init__(
        self,
        kind: type | tuple[type, ...],
        predicate: Callable[[Any], bool] | None = None,
        description: str = "",
    ) -> None:
        self.kind = kind
        self.predicate = predicate
        names = kind.__name__ if isinstance(kind, type) else " | ".join(k.__name__ for k in kind)
        self.description = description or (names + (" (constrained)" if predicate else ""))

    def __contains__(self, item: object) -> bool:
        return isinstance(item, self.kind) and (self.predicate is None or self.predicate(item))

    def outsider(self, values: frozenset[Any]) -> tuple[Any] | None:
        # The membership test inlined: this runs for every checked set in every cycle.
        kind, predicate = self.kind, self.predicate
        for value in values:
            if not isinstance(value, kind) or (predicate is not None and not predicate(value)):
                return (value,)
        return None

    def __str__(self) -> str:
        return self.description

    def __repr__(self) -> str:
        return f"OfType({self.description})"


def as_domain(value: Domain | Iterable[Any]) -> Domain:
    """A :class:`Domain` as is; any other iterable as a :class:`FiniteSet` of its elements."""
    return value if isinstance(value, Domain) else FiniteSet(value)


@dataclass(frozen=True)
class CognitiveLanguage(Generic[S, A, T, O]):
    """A cognitive language L = (S, A, T, O) (Definition 1).

    Attributes:
        belief_states: S, the set of belief states.
        actions: A, the set of actions; a policy returns a subset of A.
        task_parameters: T, the set of task parameters; policy selection takes a subset of T.
        observations: O, the set of observations; the observation update takes a subset of O.

    Each may be given as a :class:`Domain` or as an iterable of its (finitely many) elements.
    """

    belief_states: Domain = ANYTHING
    actions: Domain = ANYTHING
    task_parameters: Domain = ANYTHING
    observations: Domain = ANYTHING

    def __post_init__(self) -> None:
        for name in ("belief_states", "actions", "task_parameters", "observations"):
            object.__setattr__(self, name, as_domain(getattr(self, name)))
        domains = (self.belief_states, self.actions, self.task_parameters, self.observations)
        object.__setattr__(self, "_checked", any(d.checked for d in domains))

    @property
    def checked(self) -> bool:
        """Whether any of the four sets constrains its values (so updates check them)."""
        checked: bool = self._checked  # type: ignore[attr-defined]
        return checked
