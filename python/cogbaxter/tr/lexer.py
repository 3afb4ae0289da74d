"""The TeleoR lexer: source text to tokens that carry their position.

Besides the usual token kinds it records two layout facts the parser needs (QuLog/TeleoR 1.0
reference manual, "Programs"): whether a token starts at the left end of a line (a program
item starts there; continuation lines are indented), and whether whitespace precedes it (a
compound term's ``(`` must follow its functor immediately: ``f(X)`` is a call, ``f (X)`` is
not).
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from enum import Enum

from cogbaxter.errors import SourceError


class Kind(Enum):
    """Token kinds."""

    VAR = "variable"
    ATOM = "atom"
    INT = "integer"
    FLOAT = "number"
    STRING = "string"
    PUNCT = "symbol"
    END = "end of item"


@dataclass(frozen=True, slots=True)
class Token:
    """A token.

    Attributes:
        kind: what sort of token it is.
        text: the source text (for ATOM: the atom's name, quotes removed; for STRING: the
            value; for PUNCT: the symbol).
        value: the number for INT/FLOAT tokens, else None.
        offset: 0-based character offset of its first character.
        line: 1-based line number.
        column: 1-based column.
        spaced: whitespace or a comment precedes it.
        quoted: an atom written in single quotes (never a reserved word).
        end: offset just past its last character.
    """

    kind: Kind
    text: str
    value: int | float | None
    offset: int
    line: int
    column: int
    spaced: bool
    quoted: bool = False
    end: int = 0

    def describe(self) -> str:
        """How error messages name this token."""
        if self.kind is Kind.END:
            return "the end of the item"
        if self.kind is Kind.STRING:
            return f'string "{self.text}"'
        if self.kind is Kind.PUNCT:
            return f"'{self.text}'"
        return f"{self.kind.value} '{self.text}'"


# Longest symbols first so that e.g. '~+>' wins over '~'.
_SYMBOLS = sorted(
    [
        "::=",
        "::",
        ":=",
        "+:=",
        "-:=",
        "~+>",
        "~>",
        "<=",
        "=>",
        "->",
        "==",
        "\\==",
        "\\=",
        "=?",
        "<>?",
        "<>",
        "++?",
        "++",
        "=<",
        ">=",
        ">",
        "<",
        "=",
        "@=<",
        "@>=",
        "@<",
        "@>",
        "=@",
        "**",
        "*",
        "//",
        "/",
        "+",
        "-",
        "/\\",
        "\\/",
        "\\",
        "#",
        "$",
        "&",
        ";",
        ",..",
        "..",
        "||",
        "|",
        ":",
        "?-",
        "??",
        "?",
        "!",
        ">>>",
        "<<<",
        ">>",
        "<<",
        ".",
        "(",
        ")",
        "[",
        "]",
        "{",
        "}",
        ",",
        "@",
        "^",
    ],
    key=len,
    reverse=True,
)
_SYMBOL_RE = "|".join(re.escape(symbol) for symbol in _SYMBOLS)

_TOKEN_RE = re.compile(
    r"""
    (?P<ws>[ \t\r\f\v]+|\n)
  | (?P<comment>%[^\n]*|/\*(?:.|\n)*?\*/)
  | (?P<float>\d+\.\d+(?:[eE][+-]?\d+)?|\d+[eE][+-]?\d+)
  | (?P<radix>0x[0-9a-fA-F]+|0o[0-7]+|0b[01]+|\d+'[0-9a-zA-Z]+)
  | (?P<int>\d+)
  | (?P<var>[A-Z_][A-Za-z0-9_]*)
  | (?P<word>[a-z][A-Za-z0-9_]*)
  | (?P<qatom>'(?:[^'\\\n]|''|\\.)*')
  | (?P<string>"(?:[^"\\]|\\.)*")
  | (?P<symbol>"""
    + _SYMBOL_RE
    + r""")
    """,
    re.VERBOSE | re.DOTALL,
)

_ESCAPES = {
    "n": "\n",
    "t": "\t",
    "r": "\r",
    "a": "\a",
    "b": "\b",
    "f": "\f",
    "v": "\v",
    "e": "\x1b",
    "s": " ",
    "d": "\x7f",
    "\\": "\\",
    "'": "'",
    '"': '"',
    "0": "\0",
}


def _unescape(body: str, source: str, text: str, offset: int) -> str:
    out = []
    index = 0
    while index < len(body):
        char = body[index]
        if char != "\\":
            out.append(char)
            index += 1
            continue
        index += 1
        escape = body[index]
        if escape.lower() == "x" and index + 2 < len(body) + 1:
            digits = body[index + 1 : index + 3]
            try:
                out.append(chr(int(digits, 16)))
            except ValueError:
                raise SourceError.at(
                    f"bad hexadecimal escape '\\x{digits}'", source, text, offset + index
                ) from None
            index += 3
            continue
        if escape.lower() not in _ESCAPES and escape not in _ESCAPES:
            raise SourceError.at(f"unknown escape '\\{escape}'", source, text, offset + index)
        out.append(_ESCAPES.get(escape, _ESCAPES.get(escape.lower(), escape)))
        index += 1
    return "".join(out)


MAX_ERRORS = 100
"""Errors reported for one text at most: each costs a scan of the text for its position, and
a listing of thousands helps nobody."""

MAX_DIGITS = 3000
"""The longest integer literal (within :data:`~cogbaxter.tr.runtime.MAX_INT_BITS`)."""


def _radix_value(lexeme: str) -> int:
    if len(lexeme) > MAX_DIGITS:
        raise ValueError(f"more than {MAX_DIGITS} digits")
    if lexeme[:2] in ("0x", "0o", "0b"):
        return int(lexeme[2:], {"0x": 16, "0o": 8, "0b": 2}[lexeme[:2]])
    base_text, digits = lexeme.split("'", 1)
    base = int(base_text)
    if base == 0:
        return ord(digits[0])
    if not 2 <= base <= 36:
        raise ValueError(f"base {base} is outside 2..36")
    return int(digits, base)


def tokenize(
    text: str, source: str = "<string>", errors: list[SourceError] | None = None
) -> list[Token]:
    """Splits ``text`` into tokens, ending with one END token.

    With an ``errors`` list, bad characters, escapes and numbers are reported there and
    skipped so that the rest of the text is still tokenized (up to :data:`MAX_ERRORS`
    errors); without one the first is raised.

    Raises:
        SourceError: on a character that starts no token, an unterminated string or quoted
            atom, an unknown escape or a malformed number (when ``errors`` is None).
    """
    tokens: list[Token] = []
    position = 0
    line = 1
    line_start = 0
    spaced = True
    length = len(text)
    match = _TOKEN_RE.match

    def report(problem: SourceError) -> None:
        if errors is None:
            raise problem
        errors.append(problem)

    def unescape(body: str, offset: int) -> str:
        try:
            return _unescape(body, source, text, offset)
        except SourceError as problem:
            report(problem)
            return body

    while position < length and (errors is None or len(errors) < MAX_ERRORS):
        found = match(text, position)
        if found is None:
            char = text[position]
            if char in "'\"":
                problem = SourceError.at(
                    f"unterminated {'quoted atom' if char == chr(39) else 'string'}",
                    source,
                    text,
                    position,
                )
            else:
                problem = SourceError.at(f"unexpected character {char!r}", source, text, position)
            report(problem)
            position += 1
            spaced = True
            continue
        group = found.lastgroup
        lexeme = found.group()
        column = position - line_start + 1
        if group == "ws":
            if lexeme == "\n":
                line += 1
                line_start = position + 1
            spaced = True
        elif group == "comment":
            newlines = lexeme.count("\n")
            if newlines:
                line += newlines
                line_start = position + lexeme.rfind("\n") + 1
            spaced = True
        else:
            if group == "int":
                value = 0
                if len(lexeme) > MAX_DIGITS:
                    report(
                        SourceError.at(
                            f"an integer of more than {MAX_DIGITS} digits", source, text, position
                        )
                    )
                else:
                    value = int(lexeme)
                token = Token(
                    Kind.INT, lexeme, value, position, line, column, spaced, end=found.end()
                )
            elif group == "radix":
                try:
                    value = _radix_value(lexeme)
                except ValueError as exc:
                    report(
                        SourceError.at(
                            f"malformed number {lexeme[:40]!r}: {exc}", source, text, position
                        )
                    )
                    value = 0
                token = Token(
                    Kind.INT, lexeme, value, position, line, column, spaced, end=found.end()
                )
            elif group == "float":
                token = Token(
                    Kind.FLOAT,
                    lexeme,
                    float(lexeme),
                    position,
                    line,
                    column,
                    spaced,
                    end=found.end(),
                )
            elif group == "var":
                token = Token(
                    Kind.VAR, lexeme, None, position, line, column, spaced, end=found.end()
                )
            elif group == "word":
                token = Token(
                    Kind.ATOM, lexeme, None, position, line, column, spaced, end=found.end()
                )
            elif group == "qatom":
                name = unescape(lexeme[1:-1].replace("''", "'"), position + 1)
                token = Token(
                    Kind.ATOM, name, None, position, line, column, spaced, True, end=found.end()
                )
            elif group == "string":
                value_text = unescape(lexeme[1:-1], position + 1)
                token = Token(
                    Kind.STRING, value_text, None, position, line, column, spaced, end=found.end()
                )
            else:
                token = Token(
                    Kind.PUNCT, lexeme, None, position, line, column, spaced, end=found.end()
                )
            tokens.append(token)
            spaced = False
            if group == "string" and "\n" in lexeme:
                line += lexeme.count("\n")
                line_start = position + lexeme.rfind("\n") + 1
        position = found.end()
    column = position - line_start + 1
    tokens.append(Token(Kind.END, "", None, length, line, column, True, end=length))
    return tokens
