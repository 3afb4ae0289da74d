"""What every command shares in its output: the exit statuses and a closed-pipe exit."""

from __future__ import annotations

import contextlib
import os
import sys

OK = 0
"""The command did what it was asked."""
FAILED = 1
"""It ran but failed: a run that did not reach its goal, an input file with errors."""
USAGE = 2
"""A bad command line (argparse's status)."""
INTERRUPTED = 130
"""Stopped with Ctrl-C (128 + SIGINT, what shells report)."""


def quiet_stdout() -> None:
    """Points stdout at /dev/null, after its reader has gone away.

    Flushing at exit then does not fail a second time with a closed pipe.
    """
    # When stdout is no real file (a test's capture), nothing will flush into a pipe.
    with contextlib.suppress(OSError, ValueError):
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())


def interrupted(what: str) -> int:
    """Reports an interrupted command on stderr; returns :data:`INTERRUPTED`."""
    print(f"cogbaxter: interrupted; {what}", file=sys.stderr)
    return INTERRUPTED
