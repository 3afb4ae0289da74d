"""Reading TOML configuration files (scenario files) with every error located.

``tomllib`` parses TOML but forgets where values were. :func:`load` keeps the text and indexes
the position of every key, so a value that parses but is wrong (a negative rate, an unknown
table name, a misspelt key) is reported as ``file:line:column: message`` with the line and a
caret, exactly like a syntax error. :class:`Section` reads a table field by field, checking
types and ranges (numbers must be finite: TOML's ``nan`` and ``inf`` pass no range check, so
they are refused at the key), and refuses keys it was not asked for. Reading is linear in
the file's size, however long a line or value.

Example::

    doc = config.load("scenario.toml")
    top = doc.root()
    rate = top.number("rate", default=20.0, minimum=1.0)
    for block in top.sections("blocks"):
        letter = block.string("letter")
        block.finish()
    top.finish()
"""

from __future__ import annotations

import difflib
import math
import re
import tomllib
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, TypeVar

from cogbaxter.errors import SourceError, SourcePosition, read_source

Key = tuple[str | int, ...]
V = TypeVar("V")


class _Required:
    def __repr__(self) -> str:
        return "REQUIRED"


REQUIRED: Any = _Required()
"""Default of a field that must be present."""

_HEADER = re.compile(r"^\s*(\[\[?)([^\]]*)(\]\]?)\s*(#.*)?$")
_KEY_PART = r"""(?:[A-Za-z0-9_-]+|"(?:\\.|[^"\\])*"|'[^']*')"""
_KEY = re.compile(rf"\s*({_KEY_PART}(?:\s*\.\s*{_KEY_PART})*)\s*=")
_BASIC_STRING_END = re.compile(r'[^"\\]*(?:\\.[^"\\]*)*"')


def _split_key(dotted: str) -> tuple[str, ...]:
    parts = re.findall(_KEY_PART, dotted)
    return tuple(p[1:-1] if p[:1] in "\"'" else p for p in parts)


def _string_end(line: str, start: int, quote: str) -> int:
    """Index just past the string whose opening ``quote`` ends at ``start``; -1 if it does not
    close on this line."""
    if quote == '"':
        match = _BASIC_STRING_END.match(line, start)
        return -1 if match is None else match.end()
    end = line.find(quote, start)
    return -1 if end < 0 else end + len(quote)


@dataclass
class _LineScan:
    """What one pass over (the rest of) a line found."""

    keys: list[tuple[tuple[str, ...], int]] = field(default_factory=list)  # inline keys, index
    balance: int = 0  # opened minus closed brackets and braces
    open_string: str | None = None  # the quotes of a multi-line string left open


def _scan(line: str, start: int, inline_keys: bool) -> _LineScan:
    """Scans ``line`` from ``start`` once, skipping strings and comments: the bracket balance,
    a multi-line string left open, and (with ``inline_keys``) the keys of inline tables with
    their paths below the line's key. Each character is looked at a bounded number of times,
    so that a long value costs linear time."""
    scan = _LineScan()
    openers: list[str] = []
    prefixes: list[tuple[str, ...]] = []  # the key path of each open inline table
    last: tuple[str, ...] = ()  # the latest inline key: the path of a table it opens
    expect_key = False
    i, n = start, len(line)
    while i < n:
        if expect_key:
            expect_key = False
            key = _KEY.match(line, i)
            if key is not None:
                last = (*prefixes[-1], *_split_key(key.group(1)))
                scan.keys.append((last, key.start(1)))
                i = key.end()
                continue
        c = line[i]
        if c == "#":
            break
        if c in "\"'":
            quote = c * 3 if line.startswith(c * 3, i) else c
            end = _string_end(line, i + len(quote), quote)
            if end < 0:
                scan.open_string = quote if len(quote) == 3 else None
                break
            i = end
            continue
        if c in "[{":
            scan.balance += 1
            openers.append(c)
            if c == "{" and inline_keys:
                prefixes.append(last)
                expect_key = True
        elif c in "]}":
            scan.balance -= 1
            if openers and openers.pop() == "{" and prefixes:
                last = prefixes.pop()
        elif c == "," and inline_keys and openers and openers[-1] == "{":
            expect_key = True
        i += 1
    return scan


def _index_positions(text: str) -> dict[Key, tuple[int, int]]:
    """Maps key paths to the 1-based (line, column) where the key is written.

    Array-of-tables entries are numbered as tomllib numbers them; keys inside inline tables
    are found too. Multi-line strings and arrays are skipped rather than misread. Every line
    is scanned once, in time linear in its length.
    """
    positions: dict[Key, tuple[int, int]] = {}
    counts: dict[tuple[str, ...], int] = {}
    table: Key = ()
    depth = 0  # open brackets of a multi-line value
    in_string: str | None = None
    for number, line in enumerate(text.splitlines(), start=1):
        if in_string is not None:
            if in_string in line:
                in_string = None
            continue
        begin, inline = 0, False
        if depth == 0:
            header = _HEADER.match(line)
            if header and len(header.group(1)) == len(header.group(3)):
                name = _split_key(header.group(2).strip())
                if header.group(1) == "[[":
                    counts[name] = counts.get(name, -1) + 1
                    table = (*_resolve(name, counts), counts[name])
                else:
                    table = _resolve(name, counts)
                positions.setdefault(table, (number, line.index("[") + 1))
                continue
            key = _KEY.match(line)
            if key:
                path = (*table, *_split_key(key.group(1)))
                positions.setdefault(path, (number, key.start(1) + 1))
                begin, inline = key.end(), True
        scan = _scan(line, begin, inline)
        if inline:
            for inner, index in scan.keys:
                positions.setdefault((*path, *inner), (number, index + 1))
        in_string = scan.open_string
        depth = max(0, depth + scan.balance)
    return positions


def _resolve(name: tuple[str, ...], counts: dict[tuple[str, ...], int]) -> Key:
    # [a.b] under [[a]] refers to the latest a entry: insert the array indices.
    path: list[str | int] = []
    for k in range(1, len(name) + 1):
        path.append(name[k - 1])
        prefix = name[:k]
        if prefix in counts and k < len(name):
            path.append(counts[prefix])
    return tuple(path)


def _format(key: Key) -> str:
    out = ""
    for part in key:
        out += f"[{part}]" if isinstance(part, int) else (f".{part}" if out else part)
    return out or "the top level"


@dataclass(frozen=True)
class Document:
    """A parsed TOML file with the position of every key.

    Attributes:
        source: the file's path, as messages show it.
        text: the file's text.
        data: what tomllib parsed.
    """

    source: str
    text: str
    data: dict[str, Any]
    _positions: dict[Key, tuple[int, int]] = field(repr=False, compare=False)

    def position(self, key: Key) -> SourcePosition:
        """Where ``key`` (or, if it is absent, its nearest enclosing table) is written."""
        for k in range(len(key), 0, -1):
            if key[:k] in self._positions:
                line, column = self._positions[key[:k]]
                return SourcePosition(self.source, line, column)
        return SourcePosition(self.source, 1, 1)

    def error(self, key: Key, message: str) -> SourceError:
        """A :class:`SourceError` at ``key``, its message prefixed by the key's name."""
        position = self.position(key)
        lines = self.text.splitlines()
        line_text = lines[position.line - 1] if 0 < position.line <= len(lines) else ""
        return SourceError(f"{_format(key)}: {message}", position, line_text)

    def root(self) -> Section:
        """The top-level table, to read with :class:`Section`'s methods."""
        return Section(self, (), self.data)


def parse(text: str, source: str = "<string>") -> Document:
    """Parses TOML text.

    Raises:
        SourceError: at the line and column tomllib reports, for a syntax error.
    """
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        match = re.search(r"\(at line (\d+), column (\d+)\)", str(exc))
        message = re.sub(r"\s*\(at line \d+, column \d+\)", "", str(exc)) or "invalid TOML"
        if match is None:
            match = re.search(r"\(at end of document\)", str(exc))
            line = text.count("\n") + 1
            column = len(text.rsplit("\n", 1)[-1]) + 1
            message = re.sub(r"\s*\(at end of document\)", "", str(exc))
        else:
            line, column = int(match.group(1)), int(match.group(2))
        lines = text.splitlines()
        line_text = lines[line - 1] if 0 < line <= len(lines) else ""
        raise SourceError(message, SourcePosition(source, line, column), line_text) from None
    return Document(source, text, data, _index_positions(text))


def load(path: str | Path) -> Document:
    """Reads and parses a TOML file.

    Raises:
        CogbaxterError: if the file cannot be read.
        SourceError: for a syntax error, at its line and column.
    """
    return parse(read_source(path), str(path))


class Section:
    """One TOML table, read field by field.

    Each reader returns the value converted and checked, or raises a :class:`SourceError` at
    the field. :meth:`finish` raises at the first key nobody asked for, with the nearest known
    key as a suggestion, so misspellings never pass silently.
    """

    def __init__(self, document: Document, key: Key, data: dict[str, Any]) -> None:
        self.document = document
        self.key = key
        self.data = data
        self._read: set[str] = set()

    def __contains__(self, name: str) -> bool:
        return name in self.data

    def error(self, name: str | None, message: str) -> SourceError:
        """A :class:`SourceError` at field ``name`` of this table (or the table itself)."""
        return self.document.error(self.key if name is None else (*self.key, name), message)

    def _get(self, name: str, default: Any, kinds: tuple[type, ...], what: str) -> Any:
        self._read.add(name)
        if name not in self.data:
            if default is REQUIRED:
                raise self.error(None, f"missing required key '{name}' ({what})")
            return default
        value = self.data[name]
        if not isinstance(value, kinds) or (isinstance(value, bool) and bool not in kinds):
            raise self.error(name, f"expected {what}, got {_describe(value)}")
        return value

    def number(
        self,
        name: str,
        default: Any = REQUIRED,
        *,
        minimum: float | None = None,
        maximum: float | None = None,
        exclusive_minimum: bool = False,
    ) -> float:
        """A finite float (integers accepted) within the given bounds."""
        value = self._get(name, default, (int, float), "a number")
        if name not in self.data:
            return value  # type: ignore[no-any-return]
        if not math.isfinite(value):
            raise self.error(name, f"expected a finite number, got {value}")
        _check_range(self, name, float(value), minimum, maximum, exclusive=exclusive_minimum)
        return float(value)

    def integer(
        self,
        name: str,
        default: Any = REQUIRED,
        *,
        minimum: int | None = None,
        maximum: int | None = None,
    ) -> int:
        """An integer within the given bounds."""
        value = self._get(name, default, (int,), "an integer")
        if name in self.data:
            _check_range(self, name, value, minimum, maximum)
        return value  # type: ignore[no-any-return]

    def boolean(self, name: str, default: Any = REQUIRED) -> bool:
        """true or false."""
        return self._get(name, default, (bool,), "true or false")  # type: ignore[no-any-return]

    def string(
        self, name: str, default: Any = REQUIRED, *, choices: Iterable[str] | None = None
    ) -> str:
        """A string, optionally one of ``choices``."""
        value = self._get(name, default, (str,), "a string")
        if choices is not None and name in self.data:
            options = list(choices)
            if value not in options:
                raise self.error(name, f"{value!r} is not one of {_options(options, value)}")
        return value  # type: ignore[no-any-return]

    def vector(self, name: str, length: int, default: Any = REQUIRED) -> tuple[float, ...]:
        """An array of ``length`` finite numbers."""
        value = self._get(name, default, (list,), f"an array of {length} numbers")
        if name not in self.data:
            return value  # type: ignore[no-any-return]
        if len(value) != length or not all(
            isinstance(v, int | float) and not isinstance(v, bool) for v in value
        ):
            raise self.error(name, f"expected an array of {length} numbers, got {value!r}")
        if not all(math.isfinite(v) for v in value):
            raise self.error(name, f"expected {length} finite numbers, got {value!r}")
        return tuple(float(v) for v in value)

    def strings(self, name: str, default: Any = REQUIRED) -> tuple[str, ...]:
        """An array of strings."""
        value = self._get(name, default, (list,), "an array of strings")
        if name not in self.data:
            return value  # type: ignore[no-any-return]
        if not all(isinstance(v, str) for v in value):
            raise self.error(name, f"expected an array of strings, got {value!r}")
        return tuple(value)

    def section(self, name: str, *, required: bool = False) -> Section:
        """A sub-table (``[name]`` or ``name = {...}``); empty if absent and not required."""
        value = self._get(name, REQUIRED if required else {}, (dict,), "a table")
        return Section(self.document, (*self.key, name), value)

    def sections(self, name: str) -> list[Section]:
        """An array of tables (``[[name]]``); empty if absent."""
        value = self._get(name, [], (list,), "an array of tables ([[" + name + "]])")
        if not all(isinstance(v, dict) for v in value):
            raise self.error(name, "expected an array of tables ([[" + name + "]])")
        return [Section(self.document, (*self.key, name, k), v) for k, v in enumerate(value)]

    def value(
        self, name: str, convert: Callable[[Any], V], what: str, default: Any = REQUIRED
    ) -> V:
        """Any value, converted by ``convert``, whose ValueError becomes an error here."""
        self._read.add(name)
        if name not in self.data:
            if default is REQUIRED:
                raise self.error(None, f"missing required key '{name}' ({what})")
            return default  # type: ignore[no-any-return]
        try:
            return convert(self.data[name])
        except (ValueError, TypeError) as exc:
            raise self.error(name, f"expected {what}: {exc}") from None

    def finish(self) -> None:
        """Raises at the first key of this table that no reader asked for."""
        for name in self.data:
            if name not in self._read:
                raise self.error(
                    name, f"unknown key '{name}'; expected one of {_options(self._read, name)}"
                )


def _describe(value: Any) -> str:
    kinds = {
        bool: "a boolean",
        int: "an integer",
        float: "a number",
        str: "a string",
        list: "an array",
        dict: "a table",
    }
    return f"{kinds.get(type(value), type(value).__name__)} ({value!r})"


def _options(options: Iterable[str], wrong: str) -> str:
    names = sorted(options)
    close = difflib.get_close_matches(wrong, names, n=1)
    listed = ", ".join(repr(n) for n in names) if names else "nothing"
    return listed + (f" (did you mean {close[0]!r}?)" if close else "")


def _check_range(
    section: Section,
    name: str,
    value: float,
    minimum: float | None,
    maximum: float | None,
    *,
    exclusive: bool = False,
) -> None:
    if minimum is not None and (value <= minimum if exclusive else value < minimum):
        bound = "greater than" if exclusive else "at least"
        raise section.error(name, f"must be {bound} {minimum:g}, got {value:g}")
    if maximum is not None and value > maximum:
        raise section.error(name, f"must be at most {maximum:g}, got {value:g}")


def choose(section: Section, names: Sequence[str]) -> str | None:
    """The one of ``names`` present in ``section`` (None if none), refusing two at once."""
    present = [n for n in names if n in section]
    if len(present) > 1:
        raise section.error(present[1], f"give only one of {', '.join(present)}")
    return present[0] if present else None


__all__ = ["REQUIRED", "Document", "Section", "choose", "load", "parse"]
