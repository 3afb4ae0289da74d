"""What compiled TeleoR code calls at run time: unification, arithmetic, built-in functions.

Compiled predicates use success continuations (see :mod:`cogbaxter.tr.compiler`); every
binding they make is pushed on one trail, a list of variable cells, and undone by the
nearest choice point. The helpers here follow the same conventions.
"""

from __future__ import annotations

import math
import sys
import threading
from collections.abc import Callable, Iterator
from contextlib import contextmanager

from cogbaxter.errors import CogbaxterError
from cogbaxter.tr.terms import (
    CONS,
    NIL,
    QString,
    Term,
    deref,
    format_term,
    list_items,
    make_list,
    resolve,
)

RECURSION_LIMIT = 20_000
"""Compiled relations nest a Python call per pending goal, so deep recursion needs a higher
limit than CPython's default. Since CPython 3.11 pure-Python calls do not consume the C stack,
but comparing two terms does (a list nests one level per element), and with an 8 MB stack
that overflows somewhere past 30,000 levels: the limit stays well below."""


_limit_lock = threading.Lock()
_limit_users = 0
_limit_before = 0


@contextmanager
def deep_recursion() -> Iterator[None]:
    """Raises Python's recursion limit to :data:`RECURSION_LIMIT` while compiled code runs.

    The limit is the process's, so it is restored only when the last user (of any thread)
    leaves: the rest of the program (the parser included) keeps CPython's own limit.
    """
    global _limit_users, _limit_before  # noqa: PLW0603 - one process-wide setting
    with _limit_lock:
        if _limit_users == 0:
            _limit_before = sys.getrecursionlimit()
            if _limit_before < RECURSION_LIMIT:
                sys.setrecursionlimit(RECURSION_LIMIT)
        _limit_users += 1
    try:
        yield
    finally:
        with _limit_lock:
            _limit_users -= 1
            if _limit_users == 0 and sys.getrecursionlimit() == RECURSION_LIMIT:
                sys.setrecursionlimit(_limit_before)


TAIL_CALL_LIMIT = 1_000_000
"""How many times in a row a relation may call itself as its last goal. Such calls loop
instead of nesting (so they never meet the recursion limit); the bound makes a relation
that calls itself for ever, like ``r(X) <= r(X)``, end with an error."""


STOP = ("$stop",)
"""What a barrier's continuation returns to stop the search at its first solution."""


def stop_continuation() -> tuple[str]:
    """The continuation of a barrier (guard, ``not``, ``once``, ``::``): stop at once."""
    return STOP


class EvalError(CogbaxterError):
    """A run-time error in a guard, function or action: the QuLog exception it stands for.

    Attributes:
        term: the QuLog exception term, e.g. ``no_matching_function_rule(f(a))``.
    """

    def __init__(self, message: str, term: Term) -> None:
        super().__init__(message)
        self.term = term


def no_matching_function_rule(name: str, args: tuple[Term, ...]) -> EvalError:
    """The error raised when no rule of function ``name`` applies to ``args``."""
    call = format_term((name, *[resolve(arg) for arg in args]))
    return EvalError(
        f"no matching rule for function call {call}", ("no_matching_function_rule", QString(call))
    )


def endless_recursion(name: str, arity: int) -> EvalError:
    """The error raised when relation ``name/arity`` reaches :data:`TAIL_CALL_LIMIT`."""
    return EvalError(
        f"recursion too deep: {name}/{arity} called itself {TAIL_CALL_LIMIT} times in a row",
        ("recursion_limit", QString(f"{name}/{arity}")),
    )


def instantiation_error(what: str) -> EvalError:
    """The error raised when a value is needed but a variable is unbound."""
    return EvalError(f"{what} is an unbound variable", ("instantiation_error", QString(what)))


def make_unify(trail: list[list[Term]]) -> Callable[[Term, Term], bool]:
    """A general unification function recording bindings on ``trail``."""
    push = trail.append

    def unify(a: Term, b: Term) -> bool:
        while type(a) is list:
            value = a[0]
            if value is None:
                break
            a = value
        while type(b) is list:
            value = b[0]
            if value is None:
                break
            b = value
        if a is b:
            return True
        if type(a) is list:
            a[0] = b
            push(a)
            return True
        if type(b) is list:
            b[0] = a
            push(b)
            return True
        if type(a) is tuple:
            if type(b) is not tuple or len(a) != len(b) or a[0] != b[0]:
                return False
            for index in range(1, len(a)):  # noqa: SIM110 - a generator is slower here
                if not unify(a[index], b[index]):
                    return False
            return True
        return type(a) is type(b) and a == b

    return unify


def identical(a: Term, b: Term) -> bool:
    """``==``: the two terms are identical (variables only to themselves)."""
    a = deref(a)
    b = deref(b)
    if a is b:
        return True
    if type(a) is tuple and type(b) is tuple:
        return (
            len(a) == len(b)
            and a[0] == b[0]
            and all(identical(x, y) for x, y in zip(a[1:], b[1:], strict=True))
        )
    if type(a) is list or type(b) is list:
        return False
    return type(a) is type(b) and a == b


# ---------------------------------------------------------------------------------------------
# Arithmetic


def number(value: Term, where: str = "arithmetic") -> int | float:
    """The number a term stands for (bound variables followed)."""
    value = deref(value)
    kind = type(value)
    if kind is int or kind is float:
        return value
    if kind is list:
        raise instantiation_error(f"argument of {where}")
    raise EvalError(
        f"{where} needs a number, got {format_term(value)}",
        ("arithmetic_function_domain_error", value),
    )


def integer(value: Term, where: str) -> int:
    """The integer a term stands for."""
    found = number(value, where)
    if type(found) is not int:
        raise EvalError(
            f"{where} needs an integer, got {found!r}", ("arithmetic_function_domain_error", found)
        )
    return found


MAX_INT_BITS = 10_000
"""The largest integer arithmetic may produce (about 3,000 digits): a bound on the time and
memory one ``**``, ``*`` or ``<<`` can take, and within what Python will print."""


def _bounded(value: int | float, expression: Callable[[], str]) -> int | float:
    if type(value) is int and value.bit_length() > MAX_INT_BITS:
        raise EvalError(
            f"integer overflow in {expression()}: more than {MAX_INT_BITS} bits",
            ("arithmetic_overflow", QString(expression())),
        )
    return value


def _domain(expression: str) -> EvalError:
    return EvalError(
        f"arithmetic domain error in {expression}",
        ("arithmetic_function_domain_error", QString(expression)),
    )


def add(a: Term, b: Term) -> int | float:
    """``A + B``."""
    return number(a, "+") + number(b, "+")


def sub(a: Term, b: Term) -> int | float:
    """``A - B``."""
    return number(a, "-") - number(b, "-")


def mul(a: Term, b: Term) -> int | float:
    """``A * B``."""
    x = number(a, "*")
    y = number(b, "*")
    return _bounded(x * y, lambda: f"{x} * {y}")


def div(a: Term, b: Term) -> int | float:
    """``A / B``; exact quotients of integers stay integers."""
    x = number(a, "/")
    y = number(b, "/")
    if y == 0:
        raise _domain(f"{x} / {y}")
    if type(x) is int and type(y) is int and x % y == 0:
        return x // y
    return x / y


def intdiv(a: Term, b: Term) -> int:
    """``A // B``, truncating toward zero."""
    x = integer(a, "//")
    y = integer(b, "//")
    if y == 0:
        raise _domain(f"{x} // {y}")
    quotient = abs(x) // abs(y)
    return quotient if (x >= 0) == (y >= 0) else -quotient


def mod(a: Term, b: Term) -> int:
    """``A mod B``, with the sign of B."""
    x = integer(a, "mod")
    y = integer(b, "mod")
    if y == 0:
        raise _domain(f"{x} mod {y}")
    return x % y


def rem(a: Term, b: Term) -> int:
    """``A rem B``, with the sign of A."""
    x = integer(a, "rem")
    y = integer(b, "rem")
    if y == 0:
        raise _domain(f"{x} rem {y}")
    return x - y * intdiv(x, y)


def power(a: Term, b: Term) -> int | float:
    """``A ** B``."""
    x = number(a, "**")
    y = number(b, "**")
    if type(x) is int and type(y) is int:
        if y < 0:
            x = float(x)
        elif (abs(x).bit_length() - 1) * y > MAX_INT_BITS:
            return _bounded(1 << (MAX_INT_BITS + 1), lambda: f"{x} ** {y}")
    try:
        value = x**y
    except (OverflowError, ZeroDivisionError) as exc:
        raise _domain(f"{x} ** {y}") from exc
    if type(value) is complex:  # a negative number to a fractional power
        raise _domain(f"{x} ** {y}")
    return _bounded(value, lambda: f"{x} ** {y}")


def negate(a: Term) -> int | float:
    """``-A``."""
    return -number(a, "-")


def bit_and(a: Term, b: Term) -> int:
    """``A /\\ B``."""
    return integer(a, "/\\") & integer(b, "/\\")


def bit_or(a: Term, b: Term) -> int:
    """``A \\/ B``."""
    return integer(a, "\\/") | integer(b, "\\/")


def shift_left(a: Term, b: Term) -> int:
    """``A << B``."""
    x = integer(a, "<<")
    y = integer(b, "<<")
    if y < 0:
        raise _domain(f"{x} << {y}")
    if x and x.bit_length() + y > MAX_INT_BITS:
        return _bounded(1 << (MAX_INT_BITS + 1), lambda: f"{x} << {y}")  # type: ignore[return-value]
    return x << y


def shift_right(a: Term, b: Term) -> int:
    """``A >> B``."""
    x = integer(a, ">>")
    y = integer(b, ">>")
    if y < 0:
        raise _domain(f"{x} >> {y}")
    return x >> y


def complement(a: Term) -> int:
    """``\\A``."""
    return ~integer(a, "\\")


def length(a: Term) -> int:
    """``#X``: the length of a list or string."""
    value = deref(a)
    if type(value) is QString:
        return len(value.text)
    items = list_items(value)
    if items is None:
        raise EvalError(
            f"# needs a list or string, got {format_term(value)}", ("type_error", QString("#"))
        )
    return len(items)


def concat(a: Term, b: Term) -> Term:
    """``L1 <> L2``: list concatenation."""
    first = list_items(a)
    if first is None:
        raise EvalError(
            f"<> needs lists, got {format_term(resolve(a))}", ("type_error", QString("<>"))
        )
    return make_list(first, deref(b))


def string_concat(a: Term, b: Term) -> QString:
    """``S1 ++ S2``: string concatenation."""
    x = deref(a)
    y = deref(b)
    if type(x) is not QString or type(y) is not QString:
        raise EvalError("++ needs strings", ("type_error", QString("++")))
    return QString(x.text + y.text)


def compare_numbers(op: str, a: Term, b: Term) -> bool:
    """``<``, ``=<``, ``>``, ``>=`` on numbers."""
    x = number(a, op)
    y = number(b, op)
    if op == "<":
        return x < y
    if op == "=<":
        return x <= y
    if op == ">":
        return x > y
    return x >= y


def _math1(name: str, function: Callable[[float], float]) -> Callable[[Term], Term]:
    def apply(value: Term) -> Term:
        x = number(value, name)
        try:
            return function(x)
        except (ValueError, OverflowError) as exc:
            raise _domain(f"{name}({x})") from exc

    apply.__name__ = name
    apply.__doc__ = f"``{name}(X)``."
    return apply


def _min(a: Term, b: Term) -> int | float:
    return min(number(a, "min"), number(b, "min"))


def _max(a: Term, b: Term) -> int | float:
    return max(number(a, "max"), number(b, "max"))


def _atan2(a: Term, b: Term) -> float:
    return math.atan2(number(a, "atan2"), number(b, "atan2"))


def _sum(a: Term) -> int | float:
    items = list_items(a)
    if items is None:
        raise EvalError("sum needs a list of numbers", ("type_error", QString("sum")))
    total: int | float = 0
    for item in items:
        total += number(item, "sum")
    return total


def _prod(a: Term) -> int | float:
    items = list_items(a)
    if items is None:
        raise EvalError("prod needs a list of numbers", ("type_error", QString("prod")))
    total: int | float = 1
    for item in items:
        total = _bounded(total * number(item, "prod"), lambda: "prod")
    return total


BINARY_OPERATORS: dict[str, Callable[[Term, Term], Term]] = {
    "+": add,
    "-": sub,
    "*": mul,
    "/": div,
    "//": intdiv,
    "mod": mod,
    "rem": rem,
    "**": power,
    "/\\": bit_and,
    "\\/": bit_or,
    "<<": shift_left,
    ">>": shift_right,
    "<>": concat,
    "++": string_concat,
}
UNARY_OPERATORS: dict[str, Callable[[Term], Term]] = {
    "-": negate,
    "\\": complement,
    "#": length,
}

# Built-in functions by (name, arity), callable with run-time terms.
BUILTIN_FUNCTIONS: dict[tuple[str, int], Callable[..., Term]] = {
    ("abs", 1): _math1("abs", abs),
    ("sqrt", 1): _math1("sqrt", math.sqrt),
    ("round", 1): lambda x: round(number(x, "round")),
    ("floor", 1): lambda x: math.floor(number(x, "floor")),
    ("ceiling", 1): lambda x: math.ceil(number(x, "ceiling")),
    ("sin", 1): _math1("sin", math.sin),
    ("cos", 1): _math1("cos", math.cos),
    ("tan", 1): _math1("tan", math.tan),
    ("asin", 1): _math1("asin", math.asin),
    ("acos", 1): _math1("acos", math.acos),
    ("atan", 1): _math1("atan", math.atan),
    ("atan2", 2): _atan2,
    ("pi", 0): lambda: math.pi,
    ("e", 0): lambda: math.e,
    ("min", 2): _min,
    ("max", 2): _max,
    ("sum", 1): _sum,
    ("prod", 1): _prod,
    ("mod", 2): mod,
}


def ground_or_fail(term: Term) -> Term:
    """The resolved ``term``; raises if it still contains an unbound variable."""
    value = resolve(term)
    if _has_var(value):
        raise instantiation_error(f"a part of {format_term(value)}")
    return value


def _has_var(term: Term) -> bool:
    if type(term) is list:
        return True
    if type(term) is tuple:
        return any(_has_var(arg) for arg in term[1:])
    return False


def list_cell(term: Term, where: str) -> Term:
    """A complete list's first cell (or NIL), bindings followed; raises for non-lists."""
    value = deref(term)
    if (value is NIL or (type(value) is tuple and value[0] is CONS)) and (
        list_items(value) is not None
    ):
        return value
    raise EvalError(
        f"{where} needs a complete list, got {format_term(resolve(term))}",
        ("type_error", QString(where)),
    )


def list_of(term: Term, where: str) -> list[Term]:
    """The elements of a complete list (raises for anything else)."""
    items = list_items(term)
    if items is None:
        raise EvalError(
            f"{where} needs a complete list, got {format_term(resolve(term))}",
            ("type_error", QString(where)),
        )
    return items


__all__ = [
    "BINARY_OPERATORS",
    "BUILTIN_FUNCTIONS",
    "CONS",
    "NIL",
    "STOP",
    "UNARY_OPERATORS",
    "EvalError",
    "compare_numbers",
    "ground_or_fail",
    "identical",
    "list_of",
    "make_unify",
    "no_matching_function_rule",
    "number",
    "stop_continuation",
]
