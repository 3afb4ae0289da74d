"""Load-time checks of a TeleoR program, each reported with file:line:column.

After the symbol table is built (:mod:`cogbaxter.tr.symbols`) the checker walks every rule:

* names: undefined relations, functions, actions and procedures; wrong arities; procedures
  declared but not defined (and the reverse);
* modes: arguments that must be bound (``!``) but are not, function calls with unbound
  arguments, and robotic-action or procedure-call arguments the guard leaves unbound (the
  manual's compile-time guarantee that every action sent is ground);
* constants outside their declared type (``pickup(arm3)`` with ``def arm ::= arm1 | arm2``);
* resources: a ``tel_atomic`` procedure may only use the resources named in its call, the
  first rule of a ``tel_atomic`` procedure is its goal with action ``()``, and declaring
  resources requires a ``tel_atomic`` procedure.
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator

from cogbaxter.errors import SourceError
from cogbaxter.tr import tree as t
from cogbaxter.tr.lexer import MAX_ERRORS
from cogbaxter.tr.symbols import OVERLAP_HOOK, Key, Symbols
from cogbaxter.tr.types import (
    AnyType,
    Builtin,
    EnumType,
    ListType,
    RangeType,
    Type,
    constant_value,
)

_NUMERIC = frozenset({"<", ">", "=<", ">="})


def expr_vars(expr: t.Expr | None) -> Iterator[t.Var]:
    """The named (non-anonymous) variables of an expression, left to right."""
    if expr is None:
        return
    if isinstance(expr, t.Var):
        if not expr.anonymous:
            yield expr
    elif isinstance(expr, t.Compound):
        for arg in expr.args:
            yield from expr_vars(arg)
    elif isinstance(expr, t.ListExpr):
        for item in expr.items:
            yield from expr_vars(item)
        yield from expr_vars(expr.tail)
    elif isinstance(expr, t.TupleExpr):
        for item in expr.items:
            yield from expr_vars(item)
    elif isinstance(expr, t.BinOp):
        yield from expr_vars(expr.left)
        yield from expr_vars(expr.right)
    elif isinstance(expr, t.UnOp):
        yield from expr_vars(expr.operand)
    elif isinstance(expr, t.Comprehension):
        local = {v.name for v in goal_vars(expr.condition)} | {v.name for v in expr.exists}
        for var in expr_vars(expr.template):
            if var.name not in local:
                yield var


def goal_vars(goal: t.Goal | None) -> Iterator[t.Var]:
    """The named variables of a goal, left to right."""
    if goal is None:
        return
    if isinstance(goal, t.Call):
        for arg in goal.args:
            yield from expr_vars(arg)
    elif isinstance(goal, t.Conj):
        for inner in goal.goals:
            yield from goal_vars(inner)
    elif isinstance(goal, t.Not | t.Once | t.Exists):
        yield from goal_vars(goal.goal)
    elif isinstance(goal, t.Forall):
        yield from goal_vars(goal.antecedent)
        yield from goal_vars(goal.consequent)
    elif isinstance(goal, t.Compare):
        yield from expr_vars(goal.left)
        yield from expr_vars(goal.right)
    elif isinstance(goal, t.ListSplit):
        yield from expr_vars(goal.subject)
        for pattern, condition in goal.parts:
            yield from expr_vars(pattern)
            yield from goal_vars(condition)
    elif isinstance(goal, t.TypeTest):
        yield from expr_vars(goal.term)


def rule_action_exprs(rule: t.TRRule) -> list[t.Expr]:
    """The action terms of a TR rule (robotic actions, the call, the timed steps)."""
    if rule.timed is not None:
        return [step.action for step in rule.timed]
    return list(rule.actions)


class Checker:
    """Runs every check over a program's symbol table; errors go to ``symbols.errors``."""

    def __init__(
        self, symbols: Symbols, source: str | None = None, text: str | None = None
    ) -> None:
        self.symbols = symbols
        self.source = symbols.source if source is None else source
        self.text = symbols.text if text is None else text
        self.errors = symbols.errors if source is None else []

    def error(self, message: str, pos: int) -> None:
        if len(self.errors) < MAX_ERRORS:
            self.errors.append(SourceError.at(message, self.source, self.text, pos))

    # -- entry point ----------------------------------------------------------------------

    def check(self) -> None:
        symbols = self.symbols
        self.check_definitions()
        for key, rules in symbols.rules.items():
            if key in symbols.prelude_keys:
                continue
            info = symbols.relations.get(key)
            for rule in rules:
                self.check_rel_rule(rule, info.modes[0] if info else ("?",) * key[1])
        for key, rules in symbols.function_rules.items():
            if key in symbols.prelude_keys:
                continue
            for rule in rules:
                self.check_fun_rule(rule)
        for key, procedure in symbols.definitions.items():
            if key in symbols.procedures:
                self.check_procedure(procedure)
        self.check_resources()

    def check_definitions(self) -> None:
        symbols = self.symbols
        for key, procedure in symbols.definitions.items():
            if key not in symbols.procedures:
                self.error(
                    self._missing("procedure", key, "tel, tel_start or tel_atomic"), procedure.pos
                )
        for key, info in symbols.procedures.items():
            if key not in symbols.definitions:
                self.error(
                    f"procedure {key[0]}/{key[1]} is declared but has no definition", info.pos
                )
        for key, rules in symbols.rules.items():
            info = symbols.relations.get(key)
            if key == OVERLAP_HOOK or key in symbols.prelude_keys:
                continue
            if info is None:
                self.error(self._missing("relation", key, "rel"), rules[0].pos)
            elif info.builtin:
                self.error(f"{key[0]}/{key[1]} is built in and cannot be redefined", rules[0].pos)
            elif info.kind == "percept":
                self.error(
                    f"{key[0]}/{key[1]} is a percept: its facts come from the robot, "
                    "not from rules",
                    rules[0].pos,
                )
            elif info.kind == "dyn":
                for rule in rules:
                    if rule.commit is not None or rule.body is not None:
                        self.error(f"dyn relation {key[0]}/{key[1]} can only have facts", rule.pos)
        for key, rules in symbols.function_rules.items():
            if key not in symbols.functions:
                self.error(self._missing("function", key, "fun"), rules[0].pos)
        for key, info in symbols.functions.items():
            if not info.builtin and key not in symbols.function_rules:
                self.error(f"function {key[0]}/{key[1]} is declared but has no rules", info.pos)

    def _missing(self, what: str, key: Key, declaration: str) -> str:
        others = [a for a in self.symbols.arities(key[0]) if a != key[1]]
        if others:
            return (
                f"{what} {key[0]}/{key[1]} has no {declaration} declaration "
                f"({key[0]} is declared with {self._arity_text(others)})"
            )
        return f"{what} {key[0]}/{key[1]} has no {declaration} declaration"

    @staticmethod
    def _arity_text(arities: list[int]) -> str:
        return " or ".join(f"{a} argument{'s' if a != 1 else ''}" for a in arities)

    def _undefined(self, what: str, name: str, arity: int, pos: int) -> None:
        others = [a for a in self.symbols.arities(name) if a != arity]
        if others:
            self.error(
                f"arity mismatch: {name} is used with {arity} argument"
                f"{'s' if arity != 1 else ''} but declared with "
                f"{self._arity_text(others)}",
                pos,
            )
        else:
            self.error(f"undefined {what} {name}/{arity}", pos)

    # -- rules ----------------------------------------------------------------------------

    def check_rel_rule(self, rule: t.RelRule, modes: tuple[str, ...]) -> None:
        key = (rule.head.name, len(rule.head.args))
        self.check_data(rule.head.args)
        info = self.symbols.relations.get(key)
        if info is not None:
            self.check_constants(rule.head.args, info.types, f"{key[0]}/{key[1]}")
        bound: set[str] = set()
        for arg, mode in zip(rule.head.args, modes, strict=False):
            if mode == "!":
                bound |= {v.name for v in expr_vars(arg)}
        if info is not None and info.kind == "dyn":
            bound = {v.name for arg in rule.head.args for v in expr_vars(arg)}
        for goal in (rule.commit, rule.body):
            if goal is not None:
                bound = self.goal(goal, bound)

    def check_fun_rule(self, rule: t.FunRule) -> None:
        key = (rule.head.name, len(rule.head.args))
        self.check_data(rule.head.args)
        info = self.symbols.functions.get(key)
        if info is not None:
            self.check_constants(rule.head.args, info.types, f"{key[0]}/{key[1]}")
        bound = {v.name for arg in rule.head.args for v in expr_vars(arg)}
        if rule.commit is not None:
            bound = self.goal(rule.commit, bound)
        self.expr(rule.value, bound, "the function's value")
        for var in expr_vars(rule.value):
            if var.name not in bound:
                self.error(
                    f"variable {var.name} in the value of {key[0]}/{key[1]} is not "
                    "bound by the head or the '::' guard",
                    var.pos,
                )
                bound.add(var.name)

    def check_procedure(self, procedure: t.Procedure) -> None:
        head = procedure.head
        key = (head.name, len(head.args))
        params: set[str] = set()
        for arg in head.args:
            if not isinstance(arg, t.Var) or arg.anonymous or arg.name in params:
                self.error(
                    f"the parameters of procedure {key[0]} must be distinct named variables",
                    getattr(arg, "pos", head.pos),
                )
                continue
            params.add(arg.name)
        info = self.symbols.procedures[key]
        for number, rule in enumerate(procedure.rules, start=1):
            self.check_tr_rule(rule, number, params, key)
        first = procedure.rules[0]
        if info.atomic and (first.actions or first.timed is not None):
            self.error(
                f"the first rule of tel_atomic procedure {key[0]} must be its goal, with action ()",
                first.pos,
            )

    def check_tr_rule(self, rule: t.TRRule, number: int, params: set[str], owner: Key) -> None:
        bound = self.goal(rule.guard, set(params))
        if rule.while_cond is not None:
            self.goal(rule.while_cond, set(bound))
        if rule.min_time is not None:
            self.expr(rule.min_time, bound, "min_time")
            self.require_bound(rule.min_time, bound, f"min_time of rule {number}")
        steps = rule.timed or ()
        for step in steps:
            if step.duration is not None:
                self.expr(step.duration, bound, "the step duration")
                self.require_bound(step.duration, bound, "a timed step's duration")
        for action in rule_action_exprs(rule):
            self.action(action, bound, number)
        if rule.timed is None and len(rule.actions) > 1:
            for action in rule.actions:
                if isinstance(action, t.Compound) and (
                    (action.name, len(action.args)) in self.symbols.procedures
                ):
                    self.error("a procedure call must be the only action of its rule", action.pos)
        for update in rule.updates:
            self.update(update, bound, number)

    def action(self, action: t.Expr, bound: set[str], number: int) -> None:
        if isinstance(action, t.Var):
            self.error(
                "an action given by a variable is not supported; write the action "
                "or procedure call",
                action.pos,
            )
            return
        if not isinstance(action, t.Compound):
            name = getattr(action, "name", "?")
            self.error(
                f"an action must be a compound term such as {name}()", getattr(action, "pos", 0)
            )
            return
        key = (action.name, len(action.args))
        symbols = self.symbols
        if key in symbols.actions:
            types = symbols.actions[key].types
        elif key in symbols.procedures:
            types = symbols.procedures[key].types
        else:
            self._undefined("action or procedure", key[0], key[1], action.pos)
            return
        self.check_constants(action.args, types, f"{key[0]}/{key[1]}")
        for arg in action.args:
            self.expr(arg, bound, f"an argument of {key[0]}")
            for var in expr_vars(arg):
                if var.name not in bound:
                    self.error(
                        f"variable {var.name} in action {key[0]} of rule {number} is "
                        "not bound by the guard or the procedure's arguments",
                        var.pos,
                    )
                    bound.add(var.name)

    def update(self, update: t.Update, bound: set[str], number: int) -> None:
        for position, arg in enumerate(update.args):
            if not isinstance(arg, t.ListExpr) or arg.tail is not None:
                self.error(
                    f"{update.kind} needs a list of facts such as [f(a)]",
                    getattr(arg, "pos", update.pos),
                )
                continue
            for item in arg.items:
                if not isinstance(item, t.Compound):
                    self.error(
                        f"{update.kind} needs facts of dyn relations",
                        getattr(item, "pos", update.pos),
                    )
                    continue
                key = (item.name, len(item.args))
                info = self.symbols.relations.get(key)
                if info is None or info.kind not in ("dyn", "percept"):
                    self.error(
                        f"{item.name}/{len(item.args)} is not a dyn relation, so it "
                        f"cannot be used in {update.kind}",
                        item.pos,
                    )
                    continue
                self.check_constants(item.args, info.types, f"{key[0]}/{key[1]}")
                forgetting = update.kind == "forget" or (
                    update.kind == "forget_remember" and position == 0
                )
                for sub in item.args:
                    self.expr(sub, bound, "a fact")
                    if forgetting:
                        continue
                    for var in expr_vars(sub):
                        if var.name not in bound:
                            self.error(
                                f"variable {var.name} remembered by rule {number} is "
                                "not bound by the guard",
                                var.pos,
                            )
                            bound.add(var.name)

    # -- conditions -----------------------------------------------------------------------

    def goal(self, goal: t.Goal, bound: set[str]) -> set[str]:
        """Checks a goal given the variables bound before it; returns those bound after."""
        if isinstance(goal, t.Conj):
            for inner in goal.goals:
                bound = self.goal(inner, bound)
            return bound
        if isinstance(goal, t.Call):
            return self.call(goal, bound)
        if isinstance(goal, t.Not):
            self.goal(goal.goal, set(bound))
            return bound
        if isinstance(goal, t.Forall):
            inner = self.goal(goal.antecedent, set(bound))
            self.goal(goal.consequent, inner)
            return bound
        if isinstance(goal, t.Once | t.Exists):
            return self.goal(goal.goal, bound)
        if isinstance(goal, t.TypeTest):
            self.expr(goal.term, bound, "type/2")
            self.type_names(goal.type)
            return bound
        if isinstance(goal, t.ListSplit):
            self.expr(goal.subject, bound, "=?")
            self.require_bound(goal.subject, bound, "the list split by =?")
            bound = set(bound)
            for pattern, condition in goal.parts:
                self.check_data([pattern])
                bound |= {v.name for v in expr_vars(pattern)}
                if condition is not None:
                    bound = self.goal(condition, bound)
            return bound
        assert isinstance(goal, t.Compare)
        return self.compare(goal, bound)

    def compare(self, goal: t.Compare, bound: set[str]) -> set[str]:
        left_vars = {v.name for v in expr_vars(goal.left)}
        right_vars = {v.name for v in expr_vars(goal.right)}
        if goal.op == "=":
            self.expr(goal.left, bound, "=")
            self.expr(goal.right, bound, "=")
            if left_vars <= bound:
                return bound | right_vars
            if right_vars <= bound:
                return bound | left_vars
            return bound
        if goal.op == "in":
            self.expr(goal.right, bound, "in")
            self.require_bound(goal.right, bound, "the list of 'in'")
            return bound | left_vars
        self.expr(goal.left, bound, goal.op)
        self.expr(goal.right, bound, goal.op)
        if goal.op in _NUMERIC:
            self.require_bound(goal.left, bound, f"the left side of {goal.op}")
            self.require_bound(goal.right, bound, f"the right side of {goal.op}")
        return bound

    def call(self, goal: t.Call, bound: set[str]) -> set[str]:
        symbols = self.symbols
        key = (goal.name, len(goal.args))
        info = symbols.relations.get(key)
        if info is None:
            if key in symbols.functions:
                self.error(f"{key[0]}/{key[1]} is a function, not a relation", goal.pos)
            elif key in symbols.procedures or key in symbols.actions:
                self.error(f"{key[0]}/{key[1]} is an action or procedure, not a relation", goal.pos)
            else:
                self._undefined("relation", key[0], key[1], goal.pos)
            return bound | {v.name for arg in goal.args for v in expr_vars(arg)}
        for arg in goal.args:
            self.expr(arg, bound, f"an argument of {goal.name}")
        self.check_constants(goal.args, info.types, f"{key[0]}/{key[1]}")
        arg_vars = [{v.name for v in expr_vars(arg)} for arg in goal.args]
        usable = [
            m
            for m in info.modes
            if all(mode != "!" or names <= bound for mode, names in zip(m, arg_vars, strict=False))
        ]
        if not usable:
            modes = info.modes[0]
            for position, (arg, mode, names) in enumerate(
                zip(goal.args, modes, arg_vars, strict=False), start=1
            ):
                missing = sorted(names - bound)
                if mode == "!" and missing:
                    self.error(
                        f"argument {position} of {goal.name} must be bound (mode !), "
                        f"but {', '.join(missing)} is not bound here",
                        getattr(arg, "pos", goal.pos),
                    )
        result = set(bound)
        for names in arg_vars:
            result |= names
        return result

    # -- expressions ----------------------------------------------------------------------

    def require_bound(self, expr: t.Expr, bound: set[str], what: str) -> None:
        for var in expr_vars(expr):
            if var.name not in bound:
                self.error(f"variable {var.name} in {what} is not bound here", var.pos)
                bound.add(var.name)

    def expr(self, expr: t.Expr, bound: set[str], where: str) -> None:
        """Checks names in an expression; function arguments must be bound."""
        symbols = self.symbols
        if isinstance(expr, t.Compound):
            key = (expr.name, len(expr.args))
            if key in symbols.functions:
                info = symbols.functions[key]
                self.check_constants(expr.args, info.types, f"{key[0]}/{key[1]}")
                for arg in expr.args:
                    self.expr(arg, bound, f"an argument of {expr.name}")
                    self.require_bound(arg, bound, f"an argument of function {expr.name}")
                return
            if key in symbols.constructors:
                for arg in expr.args:
                    self.expr(arg, bound, where)
                return
            if key in symbols.procedures or key in symbols.actions or key in symbols.relations:
                for arg in expr.args:
                    self.expr(arg, bound, where)
                return
            self._undefined("function or constructor", key[0], key[1], expr.pos)
            return
        if isinstance(expr, t.BinOp):
            self.expr(expr.left, bound, where)
            self.expr(expr.right, bound, where)
            self.require_bound(expr.left, bound, f"the left operand of {expr.op}")
            self.require_bound(expr.right, bound, f"the right operand of {expr.op}")
        elif isinstance(expr, t.UnOp):
            self.expr(expr.operand, bound, where)
            self.require_bound(expr.operand, bound, f"the operand of {expr.op}")
        elif isinstance(expr, t.ListExpr):
            for item in expr.items:
                self.expr(item, bound, where)
            if expr.tail is not None:
                self.expr(expr.tail, bound, where)
        elif isinstance(expr, t.TupleExpr):
            for item in expr.items:
                self.expr(item, bound, where)
        elif isinstance(expr, t.Comprehension):
            inner = self.goal(expr.condition, set(bound))
            self.expr(expr.template, inner, "the list comprehension")
            for var in expr_vars(expr.template):
                if var.name not in inner:
                    self.error(
                        f"variable {var.name} of the comprehension is not bound by its condition",
                        var.pos,
                    )

    def check_data(self, exprs: Iterable[t.Expr]) -> None:
        """Patterns (rule heads, =? parts) may not contain function calls."""
        for expr in exprs:
            if isinstance(expr, t.Compound):
                key = (expr.name, len(expr.args))
                if key in self.symbols.functions:
                    self.error(
                        f"function call {expr.name}(...) is not allowed in a pattern", expr.pos
                    )
                elif key not in self.symbols.constructors and not (
                    key in self.symbols.procedures
                    or key in self.symbols.actions
                    or key in self.symbols.relations
                ):
                    self._undefined("constructor", key[0], key[1], expr.pos)
                self.check_data(expr.args)
            elif isinstance(expr, t.ListExpr):
                self.check_data(expr.items)
                if expr.tail is not None:
                    self.check_data([expr.tail])
            elif isinstance(expr, t.TupleExpr):
                self.check_data(expr.items)
            elif isinstance(expr, t.BinOp | t.UnOp | t.Comprehension):
                self.error("an expression is not allowed in a pattern", expr.pos)

    # -- types ----------------------------------------------------------------------------

    def type_names(self, expr: t.TypeExpr) -> None:
        if isinstance(expr, t.TName):
            if not self.symbols.types.is_defined(expr.name) and expr.name != "term":
                self.error(f"unknown type {expr.name}", expr.pos)
            for arg in expr.args:
                self.type_names(arg)

    def check_constants(self, args: Iterable[t.Expr], types: Iterable[Type], what: str) -> None:
        for position, (arg, kind) in enumerate(zip(args, types, strict=False), start=1):
            self._check_constant(arg, kind, what, position)

    def _check_constant(self, arg: t.Expr, kind: Type, what: str, position: int) -> None:
        if isinstance(kind, AnyType):
            return
        if isinstance(arg, t.Atom | t.Num | t.Str):
            value = constant_value(arg)
            if not kind.contains(value):
                shown = (
                    arg.name
                    if isinstance(arg, t.Atom)
                    else (repr(arg.value) if isinstance(arg, t.Num) else f'"{arg.value}"')
                )
                self.error(
                    f"constant {shown} is not of type {kind} (argument {position} of {what})",
                    arg.pos,
                )
        elif isinstance(arg, t.ListExpr | t.TupleExpr | t.Compound):
            if isinstance(arg, t.Compound) and (
                (arg.name, len(arg.args)) not in self.symbols.constructors
            ):
                return  # a function call (checked when computed), or reported as undefined
            resolved = kind
            while hasattr(resolved, "resolve"):
                resolved = resolved.resolve()  # type: ignore[attr-defined]
            if isinstance(resolved, ListType) and isinstance(arg, t.ListExpr):
                for item in arg.items:
                    self._check_constant(item, resolved.element, what, position)
            elif isinstance(resolved, Builtin | EnumType | RangeType):
                shape = {t.ListExpr: "a list", t.TupleExpr: "a tuple"}.get(type(arg), "a term")
                self.error(
                    f"{shape} is not of type {kind} (argument {position} of {what})", arg.pos
                )

    # -- resources ------------------------------------------------------------------------

    def check_resources(self) -> None:
        symbols = self.symbols
        if symbols.resource_type is not None and not symbols.has_atomic:
            definition = symbols.types.defs["resource"]
            self.error(
                "resources are declared (def resource) but no procedure is tel_atomic",
                definition.pos,
            )
            return
        if symbols.resource_type is None:
            return
        todo = [key for key, info in symbols.procedures.items() if info.atomic]
        seen: set[Key] = set()
        while todo:
            key = todo.pop()
            if key in seen or key not in symbols.definitions:
                continue
            seen.add(key)
            todo.extend(self._check_procedure_resources(key))

    def _check_procedure_resources(self, key: Key) -> list[Key]:
        symbols = self.symbols
        info = symbols.procedures[key]
        procedure = symbols.definitions[key]
        owned = {
            procedure.head.args[i].name
            for i in info.resource_args
            if isinstance(procedure.head.args[i], t.Var)
        }
        called: list[Key] = []
        for number, rule in enumerate(procedure.rules, start=1):
            for action in rule_action_exprs(rule):
                if not isinstance(action, t.Compound):
                    continue
                action_key = (action.name, len(action.args))
                if action_key in symbols.actions:
                    positions = symbols.actions[action_key].resource_args
                elif action_key in symbols.procedures:
                    positions = symbols.procedures[action_key].resource_args
                    called.append(action_key)
                else:
                    continue
                for position in positions:
                    arg = action.args[position]
                    if not (isinstance(arg, t.Var) and arg.name in owned):
                        names = ", ".join(sorted(owned)) or "none"
                        self.error(
                            f"{'tel_atomic ' if info.atomic else ''}procedure {key[0]} "
                            f"(rule {number}) uses resource {_show(arg)} in {action.name}, "
                            f"which is not one of the resources named in its call ({names})",
                            getattr(arg, "pos", action.pos),
                        )
        return called


def _show(expr: t.Expr) -> str:
    if isinstance(expr, t.Var | t.Atom):
        return expr.name
    if isinstance(expr, t.Compound):
        return f"{expr.name}(...)"
    return "an expression"


def check(symbols: Symbols) -> None:
    """Runs every load-time check; errors are appended to ``symbols.errors``."""
    Checker(symbols).check()
