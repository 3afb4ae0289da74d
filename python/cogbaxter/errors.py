"""The project's exception types: one root, and a positioned error for source files.

Bad arguments raise the built-in ``ValueError``/``TypeError``; failures that concern something
the caller named (a file, a hierarchy, a program) raise a :class:`CogbaxterError`. Errors from
the C++ core (``cogbaxter._core.Error``) are subclasses of :class:`CogbaxterError` too.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path


class CogbaxterError(Exception):
    """Root of every error cogbaxter raises on purpose."""


@dataclass(frozen=True)
class SourcePosition:
    """A 1-based line and column in a named source (a file path or ``<string>``)."""

    source: str
    line: int
    column: int

    def __str__(self) -> str:
        return f"{self.source}:{self.line}:{self.column}"


class SourceError(CogbaxterError):
    """An error located in a source text: a TR program or a scenario file.

    ``str(error)`` is ``file:line:column: message`` followed by the offending line and a caret
    under the column, so a terminal shows where the problem is.

    Attributes:
        message: what is wrong, without the position.
        position: where it is.
        line_text: the full text of that source line ('' when unknown).
    """

    def __init__(self, message: str, position: SourcePosition, line_text: str = "") -> None:
        self.message = message
        self.position = position
        self.line_text = line_text
        super().__init__(self._render())

    @classmethod
    def at(cls, message: str, source: str, text: str, offset: int) -> SourceError:
        """Builds the error for a 0-based character ``offset`` into ``text``."""
        offset = max(0, min(offset, len(text)))
        line = text.count("\n", 0, offset) + 1
        start = text.rfind("\n", 0, offset) + 1
        end = text.find("\n", offset)
        line_text = text[start : end if end >= 0 else len(text)]
        return cls(message, SourcePosition(source, line, offset - start + 1), line_text)

    def _render(self) -> str:
        head = f"{self.position}: {self.message}"
        if not self.line_text:
            return head
        caret = " " * (self.position.column - 1) + "^"
        return f"{head}\n    {self.line_text}\n    {caret}"


def read_source(path: str | Path) -> str:
    """Reads a UTF-8 source file, raising :class:`CogbaxterError` with the path on failure."""
    try:
        return Path(path).read_text(encoding="utf-8")
    except OSError as exc:
        raise CogbaxterError(f"{path}: cannot read: {exc.strerror or exc}") from exc
    except UnicodeDecodeError as exc:
        raise CogbaxterError(f"{path}: not UTF-8 text at byte {exc.start}") from exc
