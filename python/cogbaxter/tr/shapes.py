"""What goals and terms are made of, as the compiler sees them: conjunctions flattened, the
variables of goals, static (ground) values, data patterns and first-argument index keys.
"""

from __future__ import annotations

from typing import Any

from cogbaxter.tr import tree as t
from cogbaxter.tr.checker import expr_vars, goal_vars
from cogbaxter.tr.symbols import Symbols
from cogbaxter.tr.terms import CONS, NIL, TUPLE, QString, Term, atom, make_list
from cogbaxter.tr.types import AnyType, Builtin, EnumType, RangeType, Type


def flatten(goal: t.Goal | None) -> list[t.Goal]:
    """A goal as a flat list of conjuncts (``exists`` is transparent)."""
    if goal is None:
        return []
    if isinstance(goal, t.Conj):
        return [g for inner in goal.goals for g in flatten(inner)]
    if isinstance(goal, t.Exists):
        return flatten(goal.goal)
    return [goal]


def vars_of_goals(goals: list[t.Goal]) -> list[str]:
    seen: dict[str, None] = {}
    for goal in goals:
        for var in goal_vars(goal):
            seen.setdefault(var.name, None)
    return list(seen)


def expr_var_names(expr: t.Expr) -> list[str]:
    return list(dict.fromkeys(var.name for var in expr_vars(expr)))


def may_be_compound(kind: Type) -> bool:
    resolved = kind
    while hasattr(resolved, "resolve"):
        resolved = resolved.resolve()  # type: ignore[attr-defined]
    if isinstance(resolved, EnumType | RangeType):
        return False
    if isinstance(resolved, Builtin):
        return resolved.name in ("num", "atomic")  # floats are looked up the slow way
    if isinstance(resolved, AnyType):
        return True
    return resolved.finite_values() is None


class NotStaticError(Exception):
    pass


def static_value(expr: t.Expr) -> Term:
    """The value of an expression with no variables and no function calls.

    Raises:
        NotStaticError: otherwise.
    """
    if isinstance(expr, t.Atom):
        return atom(expr.name)
    if isinstance(expr, t.Num):
        return expr.value
    if isinstance(expr, t.Str):
        return QString(expr.value)
    if isinstance(expr, t.Compound):
        return (atom(expr.name), *(static_value(arg) for arg in expr.args))
    if isinstance(expr, t.ListExpr):
        tail = static_value(expr.tail) if expr.tail is not None else NIL
        return make_list([static_value(item) for item in expr.items], tail)
    if isinstance(expr, t.TupleExpr):
        return (TUPLE, *(static_value(item) for item in expr.items))
    raise NotStaticError


def list_as_cons(expr: t.ListExpr) -> t.Expr:
    """The first cell of a list pattern, ``[H,..Rest]``; the rest stays a list, so that a long
    list is matched one cell at a time rather than as one deeply nested term."""
    rest: t.Expr
    if len(expr.items) > 1:
        rest = t.ListExpr(expr.items[1:], expr.tail, expr.pos)
    else:
        rest = expr.tail if expr.tail is not None else t.Atom(NIL, expr.pos)
    return t.Compound(CONS, (expr.items[0], rest), expr.pos)


def index_key(pattern: t.Expr) -> tuple[Any, ...] | None:
    if isinstance(pattern, t.Var):
        return None
    if isinstance(pattern, t.ListExpr):
        return ("f", CONS, 2)
    if isinstance(pattern, t.Compound):
        return ("f", atom(pattern.name), len(pattern.args))
    if isinstance(pattern, t.TupleExpr):
        return ("f", TUPLE, len(pattern.items))
    if isinstance(pattern, t.Atom | t.Num | t.Str):
        value = static_value(pattern)
        return ("c", type(value), value)
    return None


def is_pattern(expr: t.Expr, symbols: Symbols) -> bool:
    """Whether ``expr`` is data (no function calls, no arithmetic)."""
    if isinstance(expr, t.Var | t.Atom | t.Num | t.Str):
        return True
    if isinstance(expr, t.Compound):
        if (expr.name, len(expr.args)) in symbols.functions:
            return False
        return all(is_pattern(arg, symbols) for arg in expr.args)
    if isinstance(expr, t.ListExpr):
        return all(is_pattern(item, symbols) for item in expr.items) and (
            expr.tail is None or is_pattern(expr.tail, symbols)
        )
    if isinstance(expr, t.TupleExpr):
        return all(is_pattern(item, symbols) for item in expr.items)
    return False
