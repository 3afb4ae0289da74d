"""Loading a TeleoR program: parse, check, compile, and the immutable :class:`Program`.

A :class:`Program` is the model half of the interpreter (the agent's state is the other
half): its declarations, its compiled relations and functions, and its TR procedures ready
to evaluate. It never changes after loading, so any number of agents can share it (one at a
time: the compiled code has a single trail).
"""

from __future__ import annotations

import functools
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from cogbaxter.errors import SourceError, SourcePosition, read_source
from cogbaxter.tr import tree as t
from cogbaxter.tr.beliefs import Beliefs
from cogbaxter.tr.checker import Checker, check, goal_vars
from cogbaxter.tr.compiler import CompileError, Compiler, Machine, flatten
from cogbaxter.tr.parser import parse, parse_expr, parse_goal
from cogbaxter.tr.procedures import ProcedureCode, compile_procedures
from cogbaxter.tr.runtime import EvalError, deep_recursion
from cogbaxter.tr.symbols import PRELUDE, Key, Symbols, build_symbols
from cogbaxter.tr.terms import (
    NIL,
    QString,
    Term,
    atom,
    format_term,
    intern_term,
    list_items,
    make_list,
)


class ProgramError(SourceError):
    """Every load-time error of a program; ``str()`` lists them all.

    Attributes:
        errors: the individual errors in source order (each a :class:`SourceError`).
    """

    def __init__(self, errors: list[SourceError]) -> None:
        self.errors = sorted(errors, key=lambda e: (e.position.line, e.position.column))
        first = self.errors[0]
        super().__init__(first.message, first.position, first.line_text)

    def _render(self) -> str:
        parts = [SourceError._render(error) for error in self.errors]
        count = len(self.errors)
        return "\n".join(parts) + f"\n{count} error{'s' if count != 1 else ''}"


class TermError(SourceError, ValueError):
    """A term given as text (a task call, a percept) that does not parse or is not ground.

    Located in that text like every :class:`SourceError`, and a ``ValueError`` like every
    other bad argument of the agent's methods.
    """


@dataclass(frozen=True)
class Skipped:
    """A construct that was skipped because it is outside the supported subset."""

    what: str
    position: SourcePosition

    def __str__(self) -> str:
        return f"{self.position}: skipped unsupported {self.what}"


@dataclass(frozen=True)
class Summary:
    """What a program declares (for ``cogbaxter tr check``)."""

    procedures: tuple[str, ...]
    relations: tuple[str, ...]
    functions: tuple[str, ...]
    percepts: tuple[str, ...]
    actions: tuple[str, ...]
    resources: bool

    def __str__(self) -> str:
        def line(label: str, names: tuple[str, ...]) -> str:
            return f"{label} ({len(names)}): {', '.join(names) if names else '-'}"

        return "\n".join(
            [
                line("procedures", self.procedures),
                line("relations", self.relations),
                line("functions", self.functions),
                line("percepts", self.percepts),
                line("actions", self.actions),
            ]
        )


def _position(source: str, text: str, offset: int) -> SourcePosition:
    return SourceError.at("", source, text, offset).position


_PRELUDE_TREE: t.ProgramTree | None = None


def _prelude() -> t.ProgramTree:
    global _PRELUDE_TREE  # noqa: PLW0603 - parsed once per process
    if _PRELUDE_TREE is None:
        tree, errors = parse(PRELUDE, "<prelude>")
        assert not errors, errors
        _PRELUDE_TREE = tree
    return _PRELUDE_TREE


@dataclass
class Program:
    """A loaded, checked and compiled TeleoR program.

    Use :func:`load` or :func:`load_file`; start tasks on it through an
    :class:`~cogbaxter.tr.agent.Agent`.

    Attributes:
        source: the file name (or ``<string>``).
        text: the program text.
        symbols: declarations and definitions.
        machine: the compiled relations and functions.
        procedures: the compiled TR procedures, by ``(name, arity)``.
        warnings: constructs skipped because they are unsupported.
    """

    source: str
    text: str
    symbols: Symbols
    machine: Machine
    procedures: dict[Key, ProcedureCode]
    warnings: tuple[Skipped, ...]
    initial_facts: tuple[tuple[int, tuple[Term, ...]], ...]
    _compiler: Compiler = field(repr=False)
    _query_cache: dict[str, Any] = field(default_factory=dict, repr=False)
    _term_cache: dict[str, Term] = field(default_factory=dict, repr=False)

    @functools.cached_property
    def has_atomic(self) -> bool:
        """Whether tasks share resources through ``tel_atomic`` procedures."""
        return self.symbols.has_atomic

    def summary(self) -> Summary:
        """Names of the procedures, relations, functions, percepts and actions declared."""
        symbols = self.symbols

        def names(keys: Iterator[Key]) -> tuple[str, ...]:
            return tuple(sorted(f"{name}/{arity}" for name, arity in keys))

        return Summary(
            procedures=tuple(
                sorted(f"{k[0]}/{k[1]} ({info.kind})" for k, info in symbols.procedures.items())
            ),
            relations=names(
                k
                for k, i in symbols.relations.items()
                if i.kind in ("rel", "dyn") and not i.builtin
            ),
            functions=names(k for k, i in symbols.functions.items() if not i.builtin),
            percepts=names(k for k, i in symbols.relations.items() if i.kind == "percept"),
            actions=names(iter(symbols.actions)),
            resources=symbols.resource_type is not None,
        )

    def declares_percept(self, name: str, arity: int) -> bool:
        """Whether the program declares ``tel_percept name(...)`` with ``arity`` arguments."""
        info = self.symbols.relations.get((name, arity))
        return info is not None and info.kind == "percept"

    def new_beliefs(self) -> Beliefs:
        """An empty belief store with the program's initial ``dyn`` facts."""
        beliefs = Beliefs(self.machine.relation_arities)
        for relation, fact in self.initial_facts:
            beliefs.add(relation, fact, front=False)
        beliefs.refresh()
        return beliefs

    # -- terms ----------------------------------------------------------------------------

    def term(self, text: str) -> Term:
        """Parses a ground term written in TeleoR syntax, e.g. ``on(a, b)``.

        Atoms are written as in TeleoR (``a``, ``'A'``); facts may also be given as terms
        (``("on", "a", "b")``) wherever the API takes them.

        Raises:
            TermError: on a syntax error, a variable, or a function call.
        """
        found = self._term_cache.get(text)
        if found is None:
            try:
                found = ground_term(parse_expr(text, "<term>"), text)
            except SourceError as exc:
                raise TermError(exc.message, exc.position, exc.line_text) from None
            if len(self._term_cache) < 100_000:  # percepts repeat: parse each text once
                self._term_cache[text] = found
        return found

    def fact(self, value: Term | str) -> tuple[int, tuple[Term, ...]]:
        """``(relation number, arguments)`` of a ground percept or dyn fact, given as text
        (``"on(a, b)"``) or as a term (``("on", "a", "b")``).

        Raises:
            ValueError: if the relation is not a declared percept or dyn relation, the fact is
                not ground, or an argument is outside its declared type.
        """
        term = self.term(value) if isinstance(value, str) else intern_term(value)
        if type(term) is str and term is not NIL:
            key: Key = (term, 0)
            args: tuple[Term, ...] = ()
        elif type(term) is tuple and term[0] not in ("[|]", "$tuple"):
            key = (term[0], len(term) - 1)
            args = term[1:]
        else:
            raise ValueError(f"not a fact: {format_term(term)}")
        relation = self.machine.relation_ids.get(key)
        if relation is None:
            raise ValueError(f"{key[0]}/{key[1]} is not a declared percept or dyn relation")
        info = self.symbols.relations[key]
        for position, (arg, kind) in enumerate(zip(args, info.types, strict=True), start=1):
            if not kind.contains(arg):
                raise ValueError(
                    f"argument {position} of {format_term(term)} is not of type {kind}"
                )
        return relation, tuple(args)

    def fact_term(self, relation: int, args: tuple[Term, ...]) -> Term:
        """The term of a stored fact."""
        for key, number in self.machine.relation_ids.items():
            if number == relation:
                return key[0] if key[1] == 0 and not args else (key[0], *args)
        raise ValueError(f"no relation {relation}")

    # -- queries --------------------------------------------------------------------------

    def relation(self, key: Key) -> Any:
        """The compiled function of relation ``key`` (success-continuation convention)."""
        return self.machine.ns[self._compiler.relation_function(key)]

    def compile_query(self, text: str) -> tuple[Any, list[str]]:
        """Compiles a query (cached).

        Returns:
            A function returning the values of the query's variables at its first solution
            (a tuple, or None when there is none), and the variables' names.

        Raises:
            SourceError: if the query does not parse or check.
        """
        found = self._query_cache.get(text)
        if found is None:
            goal, names = self._parse_query(text)
            found = (self._compiler.query(goal, [], names), names)
            self._query_cache[text] = found
        return found  # type: ignore[no-any-return]

    def solutions(self, text: str) -> tuple[list[str], list[tuple[Term, ...]]]:
        """The variables of a query and the values they take at every solution, in order.

        The caller binds the machine's belief store first (see :meth:`Machine.bind`).

        Raises:
            SourceError: if the query does not parse or check.
        """
        key = "$all " + text
        found = self._query_cache.get(key)
        if found is None:
            goal, names = self._parse_query(text)
            template = t.ListExpr(tuple(t.Var(name, 0) for name in names), None, 0)
            answers = t.Var("$answers", 0)
            goal = t.Compare("=", answers, t.Comprehension(template, (), goal, 0), 0)
            found = (self._compiler.query(goal, [], ["$answers"]), names)
            self._query_cache[key] = found
        function, names = found
        (answers_list,) = function()
        rows = [tuple(list_items(row) or ()) for row in list_items(answers_list) or []]
        return names, rows

    def _parse_query(self, text: str) -> tuple[t.Goal, list[str]]:
        goal = parse_goal(text, "<query>")
        names = list(dict.fromkeys(v.name for v in goal_vars(goal)))
        checker = Checker(self.symbols, "<query>", text)
        checker.goal(goal, set())
        if checker.errors:
            raise ProgramError(checker.errors)
        return goal, names


def ground_term(expr: t.Expr, text: str) -> Term:
    """The value of a ground syntax-tree term (atoms interned).

    Raises:
        SourceError: for variables, operators and function calls.
    """
    if isinstance(expr, t.Atom):
        return atom(expr.name)
    if isinstance(expr, t.Num):
        return expr.value
    if isinstance(expr, t.Str):
        return QString(expr.value)
    if isinstance(expr, t.Compound):
        return (atom(expr.name), *(ground_term(arg, text) for arg in expr.args))
    if isinstance(expr, t.ListExpr):
        if expr.tail is not None:
            raise SourceError.at("a ground term cannot have a list tail", "<term>", text, expr.pos)
        return make_list([ground_term(item, text) for item in expr.items])
    if isinstance(expr, t.TupleExpr):
        return ("$tuple", *(ground_term(item, text) for item in expr.items))
    what = "a variable" if isinstance(expr, t.Var) else "an expression"
    raise SourceError.at(
        f"expected a ground term, found {what}", "<term>", text, getattr(expr, "pos", 0)
    )


def check_text(
    text: str, source: str = "<string>", skip_unsupported: bool = False
) -> tuple[list[SourceError], list[Skipped], Symbols, t.ProgramTree]:
    """Parses and checks a program without compiling it.

    Returns:
        The errors (unsupported constructs count as errors unless ``skip_unsupported``),
        the warnings for skipped constructs, the symbol table and the syntax tree.
    """
    tree, errors = parse(text, source)
    warnings: list[Skipped] = []
    unsupported = [item for item in tree.items if isinstance(item, t.Unsupported)]
    unsupported += list(tree.unsupported)
    for item in unsupported:
        position = _position(source, text, item.pos)
        if skip_unsupported:
            warnings.append(Skipped(item.what, position))
        else:
            errors.append(
                SourceError.at(
                    f"unsupported: {item.what} (outside the supported TeleoR subset; load with "
                    "skip_unsupported to skip it)",
                    source,
                    text,
                    item.pos,
                )
            )
    kept = tuple(item for item in tree.items if not isinstance(item, t.Unsupported))
    tree = t.ProgramTree(tree.source, tree.text, kept, ())
    symbols = build_symbols(tree, _prelude())
    check(symbols)
    errors.extend(symbols.errors)
    return errors, warnings, symbols, tree


def load(text: str, source: str = "<string>", skip_unsupported: bool = False) -> Program:
    """Loads a program from text.

    Args:
        text: the program.
        source: the name used in error messages (a file name).
        skip_unsupported: skip constructs outside the supported subset (agent messaging,
            QuLog action rules, ...) with a warning instead of failing.

    Raises:
        ProgramError: with every load-time error (a :class:`SourceError`).
    """
    errors, warnings, symbols, _ = check_text(text, source, skip_unsupported)
    if errors:
        raise ProgramError(errors)
    compiler = Compiler(symbols)
    try:
        with deep_recursion():  # constants may be long lists, compared when pooled
            machine = compiler.compile_program()
            procedures = compile_procedures(symbols, compiler)
            initial = tuple(compiler.initial_dyn_facts())
    except CompileError as exc:
        raise ProgramError([SourceError.at(str(exc), source, text, exc.pos)]) from exc
    return Program(source, text, symbols, machine, procedures, tuple(warnings), initial, compiler)


def load_file(path: str | Path, skip_unsupported: bool = False) -> Program:
    """Loads a program from a file.

    Raises:
        CogbaxterError: if the file cannot be read.
        ProgramError: with every load-time error.
    """
    return load(read_source(path), str(path), skip_unsupported)


__all__ = [
    "EvalError",
    "Program",
    "ProgramError",
    "Skipped",
    "Summary",
    "TermError",
    "check_text",
    "flatten",
    "ground_term",
    "load",
    "load_file",
]
