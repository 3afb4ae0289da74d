"""Fuzz targets of the TR language: mutated programs, and mutated queries on a loaded one.

``tr.load`` must end every bad program with a :class:`~cogbaxter.tr.ProgramError` whose
positions lie inside the text; a program that loads must then run (tasks started from its
declared procedures, random percepts, several reactions) with every failure a
:class:`~cogbaxter.tr.TaskError` in the reaction, never an exception or a hang. A query must
end with its answers, a located error, or an :class:`~cogbaxter.tr.EvalError`.

Mutations work on the text's tokens (deletions, duplications, swaps, replacements by
punctuation and keywords), on its lines (splices from other programs), and add deep nesting,
huge literals, long conjunctions and random bytes.
"""

from __future__ import annotations

import hashlib
import random
import re
from collections.abc import Callable
from pathlib import Path

from tests.fuzz.target import Target

from cogbaxter import tr
from cogbaxter.errors import SourceError
from cogbaxter.tr.terms import QString, Term, make_list

_ROOT = Path(__file__).resolve().parents[2]
_PROGRAM_FILES = sorted(
    [
        *(_ROOT / "python" / "cogbaxter" / "data" / "programs").glob("*.qlg"),
        *(_ROOT / "tests" / "python" / "tr" / "oracle").glob("*.qlg"),
    ]
)
PROGRAMS: tuple[bytes, ...] = tuple(path.read_bytes() for path in _PROGRAM_FILES)

_TOKEN = re.compile(
    rb"\s+|%[^\n]*|'(?:[^'\\\n]|\\.)*'|\"(?:[^\"\\\n]|\\.)*\"|[A-Za-z_][A-Za-z0-9_]*"
    rb"|\d+(?:\.\d+)?(?:[eE][+-]?\d+)?|[-+*/\\^<>=~:.?@#&$|!]+|."
)
_VOCABULARY = [
    *(
        b"( ) [ ] { } , & ~> <= -> :: = == \\= =? <>? <> ++ ~+> .. ,.. | ; : ! ? ?? @ # "
        b"< > =< >= @< + - * / // ** mod rem in"
    ).split(),
    *(
        b"not once forall exists true false def rel fun dyn tel tel_start tel_atomic "
        b"tel_percept tel_action commit_while or_while min_time resource remember forget "
        b"forget_remember list int num atom nat string term type ground wait repeat"
    ).split(),
    b"X",
    b"_",
    b"Y1",
    b"'a-b'",
    b"a_b",
    b'"s"',
    b"0",
    b"-1",
    b"1.5",
    b"1e308",
    b"nan",
    b"inf",
    b"[]",
    b"()",
]


def _tokens(text: bytes) -> list[bytes]:
    return _TOKEN.findall(text)


def _significant(tokens: list[bytes]) -> list[int]:
    return [i for i, token in enumerate(tokens) if not token.isspace()] or [0]


def _nest(rng: random.Random, core: bytes) -> bytes:
    depth = rng.choice([20, 45, 49, 50, 51, 60, 100, 300, 2000])
    kind = rng.randrange(6)
    if kind == 0:
        return b"(" * depth + core + b")" * depth
    if kind == 1:
        return b"[" * depth + core + b"]" * depth
    if kind == 2:
        return b"not " * depth + core
    if kind == 3:
        return b"f(" * depth + core + b")" * depth
    if kind == 4:
        return b" + ".join([core] * depth)
    return b"-" * depth + core


def _huge(rng: random.Random) -> bytes:
    size = rng.choice([100, 4300, 5000, 20_000, 100_000])
    kind = rng.randrange(5)
    if kind == 0:
        return b"9" * size
    if kind == 1:
        return b"a" * size
    if kind == 2:
        return b'"' + b"x" * size + b'"'
    if kind == 3:
        return b"[" + b", ".join([b"1"] * (size // 10)) + b"]"
    return b"1." + b"5" * size + b"e" + str(rng.choice([-400, 400, 999_999])).encode()


def mutate(rng: random.Random, text: bytes, donors: tuple[bytes, ...] = PROGRAMS) -> bytes:
    """One to four random mutations of ``text``."""
    for _ in range(rng.randint(1, 4)):
        tokens = _tokens(text) or [rng.choice(_VOCABULARY)]
        places = _significant(tokens)
        here = rng.choice(places)
        kind = rng.randrange(11)
        if kind == 0 and len(places) > 1:
            del tokens[here]
        elif kind == 1:
            tokens.insert(here, tokens[here])
        elif kind == 2:
            there = rng.choice(places)
            tokens[here], tokens[there] = tokens[there], tokens[here]
        elif kind == 3:
            tokens[here] = rng.choice(_VOCABULARY)
        elif kind == 4:
            tokens.insert(here, rng.choice(_VOCABULARY) + b" ")
        elif kind == 5:
            tokens[here] = _nest(rng, tokens[here])
        elif kind == 6:
            tokens[here] = _huge(rng)
        elif kind == 7:
            tokens.insert(here, rng.randbytes(rng.randint(1, 8)))
        elif kind == 8:
            lines = text.split(b"\n")
            donor = rng.choice(donors).split(b"\n")
            lines.insert(rng.randrange(len(lines) + 1), rng.choice(donor))
            text = b"\n".join(lines)
            continue
        elif kind == 9:
            lines = text.split(b"\n")
            first = rng.randrange(len(lines))
            del lines[first : first + rng.randint(1, 4)]
            text = b"\n".join(lines)
            continue
        elif len(tokens[here]) < 1000:  # inputs stay below a few megabytes
            count = rng.choice([2, 10, 99, 100, 300])
            tokens[here] = b" & ".join([tokens[here]] * count)
        text = b"".join(tokens)
    return text


# ---------------------------------------------------------------------------------------------
# Checking the outcome


def check_positions(error: tr.ProgramError, text: str) -> None:
    """Every error of ``error`` lies inside ``text`` (1-based line and column, the column at
    most one past the line's end).

    Raises:
        AssertionError: naming the first error that does not.
    """
    lines = text.split("\n")
    for item in error.errors:
        line, column = item.position.line, item.position.column
        inside = 1 <= line <= len(lines) and 1 <= column <= len(lines[line - 1]) + 1
        if not inside:
            raise AssertionError(f"error position outside the text: {item.position}: {item}")


def _candidates(words: list[str]) -> list[Term]:
    atoms: list[Term] = [*words[:20], "[]", "a", "b", "left", "right", "left_table"]
    numbers: list[Term] = [0, 1, 2, 5, 9, -3, 0.5]
    return [
        *atoms,
        *numbers,
        QString("s"),
        make_list(atoms[:2]),
        make_list(numbers[1:4]),
        make_list([]),
        make_list([make_list(numbers[:2])]),
        ("$tuple", 1, "a"),
    ]


def _value(rng: random.Random, kind: object, pool: list[Term]) -> Term | None:
    values = kind.finite_values()  # type: ignore[attr-defined]
    if values is not None:
        choices = sorted(values, key=repr)
        return rng.choice(choices) if choices else None
    fitting = [value for value in pool if kind.contains(value)]  # type: ignore[attr-defined]
    return rng.choice(fitting) if fitting else None


def _call(rng: random.Random, name: str, types: tuple[object, ...], pool: list[Term]) -> Term:
    args = [_value(rng, kind, pool) for kind in types]
    if any(arg is None for arg in args):
        return None
    return (name, *args) if args else name


def exercise(program: tr.Program, rng: random.Random) -> None:
    """Starts tasks from the program's procedures and reacts to random percepts.

    Raises:
        AssertionError: if a reaction reports something other than a TaskError.
    """
    symbols = program.symbols
    pool = _candidates(sorted(set(re.findall(r"\b[a-z]\w*", program.text))))
    agent = tr.Agent(program)
    startable = [
        (key, info)
        for key, info in symbols.procedures.items()
        if info.kind == "tel_start" or not program.has_atomic
    ]
    percepts = [(key, info) for key, info in symbols.relations.items() if info.kind == "percept"]
    for (name, _), info in rng.sample(startable, min(3, len(startable))):
        call = _call(rng, name, info.types, pool)
        if call is not None and type(call) is tuple:
            agent.start_task(call)
    now = 0.0
    for _ in range(rng.randint(2, 6)):
        facts = []
        for (name, _), info in percepts:
            for _ in range(rng.randint(0, 3)):
                fact = _call(rng, name, info.types, pool)
                if fact is not None:
                    facts.append(fact)
        agent.set_percepts(facts)
        reaction = agent.react(now=now)
        for error in reaction.errors:
            if not isinstance(error, tr.TaskError):
                raise AssertionError(f"a reaction reported {error!r}")
        now += rng.choice([0.0, 0.1, 1.0, 30.0])


def _seeded(data: bytes) -> random.Random:
    return random.Random(hashlib.sha256(data).digest())


def run_program(data: bytes) -> None:
    """Loads a (mutated) program; if it loads, runs it.

    Raises:
        ProgramError: when it does not load (after checking its positions).
        EvalError: when ``++`` updates keep changing the beliefs (see :meth:`Agent.react`).
        AssertionError: for an error outside the text, or a reaction's non-TaskError.
    """
    text = data.decode("utf-8", errors="replace")
    try:
        program = tr.load(text, "<fuzz>")
    except tr.ProgramError as exc:
        check_positions(exc, text)
        raise
    exercise(program, _seeded(data))


def _generate_program(rng: random.Random) -> bytes:
    return mutate(rng, rng.choice(PROGRAMS))


# ---------------------------------------------------------------------------------------------
# Queries


_QUERY_PROGRAM = _ROOT / "tests" / "python" / "tr" / "oracle" / "two_arm_towers.qlg"
_QUERY_PERCEPTS = (
    "on_table(a, left_table)",
    "on_table(b, shared_table)",
    "on(c, a)",
    "holding(right, d)",
)
QUERIES: tuple[bytes, ...] = (
    b"on(X, Y)",
    b"on_table(X, T) & not on(_, X)",
    b"X = [B :: on_table(B, _)]",
    b"append(X, [a], [b, a])",
    b"member(X, [a, b, c]) & X \\= b",
    b"forall B (on(B, _) => on_table(_, _))",
    b"L = [a, b, c] & L =? [F,.._] <>? R",
    b"X = 1 + 2 * 3 & X > 5",
    b"once (on(X, _) ; true)",
    b"holding(A, B) & B @< z",
)
_query_program: list[tr.Program] = []


def _query_agent() -> tr.Agent:
    if not _query_program:
        _query_program.append(tr.load_file(_QUERY_PROGRAM))
    agent = tr.Agent(_query_program[0])
    agent.set_percepts(_QUERY_PERCEPTS)
    return agent


def run_query(data: bytes) -> None:
    """Runs a (mutated) query on the two-arm towers program with a few percepts.

    Raises:
        SourceError: when the query does not parse or check.
        EvalError: when it fails at run time.
    """
    _query_agent().query(data.decode("utf-8", errors="replace"))


def _generate_query(rng: random.Random) -> bytes:
    return mutate(rng, rng.choice(QUERIES), QUERIES)


def _target(
    name: str,
    generate: Callable[[random.Random], bytes],
    run: Callable[[bytes], None],
    expected: tuple[type[BaseException], ...],
    seeds: tuple[bytes, ...],
) -> Target:
    return Target(name, generate, run, expected, seeds, time_limit=10.0, memory_limit=2 << 30)


TARGETS = [
    _target("tr.load", _generate_program, run_program, (tr.ProgramError, tr.EvalError), PROGRAMS),
    _target("tr.query", _generate_query, run_query, (SourceError, tr.EvalError), QUERIES),
]
