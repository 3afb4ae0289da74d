"""Memoised relations and functions (``mrel``, ``mfun``; reference manual 4.10.2.3).

A call of an ``mrel`` relation whose ``!`` arguments are ground computes *all* the answers
for those arguments (the others replaced by fresh variables) and remembers them; later calls
with the same ``!`` arguments reuse the answers, unified with the call's other arguments. An
``mfun`` function remembers its value for each ground argument tuple. Each entry keeps the
belief-store lookups that computed it: when the beliefs change, the agent drops exactly the
entries that read a changed fact (as QuLog does), and a call that reuses an entry records its
lookups again, so the agent's dependency tracking sees through the memo table. Answers that
read the clock, the task list or the resource state are not remembered.

The table belongs to the agent state (it is copied with it); the machine works on the table
bound for the current evaluation.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from cogbaxter.tr.terms import Term, ground_value, resolve

Continuation = Callable[[], Any]
MemoTable = dict[tuple[Any, ...], tuple[Any, frozenset[Any]]]
"""Remembered answers: (relation or function, inputs) -> (answers or value, lookups)."""
_VOLATILE = frozenset({("$time",), ("$tasks",), ("$resources",)})


class Memo:
    """The memo table of one machine, and the calls compiled code makes into it.

    Args:
        ns: the machine's namespace (``DA`` there is the current dependency recorder).
        trail: the machine's trail.
        unify: the machine's unification function.
    """

    def __init__(
        self, ns: dict[str, Any], trail: list[list[Any]], unify: Callable[[Term, Term], bool]
    ) -> None:
        self.ns = ns
        self.trail = trail
        self.unify = unify
        self.table: MemoTable = {}

    def _record(self, deps: frozenset[Any]) -> None:
        record = self.ns["DA"]
        for dep in deps:
            record(dep)

    def _computing(self, compute: Callable[[], Any]) -> tuple[Any, frozenset[Any]]:
        """Runs ``compute`` with its own dependency recorder; returns its result and reads."""
        deps: set[Any] = set()
        outer = self.ns["DA"]
        self.ns["DA"] = deps.add
        try:
            found = compute()
        finally:
            self.ns["DA"] = outer
        for dep in deps:
            outer(dep)
        return found, frozenset(deps)

    def relation(
        self,
        key: Any,
        implementation: Callable[..., Any],
        bound: tuple[int, ...],
        args: tuple[Term, ...],
        k: Continuation,
    ) -> Any:
        """A call of an mrel relation (its compiled rules are ``implementation``)."""
        inputs = tuple(ground_value(args[i]) for i in bound)
        if None in inputs:
            return implementation(*args, k)
        entry_key = (key, inputs)
        entry = self.table.get(entry_key)
        if entry is None:
            entry = self._solve(entry_key, implementation, bound, inputs, len(args))
        else:
            self._record(entry[1])
        trail = self.trail
        unify = self.unify
        mark = len(trail)
        free = [i for i in range(len(args)) if i not in bound]  # the key fixes the others
        for answer in entry[0]:
            if all(unify(args[i], answer[i]) for i in free):
                found = k()
                if found is not None:
                    return found
            while len(trail) > mark:
                trail.pop()[0] = None
        return None

    def _solve(
        self,
        entry_key: tuple[Any, ...],
        implementation: Callable[..., Any],
        bound: tuple[int, ...],
        inputs: tuple[Term, ...],
        arity: int,
    ) -> tuple[Any, frozenset[Any]]:
        given = dict(zip(bound, inputs, strict=True))
        call = tuple(given.get(i, [None]) for i in range(arity))
        answers: list[tuple[Term, ...]] = []

        def collect() -> None:
            answers.append(tuple(resolve(arg) for arg in call))

        trail = self.trail
        mark = len(trail)

        def compute() -> None:
            try:
                implementation(*call, collect)
            finally:
                while len(trail) > mark:
                    trail.pop()[0] = None

        _, deps = self._computing(compute)
        entry = (tuple(answers), deps)
        if not deps & _VOLATILE:
            self.table[entry_key] = entry
        return entry

    def function(
        self, key: Any, implementation: Callable[..., Term], args: tuple[Term, ...]
    ) -> Term:
        """A call of an mfun function (its compiled rules are ``implementation``)."""
        values = tuple(ground_value(arg) for arg in args)
        if None in values:
            return implementation(*args)
        entry_key = (key, values)
        entry = self.table.get(entry_key)
        if entry is not None:
            self._record(entry[1])
            return entry[0]
        value, deps = self._computing(lambda: implementation(*values))
        if not deps & _VOLATILE:
            self.table[entry_key] = (value, deps)
        return value
