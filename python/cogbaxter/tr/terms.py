"""Run-time terms: the values guards, actions and belief-store facts are made of.

The representation is chosen for the speed of compiled unification, so it uses plain Python
objects rather than classes of its own:

==================  =====================================================================
QuLog               Python
==================  =====================================================================
atom ``a``          ``str`` ``"a"`` (interned, so compiled code may compare with ``is``)
integer, number     ``int``, ``float`` (never ``bool``)
string ``"s"``      :class:`QString`
``f(t1, ..., tn)``  ``tuple`` ``("f", t1, ..., tn)``; ``f()`` is ``("f",)``, not the atom
``[]``              the atom :data:`NIL` (``"[]"``)
``[H,..T]``         the cons cell ``(CONS, H, T)``
tuple ``(a, b)``    ``(TUPLE, a, b)``
unbound variable    a one-element ``list`` ``[None]``; binding stores the value in slot 0
==================  =====================================================================

Ground terms (no variable cells) are immutable and hashable, so they serve directly as
belief-store facts, action terms and dictionary keys. Everything the public API returns is
ground.
"""

from __future__ import annotations

import sys
from collections.abc import Iterable, Iterator
from typing import Any

NIL = sys.intern("[]")
CONS = sys.intern("[|]")
TUPLE = sys.intern("$tuple")

Term = Any
"""A run-time term (see the module docstring for the representation)."""


class QString:
    """A QuLog string: a text value distinct from the atom with the same characters."""

    __slots__ = ("text",)

    def __init__(self, text: str) -> None:
        self.text = text

    def __eq__(self, other: object) -> bool:
        return type(other) is QString and other.text == self.text

    def __hash__(self) -> int:
        return hash(("$string", self.text))

    def __lt__(self, other: QString) -> bool:
        return self.text < other.text

    def __repr__(self) -> str:
        return f"QString({self.text!r})"


def atom(name: str) -> str:
    """The atom named ``name`` (interned)."""
    return sys.intern(name)


def intern_term(term: Term) -> Term:
    """A ground term given from Python, checked and with every atom interned.

    Compiled code compares functors and atoms by identity, so every term that enters the
    engine from outside (percepts, task calls) goes through here or through the parser.

    Raises:
        ValueError: for anything that is not a ground term (booleans, Python lists, None).
    """
    kind = type(term)
    if kind is str:
        return sys.intern(term)
    if kind is int or kind is float or kind is QString:
        return term
    if kind is not tuple or not term or type(term[0]) is not str:
        raise ValueError(f"not a ground term: {term!r}")
    if term[0] != CONS:
        try:
            return (sys.intern(term[0]), *(intern_term(arg) for arg in term[1:]))
        except RecursionError:
            raise ValueError("a term nested too deeply") from None
    items = []
    while type(term) is tuple and term and term[0] == CONS:  # the spine, without recursion
        if len(term) != 3:
            raise ValueError(f"a list cell needs a head and a tail: {term!r}"[:200])
        items.append(intern_term(term[1]))
        term = term[2]
    return make_list(items, intern_term(term))


def deref(term: Term) -> Term:
    """Follows variable bindings until an unbound variable or a non-variable."""
    while type(term) is list:
        value = term[0]
        if value is None:
            return term
        term = value
    return term


def resolve(term: Term) -> Term:
    """The term with every bound variable replaced by its value (unbound cells stay)."""
    while type(term) is list:
        value = term[0]
        if value is None:
            return term
        term = value
    if type(term) is not tuple:
        return term
    if term[0] is not CONS:
        return (term[0], *[resolve(arg) for arg in term[1:]])
    # Lists are resolved along their spine without recursion on the tail.
    heads = []
    while type(term) is tuple and term[0] is CONS:
        heads.append(resolve(term[1]))
        term = term[2]
        while type(term) is list:
            value = term[0]
            if value is None:
                break
            term = value
    result = resolve(term)
    for head in reversed(heads):
        result = (CONS, head, result)
    return result


def plain(term: Term) -> bool:
    """Whether ``term`` contains no variable cell at all, bound or not (so it is ground and
    :func:`resolve` would return an equal copy of it)."""
    while True:
        if type(term) is list:
            return False
        if type(term) is not tuple:
            return True
        if term[0] is not CONS:
            for arg in term[1:]:  # noqa: SIM110 - a generator is slower here
                if not plain(arg):
                    return False
            return True
        if not plain(term[1]):
            return False
        term = term[2]


def ground_value(term: Term) -> Term | None:
    """``term`` with its bindings resolved if it is ground (itself when it is plain), or
    None if it contains an unbound variable."""
    if plain(term):
        return term
    value = resolve(term)
    return value if is_ground(value) else None


def is_ground(term: Term) -> bool:
    """Whether ``term`` contains no unbound variable."""
    while True:
        while type(term) is list:
            value = term[0]
            if value is None:
                return False
            term = value
        if type(term) is not tuple:
            return True
        if term[0] is not CONS:
            for arg in term[1:]:  # noqa: SIM110 - a generator is slower here
                if not is_ground(arg):
                    return False
            return True
        if not is_ground(term[1]):
            return False
        term = term[2]


def make_list(items: Iterable[Term], tail: Term = NIL) -> Term:
    """The cons list of ``items`` ending in ``tail``."""
    result = tail
    for item in reversed(list(items)):
        result = (CONS, item, result)
    return result


def list_items(term: Term) -> list[Term] | None:
    """The elements of a complete list, or None if ``term`` is not one."""
    items = []
    term = deref(term)
    while type(term) is tuple and term[0] == CONS and len(term) == 3:
        items.append(term[1])
        term = deref(term[2])
    return items if term == NIL and type(term) is str else None


def is_compound(term: Term) -> bool:
    """Whether ``term`` is a compound term (not a list cell or tuple)."""
    return type(term) is tuple and term[0] is not CONS and term[0] is not TUPLE


def functor(term: Term) -> tuple[str, int] | None:
    """``(name, arity)`` of a compound term, None for anything else."""
    if is_compound(term):
        return term[0], len(term) - 1
    return None


def compound(name: str, *args: Term) -> Term:
    """The compound term ``name(args...)``."""
    return (atom(name), *args)


def iter_vars(term: Term) -> Iterator[list[Any]]:
    """The unbound variable cells of ``term``, left to right (repeats included)."""
    term = deref(term)
    if type(term) is list:
        yield term
    elif type(term) is tuple:
        for arg in term[1:]:
            yield from iter_vars(arg)


# ---------------------------------------------------------------------------------------------
# Standard order of terms (QuLog reference manual, "Comparison of Terms")

_KIND_ORDER = {list: 0, int: 1, float: 1, str: 2, QString: 3}


def order_key(term: Term) -> tuple[Any, ...]:
    """A key that sorts terms in QuLog's standard order.

    Variables < numbers < atoms < strings < compound terms (by arity, functor, arguments)
    < lists. Tuples sort as compound terms.
    """
    term = deref(term)
    kind = type(term)
    if kind is tuple:
        if term[0] is CONS:
            items = list_items(term)
            if items is not None:
                return (6, tuple(order_key(item) for item in items))
            return (6, (order_key(term[1]), order_key(term[2])))
        return (5, len(term) - 1, term[0], tuple(order_key(arg) for arg in term[1:]))
    if term is NIL:
        return (6, ())
    if kind is list:
        return (0, id(term))
    if kind is QString:
        return (3, term.text)
    return (_KIND_ORDER.get(kind, 4), term)


# ---------------------------------------------------------------------------------------------
# Formatting

_PLAIN_ATOM_START = "abcdefghijklmnopqrstuvwxyz"
_WORD_CHARS = frozenset("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_")


def format_atom(name: str) -> str:
    """An atom as TeleoR source text, quoted when it is not a plain word."""
    if name and name[0] in _PLAIN_ATOM_START and all(ch in _WORD_CHARS for ch in name):
        return name
    if name == NIL:
        return "[]"
    escaped = name.replace("\\", "\\\\").replace("'", "''")
    return f"'{escaped}'"


def format_term(term: Term, var_names: dict[int, str] | None = None) -> str:
    """A term in TeleoR syntax, e.g. ``pickup(left, a, left_table)`` or ``[a, b]``.

    Unbound variables print as ``_G<n>`` (or the names in ``var_names``, keyed by ``id``).
    """
    names = var_names if var_names is not None else {}
    return _format(term, names)


def _format(term: Term, names: dict[int, str]) -> str:
    term = deref(term)
    kind = type(term)
    if kind is str:
        return format_atom(term)
    if kind is int or kind is float:
        if kind is int and term.bit_length() > 14_000:  # Python refuses to print it
            return f"<an integer of {term.bit_length()} bits>"
        return repr(term)
    if kind is QString:
        return '"' + term.text.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if kind is list:
        if id(term) not in names:
            names[id(term)] = f"_G{len(names)}"
        return names[id(term)]
    if kind is tuple:
        head = term[0]
        if head is CONS:
            parts = []
            while type(term) is tuple and term[0] is CONS:
                parts.append(_format(term[1], names))
                term = deref(term[2])
            if term is NIL:
                return "[" + ", ".join(parts) + "]"
            return "[" + ", ".join(parts) + ",.." + _format(term, names) + "]"
        args = ", ".join(_format(arg, names) for arg in term[1:])
        if head is TUPLE:
            return f"({args})"
        return f"{format_atom(head)}({args})"
    raise TypeError(f"not a term: {term!r}")


# ---------------------------------------------------------------------------------------------
# Conversion to and from plain Python data


def to_python(term: Term) -> Any:
    """A ground term as plain Python data: lists become Python lists, strings ``str``.

    Compound terms become ``(name, arg, ...)`` tuples with converted arguments, atoms stay
    ``str``. Useful for printing and for tests; the conversion loses the atom/string
    distinction.
    """
    term = deref(term)
    kind = type(term)
    if kind is QString:
        return term.text
    if term is NIL:
        return []
    if kind is tuple:
        if term[0] is CONS:
            items = list_items(term)
            if items is not None:
                return [to_python(item) for item in items]
        return (term[0], *(to_python(arg) for arg in term[1:]))
    if kind is list:
        raise ValueError("to_python needs a ground term")
    return term
