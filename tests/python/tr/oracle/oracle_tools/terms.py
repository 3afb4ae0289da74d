"""Prolog-style terms: the text exchanged with Pedro and the TeleoR text stored in traces.

Pedro and Qu-Prolog speak standard Prolog syntax (lists ``[H|T]``, a small operator table, no
zero-argument compounds); traces store terms in TeleoR syntax (``f()`` for a zero-argument
compound, ``[H,..T]`` for a list with a tail). One parser reads both, and two writers render a
term for each side.
"""

from __future__ import annotations

import re
from collections.abc import Callable
from dataclasses import dataclass

__all__ = [
    "Atom",
    "Compound",
    "Number",
    "PList",
    "String",
    "Term",
    "TermSyntaxError",
    "Var",
    "parse_term",
    "to_pedro",
    "to_teleor",
]


class TermSyntaxError(ValueError):
    """Raised when text is not a well-formed term; the message names the column."""


@dataclass(frozen=True)
class Atom:
    """An atom such as ``a`` or ``'hello world'``."""

    name: str


@dataclass(frozen=True)
class Number:
    """An integer or floating-point number."""

    value: int | float


@dataclass(frozen=True)
class String:
    """A double-quoted string."""

    text: str


@dataclass(frozen=True)
class Var:
    """A variable (``X``, ``_Rest`` or the anonymous ``_``)."""

    name: str


@dataclass(frozen=True)
class Compound:
    """A compound term ``functor(arg, ...)``; infix operators parse to compounds too."""

    functor: str
    args: tuple[Term, ...]


@dataclass(frozen=True)
class PList:
    """A list ``[item, ...]`` whose tail is ``[]`` (``tail is None``) or another term."""

    items: tuple[Term, ...]
    tail: Term | None = None


Term = Atom | Number | String | Var | Compound | PList

# Pedro's operator table (its manual, "Operators"), as (precedence, type).
_INFIX: dict[str, tuple[int, str]] = {
    ";": (1100, "xfy"),
    "->": (1050, "xfy"),
    ",": (1000, "xfy"),
    "=": (700, "xfx"),
    "is": (700, "xfx"),
    "<": (700, "xfx"),
    "=<": (700, "xfx"),
    ">": (700, "xfx"),
    ">=": (700, "xfx"),
    "+": (500, "yfx"),
    "-": (500, "yfx"),
    "/\\": (500, "yfx"),
    "\\/": (500, "yfx"),
    "*": (400, "yfx"),
    "/": (400, "yfx"),
    "//": (400, "yfx"),
    "rem": (400, "yfx"),
    "mod": (400, "yfx"),
    "<<": (400, "yfx"),
    ">>": (400, "yfx"),
    "**": (200, "xfx"),
    "@": (100, "xfx"),
    ":": (50, "xfx"),
}
_PREFIX: dict[str, int] = {"-": 200, "+": 200}
_ARG_PRECEDENCE = 999

_TOKEN = re.compile(
    r"""
    (?P<ws>\s+)
  | (?P<float>\d+\.\d+(?:[eE][+-]?\d+)?|\d+[eE][+-]?\d+)
  | (?P<int>\d+)
  | (?P<var>[A-Z_][A-Za-z0-9_]*)
  | (?P<name>[a-z][A-Za-z0-9_]*)
  | (?P<qatom>'(?:[^'\\]|\\.|'')*')
  | (?P<string>"(?:[^"\\]|\\.)*")
  | (?P<punct>\.\.|[()\[\],|])
  | (?P<symbol>[-+*/\\^<>=~:.?@#&$]+)
  | (?P<semicolon>;)
    """,
    re.VERBOSE,
)

_CONSTANTS: dict[str, Callable[[str], Term]] = {
    "int": lambda text: Number(int(text)),
    "float": lambda text: Number(float(text)),
    "var": Var,
    "string": lambda text: String(_unescape(text[1:-1])),
}

_ESCAPES = {"n": "\n", "t": "\t", "\\": "\\", "'": "'", '"': '"'}


def _unescape(body: str) -> str:
    out: list[str] = []
    i = 0
    while i < len(body):
        c = body[i]
        if c == "\\" and i + 1 < len(body):
            out.append(_ESCAPES.get(body[i + 1], body[i + 1]))
            i += 2
        elif c == "'" and body[i : i + 2] == "''":
            out.append("'")
            i += 2
        else:
            out.append(c)
            i += 1
    return "".join(out)


@dataclass(frozen=True)
class _Token:
    kind: str
    text: str
    column: int  # 1-based
    glued: bool  # no white space between this token and the previous one


def _tokenize(text: str) -> list[_Token]:
    tokens: list[_Token] = []
    pos = 0
    glued = False
    while pos < len(text):
        m = _TOKEN.match(text, pos)
        if m is None:
            raise TermSyntaxError(f"column {pos + 1}: unexpected character {text[pos]!r}")
        kind = m.lastgroup or ""
        if kind == "ws":
            glued = False
        else:
            if kind == "semicolon":
                kind = "symbol"
            tokens.append(_Token(kind, m.group(), pos + 1, glued))
            glued = True
        pos = m.end()
    tokens.append(_Token("end", "", len(text) + 1, False))
    return tokens


class _Parser:
    def __init__(self, text: str) -> None:
        self.tokens = _tokenize(text)
        self.i = 0

    def peek(self) -> _Token:
        return self.tokens[self.i]

    def take(self) -> _Token:
        tok = self.tokens[self.i]
        self.i += 1
        return tok

    def expect(self, text: str) -> None:
        tok = self.take()
        if tok.text != text:
            found = tok.text or "end of text"
            raise TermSyntaxError(f"column {tok.column}: expected {text!r}, found {found!r}")

    def operator_name(self, tok: _Token) -> str | None:
        if tok.kind in ("symbol", "name") or tok.text == ",":
            return tok.text
        return None

    def parse(self, max_prec: int) -> Term:
        left, left_prec = self.primary(max_prec)
        while True:
            tok = self.peek()
            name = self.operator_name(tok)
            if name is None or name not in _INFIX:
                break
            prec, kind = _INFIX[name]
            left_max = prec if kind == "yfx" else prec - 1
            right_max = prec if kind == "xfy" else prec - 1
            if prec > max_prec or left_prec > left_max:
                break
            self.take()
            right = self.parse(right_max)
            left = Compound(name, (left, right))
            left_prec = prec
        return left

    def primary(self, max_prec: int) -> tuple[Term, int]:
        tok = self.take()
        constant = _CONSTANTS.get(tok.kind)
        if constant is not None:
            return constant(tok.text), 0
        if tok.text == "(":
            inner = self.parse(1200)
            self.expect(")")
            return inner, 0
        if tok.text == "[":
            return self.list_rest(), 0
        if tok.kind in ("name", "qatom", "symbol"):
            return self.named(tok, max_prec)
        found = tok.text or "end of text"
        raise TermSyntaxError(f"column {tok.column}: expected a term, found {found!r}")

    def named(self, tok: _Token, max_prec: int) -> tuple[Term, int]:
        """An atom, a compound, a negative number or a prefix-operator term."""
        name = _unescape(tok.text[1:-1]) if tok.kind == "qatom" else tok.text
        nxt = self.peek()
        if nxt.text == "(" and nxt.glued:
            self.take()
            return self.compound_rest(name), 0
        if tok.kind != "symbol" or name not in _PREFIX or not self.starts_term(nxt):
            return Atom(name), 0
        if name == "-" and nxt.kind in ("int", "float") and nxt.glued:
            number = _CONSTANTS[nxt.kind](self.take().text)
            assert isinstance(number, Number)
            return Number(-number.value), 0
        prec = _PREFIX[name]
        if prec > max_prec:
            return Atom(name), 0
        return Compound(name, (self.parse(prec),)), prec

    def starts_term(self, tok: _Token) -> bool:
        if tok.kind in ("int", "float", "var", "string", "name", "qatom"):
            return True
        return tok.text in ("(", "[")

    def compound_rest(self, functor: str) -> Term:
        if self.peek().text == ")":
            self.take()
            return Compound(functor, ())
        args = [self.parse(_ARG_PRECEDENCE)]
        while self.peek().text == ",":
            self.take()
            args.append(self.parse(_ARG_PRECEDENCE))
        self.expect(")")
        return Compound(functor, tuple(args))

    def list_rest(self) -> Term:
        if self.peek().text == "]":
            self.take()
            return PList(())
        items = [self.parse(_ARG_PRECEDENCE)]
        tail: Term | None = None
        while True:
            tok = self.peek()
            if tok.text == ",":
                self.take()
                if self.peek().text == "..":  # TeleoR's [H,..T]
                    self.take()
                    tail = self.parse(_ARG_PRECEDENCE)
                    break
                items.append(self.parse(_ARG_PRECEDENCE))
            elif tok.text == "|":
                self.take()
                tail = self.parse(_ARG_PRECEDENCE)
                break
            else:
                break
        self.expect("]")
        if isinstance(tail, PList):
            return PList((*items, *tail.items), tail.tail)
        return PList(tuple(items), tail)


def parse_term(text: str) -> Term:
    """Parse one term written in Prolog or TeleoR syntax.

    Args:
        text: the term's text, without a terminating full stop.

    Returns:
        The term; infix operators become compounds named by the operator, a zero-argument
        compound ``f()`` becomes ``Compound("f", ())``.

    Raises:
        TermSyntaxError: the text is not exactly one balanced, well-formed term.
    """
    parser = _Parser(text)
    term = parser.parse(1200)
    tok = parser.peek()
    if tok.kind != "end":
        raise TermSyntaxError(f"column {tok.column}: unexpected {tok.text!r} after the term")
    return term


_PLAIN_ATOM = re.compile(r"[a-z][A-Za-z0-9_]*\Z")


def _atom_text(name: str) -> str:
    if _PLAIN_ATOM.match(name) or name == "[]":
        return name
    return "'" + name.replace("\\", "\\\\").replace("'", "\\'") + "'"


def _string_text(text: str) -> str:
    return '"' + text.replace("\\", "\\\\").replace('"', '\\"') + '"'


def _render(term: Term, teleor: bool, max_prec: int = 1200) -> str:
    if isinstance(term, Atom | String):
        return _atom_text(term.name) if isinstance(term, Atom) else _string_text(term.text)
    if isinstance(term, Number | Var):
        return repr(term.value) if isinstance(term, Number) else term.name
    if isinstance(term, PList):
        items = ", ".join(_render(t, teleor, _ARG_PRECEDENCE) for t in term.items)
        if term.tail is None:
            return f"[{items}]"
        sep = ",.." if teleor else "|"
        return f"[{items}{sep}{_render(term.tail, teleor, _ARG_PRECEDENCE)}]"
    return _render_compound(term, teleor, max_prec)


def _render_compound(term: Compound, teleor: bool, max_prec: int) -> str:
    if term.functor in _INFIX and len(term.args) == 2:
        # Parenthesise only where precedence requires it: Pedro matches addresses such as
        # percepts:agent@host structurally and refuses to route a redundantly bracketed one.
        prec, kind = _INFIX[term.functor]
        left_max = prec if kind == "yfx" else prec - 1
        right_max = prec if kind == "xfy" else prec - 1
        left = _render(term.args[0], teleor, left_max)
        right = _render(term.args[1], teleor, right_max)
        op = term.functor if term.functor in ("@", ":", ",") else f" {term.functor} "
        text = f"{left}{op}{right}"
        return f"({text})" if prec > max_prec else text
    if not term.args:
        return f"{_atom_text(term.functor)}()" if teleor else _atom_text(term.functor)
    args = ", ".join(_render(a, teleor, _ARG_PRECEDENCE) for a in term.args)
    return f"{_atom_text(term.functor)}({args})"


def to_teleor(term: Term) -> str:
    """Render a term in TeleoR syntax (``f()``, ``[H,..T]``), the form traces store.

    Args:
        term: the term.

    Returns:
        Its canonical text: arguments separated by ``", "``, plain atoms unquoted.
    """
    return _render(term, teleor=True)


def to_pedro(term: Term) -> str:
    """Render a term as Pedro text (a zero-argument compound becomes its bare atom).

    Args:
        term: the term.

    Returns:
        Its text in the standard Prolog syntax Pedro parses.
    """
    return _render(term, teleor=False)
