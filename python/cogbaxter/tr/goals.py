"""Goal compilation: conjunctions, calls, ``not``/``once``/``forall``, comparisons,
unification, pattern matching and terms, as success-continuation Python code.

:class:`GoalCompiler` is the half of :class:`~cogbaxter.tr.compiler.Compiler` that
translates the bodies of rules, guards and queries; the compiler adds the relations,
functions and queries around them. Generated code follows the conventions described in
:mod:`~cogbaxter.tr.compiler`.
"""

from __future__ import annotations

import math
from typing import Any

from cogbaxter.tr import runtime
from cogbaxter.tr import tree as t
from cogbaxter.tr.beliefs import RelationFacts
from cogbaxter.tr.codegen import CLOSURE, INLINE_LIST, Code, CompileError, Ctx, Env, identifier
from cogbaxter.tr.machine import Machine
from cogbaxter.tr.shapes import (
    NotStaticError,
    expr_var_names,
    flatten,
    is_pattern,
    list_as_cons,
    static_value,
    vars_of_goals,
)
from cogbaxter.tr.symbols import Key, Symbols
from cogbaxter.tr.terms import CONS, TUPLE, Term, atom, deref, resolve
from cogbaxter.tr.types import Type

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


class GoalCompiler:
    """Compiles goals and terms into the code buffer of one :class:`Machine`."""

    def __init__(self, symbols: Symbols, machine: Machine | None = None) -> None:
        self.symbols = symbols
        self.machine = machine or Machine()
        self.code = Code()
        self.constants: dict[Any, str] = {}
        self.pred_names: dict[Key, str] = {}
        self.static_facts: dict[Key, RelationFacts] = {}
        self.type_tests: dict[str, str] = {}
        self.current_key: Key | None = None
        self.tco_allowed = False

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

    def _functor_test(self, head: str, length: str, name: str, arity: int) -> str:
        """A test that a compound term has functor name/arity. Atoms are interned (see
        :func:`~cogbaxter.tr.terms.intern_term`), so the name is compared by identity; a list
        cell needs no arity check."""
        if name is CONS:
            return f"{head} is CONS"
        return f"{head} is {self.const(atom(name))} and {length} == {arity + 1}"

    def _match_element(
        self, element: str, pattern: t.Expr, env: Env, fail: str, build: bool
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

    def _barrier(self, goals: list[t.Goal], env: Env, keep: bool) -> None:
        """Runs ``goals`` to their first solution; leaves the result in ``_r``.

        With ``keep`` the solution's bindings stay (once, ``::``); variables first met here
        get their cells beforehand so the code after the barrier can see them.
        """
        code = self.code
        if keep:
            for name in vars_of_goals(goals):
                if not env.seen(name):
                    code.emit(f"{env.py(name)} = [None]")
                    env.mark(name)
            saved: dict[str, str | None] = {}
        else:
            saved = env.localise({n for n in vars_of_goals(goals) if not env.seen(n)})
        if len(goals) == 1 and isinstance(goals[0], t.Call) and not self._inline(goals[0]):
            function, args = self._call_parts(goals[0], env)
            code.emit(f"_r = {function}({', '.join([*args, 'STOPK'])})")
        else:
            inner = code.fresh("_g")
            with code.closure(inner, [], env.visible()):
                self.goals(goals, env, "STOPK", CLOSURE)
            code.emit(f"_r = {inner}()")
        env.restore(saved)

    def _inline(self, goal: t.Goal) -> bool:
        """Whether a goal is deterministic code with no continuation."""
        if isinstance(goal, t.Call):
            return (goal.name in ("true", "false") and not goal.args) or (
                goal.name == "ground" and len(goal.args) == 1
            )
        if isinstance(goal, t.Compare):
            return goal.op != "in"
        return isinstance(goal, t.Not | t.Forall | t.Once | t.TypeTest)

    def goals(self, goals: list[t.Goal], env: Env, cont: str, ctx: Ctx) -> None:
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
            self.goals(rest, env, cont, CLOSURE)
        self.result(f"{function}({', '.join([*args, continuation])})", ctx)

    def result(self, call: str, ctx: Ctx) -> None:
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
        self, goal: t.ListSplit, rest: list[t.Goal], env: Env, cont: str, ctx: Ctx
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
            self.goals(inner + rest, env, cont, CLOSURE)
        self.result(f"N_split({subject}, {fixed!r}, {continuation})", ctx)

    def _call_parts(self, goal: t.Call, env: Env) -> tuple[str, list[str]]:
        key = (goal.name, len(goal.args))
        function = "N_in" if key == ("in", 2) else self.relation_function(key)
        args = [self.term(arg, env) for arg in goal.args]
        return function, args

    def inline(self, goal: t.Goal, env: Env, fail: str) -> None:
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

    def compare(self, goal: t.Compare, env: Env, fail: str) -> None:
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

    def unify(self, left: t.Expr, right: t.Expr, env: Env, fail: str) -> None:
        """Code for ``left = right``, binding first-occurrence variables directly."""
        for first, second in ((left, right), (right, left)):
            if isinstance(first, t.Var) and not first.anonymous and not env.seen(first.name):
                if first.name in expr_var_names(second):
                    break
                if all(env.seen(name) for name in expr_var_names(second)):
                    value = self.term(second, env)
                    self.code.emit(f"{env.py(first.name)} = {value}")
                    env.mark(first.name)
                    return
        for pattern, other in ((left, right), (right, left)):
            if is_pattern(pattern, self.symbols) and all(
                env.seen(name) for name in expr_var_names(other)
            ):
                value = self.term(other, env)
                source = self.code.fresh("_s")
                self.code.emit(f"{source} = {value}")
                self.match(source, pattern, env, fail, build=True)
                return
        a = self.term(left, env)
        b = self.term(right, env)
        self.code.emit(f"if not unify({a}, {b}): {fail}")

    def match(self, source: str, pattern: t.Expr, env: Env, fail: str, build: bool) -> None:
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
            if len(pattern.items) > INLINE_LIST:
                self._unify_long_list(source, pattern, env, fail, build)
                return
            pattern = list_as_cons(pattern)
        try:
            value = static_value(pattern)
        except NotStaticError:
            value = NotStaticError
        target = code.fresh("_d")
        code.deref_into(target, source)
        if value is not NotStaticError and not isinstance(value, tuple):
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
                if not args:
                    code.emit("pass")  # the empty tuple: the test is the whole match
            code.emit("else:")
            with code.indent():
                code.emit(fail)
            env.assigned |= after_build
            return
        raise CompileError(
            "this expression cannot be used as a pattern", getattr(pattern, "pos", 0)
        )

    def _unify_long_list(
        self, source: str, pattern: t.ListExpr, env: Env, fail: str, build: bool
    ) -> None:
        """A long list pattern by general unification (matched cell by cell, its code would
        nest one level per element)."""
        value = self.term(pattern, env)
        unbound = "" if build else f"type(deref({source})) is list or "
        self.code.emit(f"if {unbound}not unify({source}, {value}): {fail}")

    def term(self, expr: t.Expr, env: Env) -> str:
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
            constant = self._constant(expr)
            if constant is not None:
                return constant
            args = [self.term(arg, env) for arg in expr.args]
            return f"({', '.join([self.const(atom(expr.name)), *args])},)"
        if isinstance(expr, t.ListExpr):
            constant = self._constant(expr)
            if constant is not None:
                return constant
            items = [self.term(item, env) for item in expr.items]
            result = self.term(expr.tail, env) if expr.tail is not None else "NIL"
            if len(items) > INLINE_LIST:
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

    def _constant(self, expr: t.Expr) -> str | None:
        """The pooled constant of a data term without variables, or None."""
        if not is_pattern(expr, self.symbols):
            return None
        try:
            return self.const(static_value(expr))
        except NotStaticError:
            return None

    def comprehension(self, expr: t.Comprehension, env: Env) -> str:
        code = self.code
        goals = flatten(expr.condition)
        local = {n for n in vars_of_goals(goals) + expr_var_names(expr.template) if not env.seen(n)}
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
            self.goals(goals, env, collector, CLOSURE)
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
