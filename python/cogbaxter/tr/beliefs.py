"""The belief store: percept facts and remembered facts, in the order queries see them.

QuLog keeps each dynamic relation's facts in clause order: percepts are added at the front
(``asserta``), ``remember`` adds at the back (``assertz``). A guard's first solution depends on
that order, so the store keeps it: every fact gets a sequence key, negative and decreasing
for front insertions, positive and increasing for back insertions, and a relation's facts
are listed by key. Each relation also keeps, per argument position, the facts grouped by
that argument's value, which is what compiled lookups use.

A fact is stored as the tuple of its (ground) arguments; the relation is identified by a
small integer the compiled program assigns.
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator

from cogbaxter.tr.terms import Term

Fact = tuple[Term, ...]


class RelationFacts:
    """The facts of one relation with their order and indices.

    Attributes:
        arity: the number of arguments.
        keys: fact -> sequence key.
        ordered: the facts in query order (rebuilt by :meth:`refresh`).
        index: per argument position, value -> facts with that value, in query order.
    """

    __slots__ = ("arity", "index", "keys", "ordered", "stale")

    def __init__(self, arity: int) -> None:
        self.arity = arity
        self.keys: dict[Fact, int] = {}
        self.ordered: tuple[Fact, ...] = ()
        self.index: list[dict[Term, tuple[Fact, ...]]] = [{} for _ in range(arity)]
        self.stale = False

    def copy(self) -> RelationFacts:
        """An independent copy (facts are immutable and shared)."""
        other = RelationFacts.__new__(RelationFacts)
        other.arity = self.arity
        other.keys = dict(self.keys)
        other.ordered = self.ordered
        other.index = self.index
        other.stale = self.stale
        return other

    def refresh(self) -> None:
        """Rebuilds the order and the indices after changes."""
        keys = self.keys
        ordered = tuple(sorted(keys, key=keys.__getitem__))
        self.ordered = ordered
        index: list[dict[Term, list[Fact]]] = [{} for _ in range(self.arity)]
        for fact in ordered:
            for position, value in enumerate(fact):
                index[position].setdefault(value, []).append(fact)
        self.index = [
            {value: tuple(facts) for value, facts in by_value.items()} for by_value in index
        ]
        self.stale = False


class Beliefs:
    """The facts of every dynamic relation of a program (percepts and ``dyn`` relations).

    Args:
        arities: the arity of each relation, indexed by relation number.
    """

    __slots__ = ("counter", "relations")

    def __init__(self, arities: Iterable[int]) -> None:
        self.relations = [RelationFacts(arity) for arity in arities]
        self.counter = 0

    def copy(self) -> Beliefs:
        """An independent copy sharing the (immutable) facts."""
        other = Beliefs.__new__(Beliefs)
        other.relations = [relation.copy() for relation in self.relations]
        other.counter = self.counter
        return other

    def contains(self, relation: int, fact: Fact) -> bool:
        """Whether the fact is in the store."""
        return fact in self.relations[relation].keys

    def add(self, relation: int, fact: Fact, front: bool) -> bool:
        """Adds a fact at the front (percepts) or the back (remember) of its relation.

        Returns:
            False if it was already there (nothing changes).
        """
        facts = self.relations[relation]
        if fact in facts.keys:
            return False
        self.counter += 1
        facts.keys[fact] = -self.counter if front else self.counter
        facts.stale = True
        return True

    def remove(self, relation: int, fact: Fact) -> bool:
        """Removes a fact; returns False if it was not there."""
        facts = self.relations[relation]
        if facts.keys.pop(fact, None) is None:
            return False
        facts.stale = True
        return True

    def refresh(self) -> None:
        """Brings every changed relation's order and indices up to date."""
        for facts in self.relations:
            if facts.stale:
                facts.refresh()

    def facts(self, relation: int) -> tuple[Fact, ...]:
        """The facts of a relation in query order."""
        facts = self.relations[relation]
        if facts.stale:
            facts.refresh()
        return facts.ordered

    def all_facts(self) -> Iterator[tuple[int, Fact]]:
        """Every ``(relation, fact)``, relation by relation, in query order."""
        for relation in range(len(self.relations)):
            for fact in self.facts(relation):
                yield relation, fact
