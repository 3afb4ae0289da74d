"""The machine: the namespace compiled TeleoR code runs in, and its run-time context.

Generated functions are executed in one namespace. Besides them it holds the constants
they use, the helpers of :mod:`cogbaxter.tr.runtime`, the trail, and what each evaluation
binds: the belief store, the recorder of belief lookups, the clock, the scheduler view and
the memo table (see :meth:`Machine.bind`). The relations implemented in Python (``in``, list
splits ``=?``, task and resource introspection) follow the compiled relations' calling
convention: ``f(args..., k)`` calls ``k`` once per solution and returns None when there are
no more, or passes on what ``k`` returned to stop.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

from cogbaxter.tr import runtime
from cogbaxter.tr.beliefs import RelationFacts
from cogbaxter.tr.memo import Memo, MemoTable
from cogbaxter.tr.symbols import Key
from cogbaxter.tr.terms import (
    CONS,
    NIL,
    TUPLE,
    Term,
    deref,
    is_ground,
    make_list,
    order_key,
    resolve,
)


class Machine:
    """A compiled program's code and the context it runs in.

    The generated functions live in one namespace; before running a query the caller binds
    the belief store, a dependency recorder, the clock and the scheduler view with
    :meth:`bind`. A machine runs one query at a time.
    """

    def __init__(self) -> None:
        self.trail: list[list[Any]] = []
        self.ns: dict[str, Any] = {}
        self.source = ""
        self.relation_ids: dict[Key, int] = {}
        self.relation_arities: list[int] = []
        self._setup()
        self.memo = Memo(self.ns, self.trail, self.ns["unify"])
        self.ns["MEMO"] = self.memo

    def _setup(self) -> None:
        ns = self.ns
        trail = self.trail
        ns.update(
            TR=trail,
            TP=trail.append,
            unify=runtime.make_unify(trail),
            NIL=NIL,
            CONS=CONS,
            TUPLE=TUPLE,
            STOP=runtime.STOP,
            STOPK=runtime.stop_continuation,
            EMPTYK=tuple,
            resolve=resolve,
            deref=deref,
            IS_GROUND=is_ground,
            identical=runtime.identical,
            NUM=runtime.number,
            ORDER=order_key,
            make_list=make_list,
            list_of=runtime.list_of,
            nomatch=runtime.no_matching_function_rule,
            EvalError=runtime.EvalError,
            EMPTY=(),
            BSP=[],
            DA=set().add,
            SCHED=None,
            NOW=lambda: 0.0,
            GENERIC=self._generic_lookup,
            TAIL=range(runtime.TAIL_CALL_LIMIT),
            endless=runtime.endless_recursion,
            math=math,
        )
        for function in [*runtime.BINARY_OPERATORS.values(), *runtime.UNARY_OPERATORS.values()]:
            ns[f"OP_{function.__name__}"] = function
        for (name, arity), function in runtime.BUILTIN_FUNCTIONS.items():
            ns[f"BF_{name}_{arity}"] = function
        ns["N_in"] = self._native_in
        ns["N_split"] = self._native_split
        ns["N_task"] = self._native_task
        ns["N_resources"] = self._native_resources
        ns["N_get_active_resources"] = self._native_active
        ns["N_get_waiting_resources"] = self._native_waiting

    def bind(
        self,
        relations: list[RelationFacts],
        record: Callable[[Any], None],
        now: Callable[[], float],
        scheduler: Any,
        memo: MemoTable,
    ) -> None:
        """Sets the belief store, dependency recorder, clock, scheduler view and memo table."""
        ns = self.ns
        ns["BSP"] = relations
        ns["DA"] = record
        ns["NOW"] = now
        ns["SCHED"] = scheduler
        self.memo.table = memo

    # Python-implemented relations, same calling convention as compiled ones.

    def _generic_lookup(
        self, relation: RelationFacts, args: tuple[Term, ...], k: Callable[[], Any]
    ) -> Any:
        unify = self.ns["unify"]
        trail = self.trail
        mark = len(trail)
        for fact in relation.ordered:
            if all(unify(arg, value) for arg, value in zip(args, fact, strict=True)):
                found = k()
                if found is not None:
                    return found
            while len(trail) > mark:
                trail.pop()[0] = None
        return None

    def _each(self, x: Term, items: list[Term], k: Callable[[], Any]) -> Any:
        unify = self.ns["unify"]
        trail = self.trail
        mark = len(trail)
        for item in items:
            if unify(x, item):
                found = k()
                if found is not None:
                    return found
            while len(trail) > mark:
                trail.pop()[0] = None
        return None

    def _native_in(self, x: Term, items: Term, k: Callable[[], Any]) -> Any:
        return self._each(x, runtime.list_of(items, "in"), k)

    def _native_split(
        self, subject: Term, fixed: tuple[int | None, ...], k: Callable[..., Any]
    ) -> Any:
        """Calls ``k(part1, ..., partN)`` for every way of cutting the list into N
        consecutive parts (a part of fixed length only with that length), shortest first
        part first, then shortest second part, ... A part whose fixed length is -1 is
        matched by ``_`` and passed as None instead of being built."""
        tails = [runtime.list_cell(subject, "=?")]
        while tails[-1] is not NIL:
            tails.append(deref(tails[-1][2]))
        items = [deref(cell[1]) for cell in tails[:-1]]
        size = len(items)
        trail = self.trail
        last = len(fixed) - 1
        parts: list[Term] = []

        def cut(index: int, start: int) -> Any:
            if index == last:
                want = fixed[index]
                if want is not None and want >= 0 and want != size - start:
                    return None
                mark = len(trail)
                found = k(*parts, tails[start])
                if found is None:  # a stopped search keeps its bindings
                    while len(trail) > mark:
                        trail.pop()[0] = None
                return found
            want = fixed[index]
            if want is None or want < 0:
                lengths: range | tuple[int, ...] = range(size - start + 1)
            else:
                lengths = (want,) if want <= size - start else ()
            anonymous = want == -1
            for length in lengths:
                parts.append(None if anonymous else make_list(items[start : start + length]))
                found = cut(index + 1, start + length)
                parts.pop()
                if found is not None:
                    return found
            return None

        return cut(0, 0)

    def _pairs(self, a: Term, b: Term, pairs: list[tuple[Term, Term]], k: Callable[[], Any]) -> Any:
        unify = self.ns["unify"]
        trail = self.trail
        mark = len(trail)
        for first, second in pairs:
            if unify(a, first) and unify(b, second):
                found = k()
                if found is not None:
                    return found
            while len(trail) > mark:
                trail.pop()[0] = None
        return None

    def _native_task(self, name: Term, call: Term, k: Callable[[], Any]) -> Any:
        self.ns["DA"](("$tasks",))
        scheduler = self.ns["SCHED"]
        pairs = [] if scheduler is None else scheduler.task_calls()
        return self._pairs(name, call, pairs, k)

    def _native_resources(self, name: Term, resources: Term, k: Callable[[], Any]) -> Any:
        self.ns["DA"](("$resources",))
        scheduler = self.ns["SCHED"]
        pairs = (
            []
            if scheduler is None
            else [(task, make_list(res)) for task, res in scheduler.active_resources()]
        )
        return self._pairs(name, resources, pairs, k)

    def _resource_list(self, entries: list[tuple[str, tuple[Term, ...]]]) -> Term:
        return make_list([("res_", task, make_list(res)) for task, res in entries])

    def _native_active(self, out: Term, k: Callable[[], Any]) -> Any:
        self.ns["DA"](("$resources",))
        scheduler = self.ns["SCHED"]
        value = self._resource_list([] if scheduler is None else scheduler.active_resources())
        return self._each(out, [value], k)

    def _native_waiting(self, out: Term, k: Callable[[], Any]) -> Any:
        self.ns["DA"](("$resources",))
        scheduler = self.ns["SCHED"]
        value = self._resource_list([] if scheduler is None else scheduler.waiting_resources())
        return self._each(out, [value], k)
