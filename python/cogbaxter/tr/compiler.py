"""The deductive engine's compiler: relations, functions and guards to Python source.

Every relation becomes one Python function ``P(a0, ..., k)`` that calls the continuation
``k()`` once per solution, with the solution's bindings in place, and returns ``None`` when
it has no more solutions (the usual success-continuation scheme). A continuation that
wants no more solutions returns something else (:data:`~cogbaxter.tr.runtime.STOP`, or a
guard's answer tuple), which every choice point passes straight up. Only barriers (guards,
``not``, ``once``, a rule's ``::`` part) create such continuations, and each one sees only
its own, so one constant suffices.

What makes the code fast enough for a million logical inferences per second in CPython:

* head unification is specialised per clause: an argument that is a first occurrence of a
  variable is just a Python local; a constant or structure is matched in place, or built
  and bound when the argument is an unbound variable;
* first-argument indexing dispatches on the first argument's type and functor, so a
  deterministic call creates no choice point and records no trail mark;
* a clause's last call to its own relation, with no choice point left, loops instead of
  recursing;
* variables are one-element lists bound in place; the only per-call allocations are new
  variable cells, new structures and the closures of non-final body goals.

Facts of dynamic relations (percepts, ``dyn``) and fact-only relations are looked up in a
:class:`~cogbaxter.tr.beliefs.RelationFacts` through its per-argument index. Lookups of
dynamic relations record what they read (relation and bound arguments) so the TR evaluator
knows which belief changes can affect a task.
"""

from __future__ import annotations

import math
import re
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from typing import Any

from cogbaxter.tr import runtime
from cogbaxter.tr import tree as t
from cogbaxter.tr.beliefs import RelationFacts
from cogbaxter.tr.checker import expr_vars, goal_vars
from cogbaxter.tr.machine import Machine
from cogbaxter.tr.symbols import Key, Symbols
from cogbaxter.tr.terms import (
    CONS,
    NIL,
    TUPLE,
    QString,
    Term,
    atom,
    deref,
    make_list,
    resolve,
)
from cogbaxter.tr.types import AnyType, Builtin, EnumType, RangeType, Type

_PY_COMPARE = {
    "<": "<",
    "=<": "<=",
    ">": ">",
    ">=": ">=",
    "@<": "<",
    "@=<": "<=",
    "@>": ">",
    "@>=": ">=",
}


class CompileError(Exception):
    """A construct the compiler cannot translate (the checker reports these first)."""

    def __init__(self, message: str, pos: int) -> None:
        super().__init__(message)
        self.pos = pos


# ---------------------------------------------------------------------------------------------
# Code buffer and variable environments


# Names rebound for every evaluation (Machine.bind) stay globals; these never change.
_FIXED_NAMES = re.compile(
    r"\b(K\d+|TYPE\d+|SF_\w+|OP_\w+|BF_\w+|TR|TP|unify|CONS|NIL|TUPLE|STOP|STOPK|EMPTYK|resolve|"
    r"deref|IS_GROUND|identical|NUM|ORDER|make_list|list_of|nomatch|EvalError|EMPTY|GENERIC|"
    r"TAIL|endless|type|len)\b"
)


_HOIST_DEPTH = 32
"""Indentation from which nested closures become top-level functions: Python refuses more
than 100 levels, and each goal of a conjunction, each ``not`` and each comprehension nests
its continuation one level deeper."""

_INLINE_LIST = 16
"""Longer lists are built by a call: written out, each element nests one bracket deeper, and
Python's parser gives up at a few hundred."""

_IDENTIFIER = re.compile(r"\b[A-Za-z_]\w*")
_PARAMETERS = frozenset({"k", *(f"a{i}" for i in range(256)), *(f"i{i}" for i in range(256))})


class _Code:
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


class _Env:
    """Maps QuLog variables to Python names and tracks which are assigned so far."""

    def __init__(self, code: _Code) -> None:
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
class _Ctx:
    """Where generated goal code sits.

    fail: the statement that abandons the current alternative.
    tail: a final call's result is returned (no later alternative here).
    toplevel: the code is in the relation function itself (not in a nested def), so a last
        self-call may loop.
    """

    fail: str
    tail: bool
    toplevel: bool


_CLOSURE = _Ctx("return None", True, False)


def identifier(name: str) -> str:
    """``name`` as a Python identifier, one-to-one: ASCII letters and digits stay, ``_``
    becomes ``__`` and any other character ``_<hex code>_`` (so ``a-b`` and ``a_b`` differ)."""
    return "".join(
        ch if ch.isascii() and ch.isalnum() else "__" if ch == "_" else f"_{ord(ch):x}_"
        for ch in name
    )


# ---------------------------------------------------------------------------------------------
# Goal normalisation


def flatten(goal: t.Goal | None) -> list[t.Goal]:
    """A goal as a flat list of conjuncts (``exists`` is transparent)."""
    if goal is None:
        return []
    if isinstance(goal, t.Conj):
        return [g for inner in goal.goals for g in flatten(inner)]
    if isinstance(goal, t.Exists):
        return flatten(goal.goal)
    return [goal]


def _vars_of_goals(goals: list[t.Goal]) -> list[str]:
    seen: dict[str, None] = {}
    for goal in goals:
        for var in goal_vars(goal):
            seen.setdefault(var.name, None)
    return list(seen)


def _expr_var_names(expr: t.Expr) -> list[str]:
    return list(dict.fromkeys(var.name for var in expr_vars(expr)))


# ---------------------------------------------------------------------------------------------
# The compiler


def _may_be_compound(kind: Type) -> bool:
    resolved = kind
    while hasattr(resolved, "resolve"):
        resolved = resolved.resolve()  # type: ignore[attr-defined]
    if isinstance(resolved, EnumType | RangeType):
        return False
    if isinstance(resolved, Builtin):
        return resolved.name in ("num", "atomic")  # floats are looked up the slow way
    if isinstance(resolved, AnyType):
        return True
    return resolved.finite_values() is None


class Compiler:
    """Translates a checked program (its :class:`Symbols`) into a :class:`Machine`."""

    def __init__(self, symbols: Symbols, machine: Machine | None = None) -> None:
        self.symbols = symbols
        self.machine = machine or Machine()
        self.code = _Code()
        self.constants: dict[Any, str] = {}
        self.pred_names: dict[Key, str] = {}
        self.static_facts: dict[Key, RelationFacts] = {}
        self.type_tests: dict[str, str] = {}
        self.current_key: Key | None = None
        self.tco_allowed = False

    # -- names and constants --------------------------------------------------------------

    def const(self, value: Term) -> str:
        if type(value) is int or type(value) is float:
            if type(value) is float and not math.isfinite(value):
                pass
            else:
                return repr(value)
        key = (type(value), value) if not isinstance(value, list) else id(value)
        name = self.constants.get(key)
        if name is None:
            name = f"K{len(self.constants)}"
            self.constants[key] = name
            self.machine.ns[name] = value
        return name

    def _mangle(self, prefix: str, key: Key) -> str:
        return f"{prefix}_{identifier(key[0])}_{key[1]}_{len(self.pred_names)}"

    def relation_function(self, key: Key) -> str:
        """The Python name that implements calls to relation ``key``."""
        found = self.pred_names.get(key)
        if found is not None:
            return found
        info = self.symbols.relations.get(key)
        if info is not None and info.kind == "native":
            name = f"N_{key[0]}"
        elif key in self.machine.relation_ids:
            name = f"B{self.machine.relation_ids[key]}"
        elif key in self.static_facts:
            name = self._mangle("S", key)
        else:
            name = self._mangle("P", key)
        self.pred_names[key] = name
        return name

    def function_name(self, key: Key) -> str:
        if key in self.symbols.functions and not self.symbols.functions[key].builtin:
            return f"F_{identifier(key[0])}_{key[1]}"
        if key == ("now", 0):
            return "NOW"
        if key in runtime.BUILTIN_FUNCTIONS:
            return f"BF_{key[0]}_{key[1]}"
        raise CompileError(f"undefined function {key[0]}/{key[1]}", 0)

    # -- program --------------------------------------------------------------------------

    def compile_program(self) -> Machine:
        """Compiles every relation and function; returns the machine."""
        symbols = self.symbols
        machine = self.machine
        for key, info in symbols.relations.items():
            if info.kind in ("percept", "dyn"):
                machine.relation_ids[key] = len(machine.relation_arities)
                machine.relation_arities.append(key[1])
        for key, rules in symbols.rules.items():
            info = symbols.relations.get(key)
            if info is not None and info.kind == "dyn":
                continue
            if all(rule.commit is None and rule.body is None for rule in rules):
                facts = self._static_facts(rules)
                if facts is not None:
                    self.static_facts[key] = facts
        for key in machine.relation_ids:
            self.lookup(key, dynamic=True)
        for key, facts in self.static_facts.items():
            self.machine.ns[f"SF_{self.relation_function(key)}"] = facts
            self.lookup(key, dynamic=False)
        for key, rules in symbols.rules.items():
            if key in self.static_facts or key in machine.relation_ids:
                continue
            self.relation(key, rules)
        for key, info in symbols.relations.items():
            if info.kind == "rel" and key not in symbols.rules:
                self.relation(key, [])  # declared without rules: it has no solutions
        for key, rules in symbols.function_rules.items():
            self.function(key, rules)
        self.finish()
        return machine

    def _static_facts(self, rules: list[t.RelRule]) -> RelationFacts | None:
        facts = RelationFacts(len(rules[0].head.args))
        for number, rule in enumerate(rules):
            try:
                fact = tuple(static_value(arg) for arg in rule.head.args)
            except _NotStaticError:
                return None
            facts.keys.setdefault(fact, number)
        facts.refresh()
        return facts

    def initial_dyn_facts(self) -> list[tuple[int, tuple[Term, ...]]]:
        """The facts a program gives for its ``dyn`` relations (its initial beliefs)."""
        found = []
        for key, rules in self.symbols.rules.items():
            info = self.symbols.relations.get(key)
            if info is None or info.kind != "dyn":
                continue
            relation = self.machine.relation_ids[key]
            for rule in rules:
                try:
                    found.append((relation, tuple(static_value(a) for a in rule.head.args)))
                except _NotStaticError as exc:
                    raise CompileError("a dyn fact must be ground", rule.pos) from exc
        return found

    def finish(self) -> None:
        """Executes the generated source in the machine's namespace."""
        source = "\n".join(self.code.lines + self.code.hoisted) + "\n"
        self.machine.source += source
        exec(compile(source, "<teleor>", "exec"), self.machine.ns)
        self.code.lines = []
        self.code.hoisted = []

    # -- fact lookups ---------------------------------------------------------------------

    def lookup(self, key: Key, dynamic: bool) -> None:
        """Generates the lookup function of a dynamic or fact-only relation."""
        code = self.code
        name = self.relation_function(key)
        arity = key[1]
        args = [f"a{i}" for i in range(arity)]
        info = self.symbols.relations.get(key)
        types = info.types if info is not None else ()
        compound = [(_may_be_compound(types[i]) if i < len(types) else True) for i in range(arity)]
        start = len(code.lines)
        code.emit(f"def {name}({', '.join([*args, 'k'])}):")
        with code.indent():
            source = f"BSP[{self.machine.relation_ids[key]}]" if dynamic else f"SF_{name}"
            code.emit(f"rf = {source}")
            if arity == 0:
                if dynamic:
                    code.emit(f"DA(({self.machine.relation_ids[key]},))")
                code.emit("return k() if () in rf.keys else None")
                code.bind_fast_locals(start)
                code.emit("")
                return
            for arg in args:
                code.deref_into(arg, arg)
            for i, arg in enumerate(args):
                code.emit(f"u{i} = type({arg}) is list")
            # A structure where the type admits none (passed through a variable of a wider
            # type) matches no fact; it may hold unbound variables, so it cannot be hashed.
            misfits = [f"type({arg}) is tuple" for i, arg in enumerate(args) if not compound[i]]
            if misfits:
                code.emit(f"if {' or '.join(misfits)}: return None")
            slow = [
                f"type({arg}) is tuple or type({arg}) is float"
                for i, arg in enumerate(args)
                if compound[i]
            ]
            if dynamic:
                parts = [f"None if u{i} else {arg}" for i, arg in enumerate(args)]
                if slow:
                    code.emit(f"if {' or '.join(slow)}:")
                    with code.indent():
                        keys = [
                            f"None if u{i} or type({arg}) is tuple and not IS_GROUND({arg})"
                            f" else {arg}"
                            for i, arg in enumerate(args)
                        ]
                        code.emit(f"DA(({self.machine.relation_ids[key]}, {', '.join(keys)}))")
                        code.emit(f"return GENERIC(rf, ({', '.join(args)},), k)")
                code.emit(f"DA(({self.machine.relation_ids[key]}, {', '.join(parts)}))")
            elif slow:
                code.emit(f"if {' or '.join(slow)}:")
                with code.indent():
                    code.emit(f"return GENERIC(rf, ({', '.join(args)},), k)")
            all_bound = " and ".join(f"not u{i}" for i in range(arity))
            code.emit(f"if {all_bound}:")
            with code.indent():
                code.emit(f"return k() if ({', '.join(args)},) in rf.keys else None")
            for i, arg in enumerate(args):
                keyword = "if" if i == 0 else "elif"
                code.emit(f"{keyword} not u{i}:")
                with code.indent():
                    code.emit(f"cands = rf.index[{i}].get({arg}, EMPTY)")
            code.emit("else:")
            with code.indent():
                code.emit("cands = rf.ordered")
            code.emit("m = len(TR)")
            code.emit("for f in cands:")
            with code.indent():
                code.emit("if u0:")
                with code.indent():
                    code.emit("a0[0] = f[0]")
                    code.emit("TP(a0)")
                for i in range(1, arity):
                    code.emit(f"if u{i} and not unify(a{i}, f[{i}]):")
                    with code.indent():
                        code.undo("m")
                        code.emit("continue")
                code.emit("r = k()")
                code.emit("if r is not None: return r")
                code.undo("m")
            code.emit("return None")
        code.bind_fast_locals(start)
        code.emit("")

    # -- relations ------------------------------------------------------------------------

    def relation(self, key: Key, rules: list[t.RelRule]) -> None:
        code = self.code
        name = self.relation_function(key)
        arity = key[1]
        info = self.symbols.relations.get(key)
        if info is not None and info.memo:
            # The wrapper remembers the answers of the compiled rules (named *_rules).
            bound = tuple(i for i, mode in enumerate(info.modes[0]) if mode == "!")
            params = [f"a{i}" for i in range(arity)]
            code.emit(f"def {name}({', '.join([*params, 'k'])}):")
            with code.indent():
                args = f"({', '.join(params)},)" if params else "()"
                code.emit(f"return MEMO.relation({key!r}, {name}_rules, {bound!r}, {args}, k)")
            code.emit("")
            name = f"{name}_rules"
        params = [f"a{i}" for i in range(arity)]
        self.current_key = key
        self.tco_allowed = any(self._tco_candidate(rule, key) for rule in rules) and not (
            info is not None and info.memo
        )
        start = len(code.lines)
        code.emit(f"def {name}({', '.join([*params, 'k'])}):")
        with code.indent():
            if self.tco_allowed:
                # Bounded, so that r(X) <= r(X) ends in an error instead of looping for ever.
                code.emit("for _ in TAIL:")
                with code.indent():
                    self._dispatch(rules, params, self._clause)
                code.emit(f"raise endless({self.const(key[0])}, {key[1]})")
            else:
                self._dispatch(rules, params, self._clause)
        code.bind_fast_locals(start)
        code.emit("")
        self.current_key = None
        self.tco_allowed = False

    def _tco_candidate(self, rule: t.RelRule, key: Key) -> bool:
        body = flatten(rule.body) if rule.body is not None else []
        if not body:
            return False
        last = body[-1]
        if not (isinstance(last, t.Call) and (last.name, len(last.args)) == key):
            return False
        return all(self._inline(goal) for goal in body[:-1])

    def _dispatch(
        self,
        rules: list[Any],
        params: list[str],
        clause: Callable[[Any, _Ctx, tuple[str, int] | None], None],
        exhausted: str = "return None",
    ) -> None:
        """First-argument indexing, then the chain of clauses that may match.

        ``exhausted`` runs when no clause applies (functions raise instead of failing).
        """
        code = self.code

        def chain(chosen: list[Any], known: tuple[str, int] | None) -> None:
            self._chain(chosen, known, clause, exhausted)

        if not params:
            chain(rules, None)
            return
        keys = [_index_key(rule.head.args[0]) for rule in rules]
        if all(k is None for k in keys):
            chain(rules, None)
            return
        code.deref_into("a0", "a0")
        code.emit("if type(a0) is list:")
        with code.indent():
            chain(rules, None)
        functors = list(dict.fromkeys(k[1:] for k in keys if k is not None and k[0] == "f"))
        constants = list(dict.fromkeys(k[1:] for k in keys if k is not None and k[0] == "c"))
        generic = [rule for rule, k in zip(rules, keys, strict=True) if k is None]
        if functors:
            code.emit("elif type(a0) is tuple:")
            with code.indent():
                code.emit("_f = a0[0]")
                if any(name is not CONS for name, _ in functors):
                    code.emit("_n = len(a0)")
                for index, (functor_name, arity) in enumerate(functors):
                    keyword = "if" if index == 0 else "elif"
                    code.emit(f"{keyword} {self._functor_test('_f', '_n', functor_name, arity)}:")
                    with code.indent():
                        chosen = [
                            rule
                            for rule, k in zip(rules, keys, strict=True)
                            if k is None or k == ("f", functor_name, arity)
                        ]
                        chain(chosen, (functor_name, arity))
                code.emit("else:")
                with code.indent():
                    chain(generic, None)
        if constants:
            code.emit("else:")
            with code.indent():
                for index, (kind, value) in enumerate(constants):
                    keyword = "if" if index == 0 else "elif"
                    check = f"a0 == {self.const(value)}"
                    if kind is int or kind is float:
                        check += f" and type(a0) is {kind.__name__}"
                    code.emit(f"{keyword} {check}:")
                    with code.indent():
                        chosen = [
                            rule
                            for rule, k in zip(rules, keys, strict=True)
                            if k is None or k == ("c", kind, value)
                        ]
                        chain(chosen, ("$constant", 0))
                code.emit("else:")
                with code.indent():
                    chain(generic, None)
        else:
            code.emit("else:")
            with code.indent():
                chain(generic, None)

    def _chain(
        self,
        rules: list[Any],
        known: tuple[str, int] | None,
        clause: Callable[[Any, _Ctx, tuple[str, int] | None], None],
        exhausted: str,
    ) -> None:
        code = self.code
        if not rules:
            code.emit(exhausted)
            return
        mark = None
        if len(rules) > 1:
            mark = code.fresh("_m")
            code.emit(f"{mark} = len(TR)")
        for index, rule in enumerate(rules):
            if index < len(rules) - 1:
                code.emit("while True:")
                with code.indent():
                    clause(rule, _Ctx("break", False, True), known)
                assert mark is not None
                code.undo(mark)
            else:
                clause(rule, _Ctx(exhausted, True, True), known)

    def _clause(self, rule: t.RelRule, ctx: _Ctx, known: tuple[str, int] | None) -> None:
        env = _Env(self.code)
        self._match_head(rule.head.args, env, ctx.fail, known, build=True)
        goals = flatten(rule.body)
        if rule.commit is not None:
            self._commit(flatten(rule.commit), env, ctx.fail)
            ctx = _Ctx("return None", True, ctx.toplevel and ctx.tail)
        self.goals(goals, env, "k", ctx)

    def _match_head(
        self,
        args: tuple[t.Expr, ...],
        env: _Env,
        fail: str,
        known: tuple[str, int] | None,
        build: bool,
    ) -> None:
        for index, pattern in enumerate(args):
            source = f"a{index}"
            if index == 0 and known is not None:
                self._match_known(source, pattern, env, fail, build)
            else:
                self.match(source, pattern, env, fail, build)

    def _match_known(self, source: str, pattern: t.Expr, env: _Env, fail: str, build: bool) -> None:
        """Matches the first argument, whose functor (or constant) the dispatch checked."""
        if isinstance(pattern, t.Atom | t.Num | t.Str):
            return
        if isinstance(pattern, t.ListExpr):
            pattern = _list_as_cons(pattern)
        if isinstance(pattern, t.Compound | t.TupleExpr):
            args = pattern.args if isinstance(pattern, t.Compound) else pattern.items
            for index, sub in enumerate(args, start=1):
                self._match_element(f"{source}[{index}]", sub, env, fail, build)
        else:
            self.match(source, pattern, env, fail, build)

    def _functor_test(self, head: str, length: str, name: str, arity: int) -> str:
        """A test that a compound term has functor name/arity. Atoms are interned (see
        :func:`~cogbaxter.tr.terms.intern_term`), so the name is compared by identity; a list
        cell needs no arity check."""
        if name is CONS:
            return f"{head} is CONS"
        return f"{head} is {self.const(atom(name))} and {length} == {arity + 1}"

    def _match_element(
        self, element: str, pattern: t.Expr, env: _Env, fail: str, build: bool
    ) -> None:
        """Matches ``element`` (an expression such as ``s[1]``) against ``pattern``."""
        if isinstance(pattern, t.Var) and (pattern.anonymous or not env.seen(pattern.name)):
            if not pattern.anonymous:
                self.code.emit(f"{env.py(pattern.name)} = {element}")
                env.mark(pattern.name)
            return
        name = self.code.fresh("_a")
        self.code.emit(f"{name} = {element}")
        self.match(name, pattern, env, fail, build)

    def _commit(self, goals: list[t.Goal], env: _Env, fail: str) -> None:
        if all(self._inline(goal) for goal in goals):
            for goal in goals:
                self.inline(goal, env, fail)
            return
        self._barrier(goals, env, keep=True)
        self.code.emit(f"if _r is None: {fail}")

    def _barrier(self, goals: list[t.Goal], env: _Env, keep: bool) -> None:
        """Runs ``goals`` to their first solution; leaves the result in ``_r``.

        With ``keep`` the solution's bindings stay (once, ``::``); variables first met here
        get their cells beforehand so the code after the barrier can see them.
        """
        code = self.code
        if keep:
            for name in _vars_of_goals(goals):
                if not env.seen(name):
                    code.emit(f"{env.py(name)} = [None]")
                    env.mark(name)
            saved: dict[str, str | None] = {}
        else:
            saved = env.localise({n for n in _vars_of_goals(goals) if not env.seen(n)})
        if len(goals) == 1 and isinstance(goals[0], t.Call) and not self._inline(goals[0]):
            function, args = self._call_parts(goals[0], env)
            code.emit(f"_r = {function}({', '.join([*args, 'STOPK'])})")
        else:
            inner = code.fresh("_g")
            with code.closure(inner, [], env.visible()):
                self.goals(goals, env, "STOPK", _CLOSURE)
            code.emit(f"_r = {inner}()")
        env.restore(saved)

    # -- functions ------------------------------------------------------------------------

    def function(self, key: Key, rules: list[t.FunRule]) -> None:
        code = self.code
        name = self.function_name(key)
        params = [f"a{i}" for i in range(key[1])]
        if self.symbols.functions[key].memo:
            code.emit(f"def {name}({', '.join(params)}):")
            with code.indent():
                args = f"({', '.join(params)},)" if params else "()"
                code.emit(f"return MEMO.function({key!r}, {name}_rules, {args})")
            code.emit("")
            name = f"{name}_rules"
        start = len(code.lines)
        code.emit(f"def {name}({', '.join(params)}):")
        with code.indent():
            code.emit("_fm = len(TR)")
            args = f"({', '.join(params)},)" if params else "()"
            self._dispatch(
                rules,
                params,
                self._function_clause,
                exhausted=f"raise nomatch({self.const(key[0])}, {args})",
            )
        code.bind_fast_locals(start)
        code.emit("")

    def _function_clause(self, rule: t.FunRule, ctx: _Ctx, known: tuple[str, int] | None) -> None:
        code = self.code
        env = _Env(code)
        fail = ctx.fail
        self._match_head(rule.head.args, env, fail, known, build=False)
        if rule.commit is not None:
            commit = flatten(rule.commit)
            if all(self._inline(goal) for goal in commit):
                for goal in commit:
                    self.inline(goal, env, fail)
            else:
                self._barrier(commit, env, keep=True)
                code.emit("if _r is None:")
                with code.indent():
                    code.undo("_fm")
                    code.emit(fail)
        head_vars = {v.name for arg in rule.head.args for v in expr_vars(arg)}
        local = any(name not in head_vars for name in _expr_var_names(rule.value))
        value = self.term(rule.value, env)
        # Head variables alias the caller's (ground) arguments, which the undo below does
        # not touch; only values bound by the '::' guard must be copied out first.
        guarded = rule.commit is not None and not all(
            self._inline(goal) for goal in flatten(rule.commit)
        )
        code.emit(f"_fv = resolve({value})" if local or guarded else f"_fv = {value}")
        code.undo("_fm")
        code.emit("return _fv")

    # -- goals ----------------------------------------------------------------------------

    def _inline(self, goal: t.Goal) -> bool:
        """Whether a goal is deterministic code with no continuation."""
        if isinstance(goal, t.Call):
            return (goal.name in ("true", "false") and not goal.args) or (
                goal.name == "ground" and len(goal.args) == 1
            )
        if isinstance(goal, t.Compare):
            return goal.op != "in"
        return isinstance(goal, t.Not | t.Forall | t.Once | t.TypeTest)

    def goals(self, goals: list[t.Goal], env: _Env, cont: str, ctx: _Ctx) -> None:
        """Code that runs ``goals`` in order and then the continuation ``cont``."""
        code = self.code
        expanded: list[t.Goal] = []
        for goal in goals:
            expanded.extend(self._expand(goal))
        goals = expanded
        while goals and self._inline(goals[0]):
            self.inline(goals[0], env, ctx.fail)
            goals = goals[1:]
        if not goals:
            self.result(f"{cont}()", ctx)
            return
        goal, rest = goals[0], goals[1:]
        if isinstance(goal, t.ListSplit):
            self.list_split(goal, rest, env, cont, ctx)
            return
        assert isinstance(goal, t.Call)
        function, args = self._call_parts(goal, env)
        if not rest:
            key = (goal.name, len(goal.args))
            if (
                ctx.toplevel
                and ctx.tail
                and self.tco_allowed
                and cont == "k"
                and key == self.current_key
            ):
                params = [f"a{i}" for i in range(len(args))]
                if params:
                    code.emit(f"{', '.join(params)} = {', '.join(args)}")
                code.emit("continue")
                return
            self.result(f"{function}({', '.join([*args, cont])})", ctx)
            return
        continuation = code.fresh("_k")
        with code.closure(continuation, [], env.visible(cont)):
            self.goals(rest, env, cont, _CLOSURE)
        self.result(f"{function}({', '.join([*args, continuation])})", ctx)

    def result(self, call: str, ctx: _Ctx) -> None:
        if ctx.tail:
            self.code.emit(f"return {call}")
        else:
            self.code.emit(f"_r = {call}")
            self.code.emit("if _r is not None: return _r")
            self.code.emit(ctx.fail)

    def _expand(self, goal: t.Goal) -> list[t.Goal]:
        """Flattens conjunctions; ``X in L`` becomes a call of the built-in relation."""
        if isinstance(goal, t.Conj | t.Exists):
            return [g for inner in flatten(goal) for g in self._expand(inner)]
        if isinstance(goal, t.Compare) and goal.op == "in":
            return [t.Call("in", (goal.left, goal.right), goal.pos)]
        return [goal]

    def list_split(
        self, goal: t.ListSplit, rest: list[t.Goal], env: _Env, cont: str, ctx: _Ctx
    ) -> None:
        """``L =? P1 :: C1 <>? P2 ...``: the split points of the ground list are enumerated
        natively (``N_split``), in the order nested ``append`` calls would give; each split's
        parts are matched against the patterns and the conditions tested in turn."""
        code = self.code
        subject = self.term(goal.subject, env)
        fixed = tuple(
            len(pattern.items)
            if isinstance(pattern, t.ListExpr) and pattern.tail is None
            else -1
            if isinstance(pattern, t.Var) and pattern.anonymous
            else None
            for pattern, _ in goal.parts
        )
        names = [code.fresh("_p") for _ in goal.parts]
        inner: list[t.Goal] = []
        for (pattern, condition), name in zip(goal.parts, names, strict=True):
            synthetic = f"$part{name}"
            env.names[synthetic] = name
            env.assigned.add(name)
            if not (isinstance(pattern, t.Var) and pattern.anonymous):
                inner.append(t.Compare("=", pattern, t.Var(synthetic, goal.pos), goal.pos))
            inner.extend(flatten(condition))
        continuation = code.fresh("_s")
        with code.closure(continuation, names, env.visible(cont)):
            self.goals(inner + rest, env, cont, _CLOSURE)
        self.result(f"N_split({subject}, {fixed!r}, {continuation})", ctx)

    def _call_parts(self, goal: t.Call, env: _Env) -> tuple[str, list[str]]:
        key = (goal.name, len(goal.args))
        function = "N_in" if key == ("in", 2) else self.relation_function(key)
        args = [self.term(arg, env) for arg in goal.args]
        return function, args

    def inline(self, goal: t.Goal, env: _Env, fail: str) -> None:
        """Code for a deterministic goal; runs ``fail`` when it does not hold."""
        code = self.code
        if isinstance(goal, t.Call):
            if goal.name == "false":
                code.emit(fail)
            elif goal.name == "ground":
                code.emit(f"if not IS_GROUND({self.term(goal.args[0], env)}): {fail}")
            return
        if isinstance(goal, t.Compare):
            self.compare(goal, env, fail)
            return
        if isinstance(goal, t.TypeTest):
            test = self.type_test(goal.type)
            code.emit(f"if not {test}({self.term(goal.term, env)}): {fail}")
            return
        if isinstance(goal, t.Once):
            mark = code.fresh("_m")
            code.emit(f"{mark} = len(TR)")
            self._barrier(flatten(goal.goal), env, keep=True)
            code.emit("if _r is None:")
            with code.indent():
                code.undo(mark)
                code.emit(fail)
            return
        if isinstance(goal, t.Forall):
            inner = t.Not(
                (),
                t.Conj((goal.antecedent, t.Not((), goal.consequent, goal.pos)), goal.pos),
                goal.pos,
            )
            self.inline(inner, env, fail)
            return
        assert isinstance(goal, t.Not)
        mark = code.fresh("_m")
        code.emit(f"{mark} = len(TR)")
        self._barrier(flatten(goal.goal), env, keep=False)
        code.undo(mark)
        code.emit(f"if _r is not None: {fail}")

    def compare(self, goal: t.Compare, env: _Env, fail: str) -> None:
        code = self.code
        op = goal.op
        if op == "=":
            self.unify(goal.left, goal.right, env, fail)
            return
        left = self.term(goal.left, env)
        right = self.term(goal.right, env)
        if op == "\\=":
            mark = code.fresh("_m")
            code.emit(f"{mark} = len(TR)")
            code.emit(f"_u = unify({left}, {right})")
            code.undo(mark)
            code.emit(f"if _u: {fail}")
        elif op == "==":
            code.emit(f"if not identical({left}, {right}): {fail}")
        elif op == "\\==":
            code.emit(f"if identical({left}, {right}): {fail}")
        elif op in ("<", "=<", ">", ">="):
            code.emit(f"if not (NUM({left}) {_PY_COMPARE[op]} NUM({right})): {fail}")
        elif op in ("@<", "@=<", "@>", "@>="):
            code.emit(f"if not (ORDER({left}) {_PY_COMPARE[op]} ORDER({right})): {fail}")
        else:
            raise CompileError(f"comparison {op} is not supported", goal.pos)

    def unify(self, left: t.Expr, right: t.Expr, env: _Env, fail: str) -> None:
        """Code for ``left = right``, binding first-occurrence variables directly."""
        for first, second in ((left, right), (right, left)):
            if isinstance(first, t.Var) and not first.anonymous and not env.seen(first.name):
                if first.name in _expr_var_names(second):
                    break
                if all(env.seen(name) for name in _expr_var_names(second)):
                    value = self.term(second, env)
                    self.code.emit(f"{env.py(first.name)} = {value}")
                    env.mark(first.name)
                    return
        for pattern, other in ((left, right), (right, left)):
            if _is_pattern(pattern, self.symbols) and all(
                env.seen(name) for name in _expr_var_names(other)
            ):
                value = self.term(other, env)
                source = self.code.fresh("_s")
                self.code.emit(f"{source} = {value}")
                self.match(source, pattern, env, fail, build=True)
                return
        a = self.term(left, env)
        b = self.term(right, env)
        self.code.emit(f"if not unify({a}, {b}): {fail}")

    # -- matching -------------------------------------------------------------------------

    def match(self, source: str, pattern: t.Expr, env: _Env, fail: str, build: bool) -> None:
        """Unifies the term in Python variable ``source`` with a data ``pattern``.

        With ``build`` false (function heads) an unbound ``source`` does not match.
        """
        code = self.code
        if isinstance(pattern, t.Var):
            if pattern.anonymous:
                return
            if not env.seen(pattern.name):
                code.emit(f"{env.py(pattern.name)} = {source}")
                env.mark(pattern.name)
            else:
                code.emit(f"if not unify({source}, {env.py(pattern.name)}): {fail}")
            return
        if isinstance(pattern, t.ListExpr):
            if len(pattern.items) > _INLINE_LIST:
                self._unify_long_list(source, pattern, env, fail, build)
                return
            pattern = _list_as_cons(pattern)
        try:
            value = static_value(pattern)
        except _NotStaticError:
            value = _NotStaticError
        target = code.fresh("_d")
        code.deref_into(target, source)
        if value is not _NotStaticError and not isinstance(value, tuple):
            constant = self.const(value)
            if type(value) is int or type(value) is float:
                mismatch = f"type({target}) is not {type(value).__name__} or {target} != {constant}"
            else:
                mismatch = f"{target} != {constant}"
            if build:
                code.emit(f"if type({target}) is list:")
                with code.indent():
                    code.emit(f"{target}[0] = {constant}")
                    code.emit(f"TP({target})")
                code.emit(f"elif {mismatch}: {fail}")
            else:
                code.emit(f"if type({target}) is list or {mismatch}: {fail}")
            return
        if isinstance(pattern, t.Compound | t.TupleExpr):
            if isinstance(pattern, t.Compound):
                head: str = pattern.name
                args = pattern.args
            else:
                head = TUPLE
                args = pattern.items
            before = set(env.assigned)
            if build:
                code.emit(f"if type({target}) is list:")
                with code.indent():
                    built = self.term(pattern, env)
                    code.emit(f"{target}[0] = {built}")
                    code.emit(f"TP({target})")
                after_build = env.assigned
                env.assigned = set(before)
                test = self._functor_test(f"{target}[0]", f"len({target})", atom(head), len(args))
                code.emit(f"elif type({target}) is tuple and {test}:")
            else:
                test = self._functor_test(f"{target}[0]", f"len({target})", atom(head), len(args))
                code.emit(f"if type({target}) is tuple and {test}:")
                after_build = set()
            with code.indent():
                for index, sub in enumerate(args, start=1):
                    self._match_element(f"{target}[{index}]", sub, env, fail, build)
            code.emit("else:")
            with code.indent():
                code.emit(fail)
            env.assigned |= after_build
            return
        raise CompileError(
            "this expression cannot be used as a pattern", getattr(pattern, "pos", 0)
        )

    def _unify_long_list(
        self, source: str, pattern: t.ListExpr, env: _Env, fail: str, build: bool
    ) -> None:
        """A long list pattern by general unification (matched cell by cell, its code would
        nest one level per element)."""
        value = self.term(pattern, env)
        unbound = "" if build else f"type(deref({source})) is list or "
        self.code.emit(f"if {unbound}not unify({source}, {value}): {fail}")

    # -- terms and values -----------------------------------------------------------------

    def term(self, expr: t.Expr, env: _Env) -> str:
        """A Python expression for the term ``expr`` (emitting any code it needs first)."""
        code = self.code
        if isinstance(expr, t.Var):
            if expr.anonymous:
                return "[None]"
            if not env.seen(expr.name):
                code.emit(f"{env.py(expr.name)} = [None]")
                env.mark(expr.name)
            return env.py(expr.name)
        if isinstance(expr, t.Atom | t.Num | t.Str):
            return self.const(static_value(expr))
        if isinstance(expr, t.Compound):
            key = (expr.name, len(expr.args))
            if key in self.symbols.functions:
                args = [self.term(arg, env) for arg in expr.args]
                result = code.fresh("_t")
                code.emit(f"{result} = {self.function_name(key)}({', '.join(args)})")
                return result
            if _is_pattern(expr, self.symbols):
                try:
                    return self.const(static_value(expr))
                except _NotStaticError:
                    pass
            args = [self.term(arg, env) for arg in expr.args]
            return f"({', '.join([self.const(atom(expr.name)), *args])},)"
        if isinstance(expr, t.ListExpr):
            if _is_pattern(expr, self.symbols):
                try:
                    return self.const(static_value(expr))
                except _NotStaticError:
                    pass
            items = [self.term(item, env) for item in expr.items]
            result = self.term(expr.tail, env) if expr.tail is not None else "NIL"
            if len(items) > _INLINE_LIST:
                return f"make_list(({', '.join(items)},), {result})"
            for item in reversed(items):
                result = f"(CONS, {item}, {result})"
            return result
        if isinstance(expr, t.TupleExpr):
            items = [self.term(item, env) for item in expr.items]
            return f"({', '.join(['TUPLE', *items])},)"
        if isinstance(expr, t.BinOp):
            left = self.term(expr.left, env)
            right = self.term(expr.right, env)
            result = code.fresh("_t")
            operator = runtime.BINARY_OPERATORS[expr.op].__name__
            code.emit(f"{result} = OP_{operator}({left}, {right})")
            return result
        if isinstance(expr, t.UnOp):
            operand = self.term(expr.operand, env)
            result = code.fresh("_t")
            operator = runtime.UNARY_OPERATORS[expr.op].__name__
            code.emit(f"{result} = OP_{operator}({operand})")
            return result
        if isinstance(expr, t.Comprehension):
            return self.comprehension(expr, env)
        raise CompileError("unsupported expression", getattr(expr, "pos", 0))

    def comprehension(self, expr: t.Comprehension, env: _Env) -> str:
        code = self.code
        goals = flatten(expr.condition)
        local = {
            n for n in _vars_of_goals(goals) + _expr_var_names(expr.template) if not env.seen(n)
        }
        saved = env.localise(local)
        for name in sorted(local):
            code.emit(f"{env.py(name)} = [None]")
            env.mark(name)
        found = code.fresh("_acc")
        collector = code.fresh("_c")
        code.emit(f"{found} = []")
        with code.closure(collector, [], env.visible(found)):
            value = self.term(expr.template, env)
            code.emit(f"{found}.append(resolve({value}))")
            code.emit("return None")
        mark = code.fresh("_m")
        code.emit(f"{mark} = len(TR)")
        inner = code.fresh("_g")
        with code.closure(inner, [], env.visible(collector)):
            self.goals(goals, env, collector, _CLOSURE)
        code.emit(f"{inner}()")
        code.undo(mark)
        env.restore(saved)
        result = code.fresh("_t")
        code.emit(f"{result} = make_list({found})")
        return result

    def type_test(self, type_expr: t.TypeExpr) -> str:
        kind = self.symbols.types.resolve(type_expr)
        name = self.type_tests.get(str(kind))
        if name is None:
            name = f"TYPE{len(self.type_tests)}"
            self.type_tests[str(kind)] = name

            def test(term: Term, kind: Type = kind) -> bool:
                value = deref(term)
                return type(value) is not list and kind.contains(resolve(value))

            self.machine.ns[name] = test
        return name

    # -- queries --------------------------------------------------------------------------

    def _entry(self, prefix: str, inputs: list[str]) -> tuple[str, _Env, int]:
        """Starts a generated function of the inputs' values (i0, i1, ...): its name, its
        variable environment and its first line (for bind_fast_locals)."""
        code = self.code
        name = code.fresh(prefix)
        start = len(code.lines)
        code.emit(f"def {name}({', '.join(f'i{n}' for n in range(len(inputs)))}):")
        return name, _Env(code), start

    def _bind_inputs(self, inputs: list[str], env: _Env) -> None:
        """Binds each input variable to its argument, inside the function _entry began."""
        for number, var in enumerate(inputs):
            self.code.emit(f"{env.py(var)} = i{number}")
            env.mark(var)

    def query(self, goal: t.Goal, inputs: list[str], outputs: list[str]) -> Callable[..., Any]:
        """A function of the inputs' values returning the outputs' values at the goal's first
        solution (a tuple), or None when it has none."""
        code = self.code
        name, env, start = self._entry("Q", inputs)
        with code.indent():
            self._bind_inputs(inputs, env)
            for var in outputs:
                if not env.seen(var):
                    code.emit(f"{env.py(var)} = [None]")
                    env.mark(var)
            if outputs:
                values = ", ".join(f"resolve({env.py(var)})" for var in outputs)
                code.emit(f"def _out(): return ({values},)")
                final = "_out"
            else:
                final = "EMPTYK"
            code.emit("_qm = len(TR)")
            code.emit("try:")
            with code.indent():
                self.goals(flatten(goal), env, final, _CLOSURE)
            code.emit("finally:")
            with code.indent():
                code.undo("_qm")
        code.bind_fast_locals(start)
        code.emit("")
        self.finish()
        return self.machine.ns[name]  # type: ignore[no-any-return]

    def values(self, exprs: list[t.Expr], inputs: list[str]) -> Callable[..., tuple[Term, ...]]:
        """A function of the inputs' values returning the values of ``exprs``."""
        code = self.code
        name, env, start = self._entry("E", inputs)
        with code.indent():
            self._bind_inputs(inputs, env)
            code.emit("_qm = len(TR)")
            code.emit("try:")
            with code.indent():
                parts = [self.term(expr, env) for expr in exprs]
                joined = ", ".join(f"resolve({part})" for part in parts)
                code.emit(f"return ({joined}{',' if parts else ''})")
            code.emit("finally:")
            with code.indent():
                code.undo("_qm")
        code.bind_fast_locals(start)
        code.emit("")
        self.finish()
        return self.machine.ns[name]  # type: ignore[no-any-return]


# ---------------------------------------------------------------------------------------------
# Static helpers


class _NotStaticError(Exception):
    pass


def static_value(expr: t.Expr) -> Term:
    """The value of an expression with no variables and no function calls.

    Raises:
        _NotStaticError: otherwise.
    """
    if isinstance(expr, t.Atom):
        return atom(expr.name)
    if isinstance(expr, t.Num):
        return expr.value
    if isinstance(expr, t.Str):
        return QString(expr.value)
    if isinstance(expr, t.Compound):
        return (atom(expr.name), *(static_value(arg) for arg in expr.args))
    if isinstance(expr, t.ListExpr):
        tail = static_value(expr.tail) if expr.tail is not None else NIL
        return make_list([static_value(item) for item in expr.items], tail)
    if isinstance(expr, t.TupleExpr):
        return (TUPLE, *(static_value(item) for item in expr.items))
    raise _NotStaticError


def _list_as_cons(expr: t.ListExpr) -> t.Expr:
    """The first cell of a list pattern, ``[H,..Rest]``; the rest stays a list, so that a long
    list is matched one cell at a time rather than as one deeply nested term."""
    rest: t.Expr
    if len(expr.items) > 1:
        rest = t.ListExpr(expr.items[1:], expr.tail, expr.pos)
    else:
        rest = expr.tail if expr.tail is not None else t.Atom(NIL, expr.pos)
    return t.Compound(CONS, (expr.items[0], rest), expr.pos)


def _index_key(pattern: t.Expr) -> tuple[Any, ...] | None:
    if isinstance(pattern, t.Var):
        return None
    if isinstance(pattern, t.ListExpr):
        return ("f", CONS, 2)
    if isinstance(pattern, t.Compound):
        return ("f", atom(pattern.name), len(pattern.args))
    if isinstance(pattern, t.TupleExpr):
        return ("f", TUPLE, len(pattern.items))
    if isinstance(pattern, t.Atom | t.Num | t.Str):
        value = static_value(pattern)
        return ("c", type(value), value)
    return None


def _is_pattern(expr: t.Expr, symbols: Symbols) -> bool:
    """Whether ``expr`` is data (no function calls, no arithmetic)."""
    if isinstance(expr, t.Var | t.Atom | t.Num | t.Str):
        return True
    if isinstance(expr, t.Compound):
        if (expr.name, len(expr.args)) in symbols.functions:
            return False
        return all(_is_pattern(arg, symbols) for arg in expr.args)
    if isinstance(expr, t.ListExpr):
        return all(_is_pattern(item, symbols) for item in expr.items) and (
            expr.tail is None or _is_pattern(expr.tail, symbols)
        )
    if isinstance(expr, t.TupleExpr):
        return all(_is_pattern(item, symbols) for item in expr.items)
    return False


__all__ = ["CompileError", "Compiler", "Machine", "flatten", "static_value"]
