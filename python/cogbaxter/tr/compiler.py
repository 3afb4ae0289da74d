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

The parts: :mod:`~cogbaxter.tr.codegen` (the code buffer and variable environments),
:mod:`~cogbaxter.tr.shapes` (static values and patterns), :mod:`~cogbaxter.tr.goals`
(goal and term compilation), :mod:`~cogbaxter.tr.lookups` (fact lookups) and this module
(relations, functions and queries).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from cogbaxter.tr import tree as t
from cogbaxter.tr.beliefs import RelationFacts
from cogbaxter.tr.checker import expr_vars
from cogbaxter.tr.codegen import CLOSURE, CompileError, Ctx, Env
from cogbaxter.tr.goals import GoalCompiler
from cogbaxter.tr.lookups import lookup_function
from cogbaxter.tr.machine import Machine
from cogbaxter.tr.shapes import (
    NotStaticError,
    expr_var_names,
    flatten,
    index_key,
    list_as_cons,
    static_value,
)
from cogbaxter.tr.symbols import Key
from cogbaxter.tr.terms import CONS, Term


class Compiler(GoalCompiler):
    """Translates a checked program (its :class:`Symbols`) into a :class:`Machine`."""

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
            except NotStaticError:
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
                except NotStaticError as exc:
                    raise CompileError("a dyn fact must be ground", rule.pos) from exc
        return found

    def finish(self) -> None:
        """Executes the generated source in the machine's namespace."""
        source = "\n".join(self.code.lines + self.code.hoisted) + "\n"
        self.machine.source += source
        exec(compile(source, "<teleor>", "exec"), self.machine.ns)
        self.code.lines = []
        self.code.hoisted = []

    def lookup(self, key: Key, dynamic: bool) -> None:
        """Generates the lookup function of a dynamic or fact-only relation."""
        info = self.symbols.relations.get(key)
        lookup_function(
            self.code,
            self.relation_function(key),
            key[1],
            info.types if info is not None else (),
            self.machine.relation_ids[key] if dynamic else None,
        )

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
        clause: Callable[[Any, Ctx, tuple[str, int] | None], None],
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
        keys = [index_key(rule.head.args[0]) for rule in rules]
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
        clause: Callable[[Any, Ctx, tuple[str, int] | None], None],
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
                    clause(rule, Ctx("break", False, True), known)
                assert mark is not None
                code.undo(mark)
            else:
                clause(rule, Ctx(exhausted, True, True), known)

    def _clause(self, rule: t.RelRule, ctx: Ctx, known: tuple[str, int] | None) -> None:
        env = Env(self.code)
        self._match_head(rule.head.args, env, ctx.fail, known, build=True)
        goals = flatten(rule.body)
        if rule.commit is not None:
            self._commit(flatten(rule.commit), env, ctx.fail)
            ctx = Ctx("return None", True, ctx.toplevel and ctx.tail)
        self.goals(goals, env, "k", ctx)

    def _match_head(
        self,
        args: tuple[t.Expr, ...],
        env: Env,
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

    def _match_known(self, source: str, pattern: t.Expr, env: Env, fail: str, build: bool) -> None:
        """Matches the first argument, whose functor (or constant) the dispatch checked."""
        if isinstance(pattern, t.Atom | t.Num | t.Str):
            return
        if isinstance(pattern, t.ListExpr):
            pattern = list_as_cons(pattern)
        if isinstance(pattern, t.Compound | t.TupleExpr):
            args = pattern.args if isinstance(pattern, t.Compound) else pattern.items
            for index, sub in enumerate(args, start=1):
                self._match_element(f"{source}[{index}]", sub, env, fail, build)
        else:
            self.match(source, pattern, env, fail, build)

    def _commit(self, goals: list[t.Goal], env: Env, fail: str) -> None:
        if all(self._inline(goal) for goal in goals):
            for goal in goals:
                self.inline(goal, env, fail)
            return
        self._barrier(goals, env, keep=True)
        self.code.emit(f"if _r is None: {fail}")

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

    def _function_clause(self, rule: t.FunRule, ctx: Ctx, known: tuple[str, int] | None) -> None:
        code = self.code
        env = Env(code)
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
        local = any(name not in head_vars for name in expr_var_names(rule.value))
        value = self.term(rule.value, env)
        # Head variables alias the caller's (ground) arguments, which the undo below does
        # not touch; only values bound by the '::' guard must be copied out first.
        guarded = rule.commit is not None and not all(
            self._inline(goal) for goal in flatten(rule.commit)
        )
        code.emit(f"_fv = resolve({value})" if local or guarded else f"_fv = {value}")
        code.undo("_fm")
        code.emit("return _fv")

    def _entry(self, prefix: str, inputs: list[str]) -> tuple[str, Env, int]:
        """Starts a generated function of the inputs' values (i0, i1, ...): its name, its
        variable environment and its first line (for bind_fast_locals)."""
        code = self.code
        name = code.fresh(prefix)
        start = len(code.lines)
        code.emit(f"def {name}({', '.join(f'i{n}' for n in range(len(inputs)))}):")
        return name, Env(code), start

    def _bind_inputs(self, inputs: list[str], env: Env) -> None:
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
                self.goals(flatten(goal), env, final, CLOSURE)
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


__all__ = ["CompileError", "Compiler", "Machine", "flatten", "static_value"]
