"""The code buffer and variable environments of the compiler (see :mod:`~cogbaxter.tr.compiler`).

:class:`Code` holds the Python source being generated, with its indentation, fresh names, the
closures hoisted out of deep nesting and the constants turned into fast locals; :class:`Env`
maps a clause's QuLog variables to Python names; :class:`Ctx` says where goal code sits.
"""

from __future__ import annotations

import re
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass


class CompileError(Exception):
    """A construct the compiler cannot translate (the checker reports these first)."""

    def __init__(self, message: str, pos: int) -> None:
        super().__init__(message)
        self.pos = pos


_HOIST_DEPTH = 32
"""Indentation from which nested closures become top-level functions: Python refuses more
than 100 levels, and each goal of a conjunction, each ``not`` and each comprehension nests
its continuation one level deeper."""

INLINE_LIST = 16
"""Longer lists are built by a call: written out, each element nests one bracket deeper, and
Python's parser gives up at a few hundred."""

_IDENTIFIER = re.compile(r"\b[A-Za-z_]\w*")
_PARAMETERS = frozenset({"k", *(f"a{i}" for i in range(256)), *(f"i{i}" for i in range(256))})

# Names rebound for every evaluation (Machine.bind) stay globals; these never change.
_FIXED_NAMES = re.compile(
    r"\b(K\d+|TYPE\d+|SF_\w+|OP_\w+|BF_\w+|TR|TP|unify|CONS|NIL|TUPLE|STOP|STOPK|EMPTYK|resolve|"
    r"deref|IS_GROUND|identical|NUM|ORDER|make_list|list_of|nomatch|EvalError|EMPTY|GENERIC|"
    r"TAIL|endless|type|len)\b"
)


class Code:
    """The Python source of the functions being generated, one line at a time."""

    def __init__(self) -> None:
        self.lines: list[str] = []
        self.hoisted: list[str] = []
        self.depth = 0
        self.counter = 0

    @contextmanager
    def closure(self, name: str, params: list[str], visible: set[str]) -> Iterator[None]:
        """Emits ``def name(params):`` with the body generated in the ``with`` block.

        Deeply nested, the body becomes a top-level function instead, called by a one-line
        closure with the names of the enclosing scope that it uses (``visible`` are those the
        enclosing scopes assign), so the indentation does not grow with the program.
        """
        if self.depth < _HOIST_DEPTH:
            self.emit(f"def {name}({', '.join(params)}):")
            with self.indent():
                yield
            return
        lines, depth = self.lines, self.depth
        self.lines, self.depth = [], 1
        try:
            yield
            body = self.lines
        finally:
            self.lines, self.depth = lines, depth
        used = {match.group() for line in body for match in _IDENTIFIER.finditer(line)}
        free = sorted((used & visible) - set(params))
        top = self.fresh("H")
        self.hoisted.append(f"def {top}({', '.join([*free, *params])}):")
        self.hoisted.extend(body)
        self.hoisted.append("")
        self.emit(f"def {name}({', '.join(params)}): return {top}({', '.join([*free, *params])})")

    def bind_fast_locals(self, def_line: int) -> None:
        """Turns the constants and helpers the function starting at ``def_line`` uses into
        default arguments, which CPython reads as fast locals instead of dict lookups."""
        used = sorted(
            {
                match.group(1)
                for line in self.lines[def_line + 1 :]
                for match in _FIXED_NAMES.finditer(line)
            }
        )
        if not used:
            return
        header = self.lines[def_line]
        assert header.endswith("):")
        separator = "" if header.endswith("():") else ", "
        defaults = ", ".join(f"{name}={name}" for name in used)
        self.lines[def_line] = f"{header[:-2]}{separator}{defaults}):"

    def emit(self, line: str) -> None:
        self.lines.append("    " * self.depth + line)

    @contextmanager
    def indent(self) -> Iterator[None]:
        self.depth += 1
        try:
            yield
        finally:
            self.depth -= 1

    def fresh(self, prefix: str) -> str:
        self.counter += 1
        return f"{prefix}{self.counter}"

    def undo(self, mark: str) -> None:
        self.emit(f"while len(TR) > {mark}: TR.pop()[0] = None")

    def deref_into(self, target: str, source: str) -> None:
        if target != source:
            self.emit(f"{target} = {source}")
        self.emit(f"while type({target}) is list:")
        with self.indent():
            value = self.fresh("_v")
            self.emit(f"{value} = {target}[0]")
            self.emit(f"if {value} is None: break")
            self.emit(f"{target} = {value}")


class Env:
    """Maps QuLog variables to Python names and tracks which are assigned so far."""

    def __init__(self, code: Code) -> None:
        self.code = code
        self.names: dict[str, str] = {}
        self.assigned: set[str] = set()

    def py(self, name: str) -> str:
        found = self.names.get(name)
        if found is None:
            found = self.code.fresh(f"V_{identifier(name)}_")
            self.names[name] = found
        return found

    def seen(self, name: str) -> bool:
        return self.py(name) in self.assigned

    def visible(self, *names: str) -> set[str]:
        """The Python names a closure defined here may use from its enclosing scopes: the
        assigned variables, the enclosing function's parameters and ``names``."""
        return self.assigned | _PARAMETERS | set(names)

    def mark(self, name: str) -> None:
        self.assigned.add(self.py(name))

    def localise(self, names: set[str]) -> dict[str, str | None]:
        """Gives fresh Python names to ``names`` (barrier-local variables)."""
        saved = {name: self.names.get(name) for name in names}
        for name in names:
            self.names.pop(name, None)
        return saved

    def restore(self, saved: dict[str, str | None]) -> None:
        for name, py in saved.items():
            if py is None:
                self.names.pop(name, None)
            else:
                self.names[name] = py


@dataclass(frozen=True)
class Ctx:
    """Where generated goal code sits.

    fail: the statement that abandons the current alternative.
    tail: a final call's result is returned (no later alternative here).
    toplevel: the code is in the relation function itself (not in a nested def), so a last
        self-call may loop.
    """

    fail: str
    tail: bool
    toplevel: bool


CLOSURE = Ctx("return None", True, False)


def identifier(name: str) -> str:
    """``name`` as a Python identifier, one-to-one: ASCII letters and digits stay, ``_``
    becomes ``__`` and any other character ``_<hex code>_`` (so ``a-b`` and ``a_b`` differ)."""
    return "".join(
        ch if ch.isascii() and ch.isalnum() else "__" if ch == "_" else f"_{ord(ch):x}_"
        for ch in name
    )
