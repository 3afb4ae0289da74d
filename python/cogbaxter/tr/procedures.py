"""TR procedures compiled for the evaluator: per rule, a guard and builders for the rest.

For each rule the compiler produces Python functions of the procedure's arguments:

* ``guard(*args)`` returns the values of the rule's *identity variables* at the guard's
  first solution, or None. The identity variables are the guard's own named variables that
  the rest of the rule uses (its actions, ``++`` updates, ``or_while``/``commit_while``
  condition, ``min_time``); re-evaluating a rule with the same values means the rule is
  *continued*, with other values it is *refired* (reference manual, "Semantics of TeleoR
  Procedures").
* ``while_test(*args, *ids)``, ``min_time(*args, *ids)``, the action builders and the update
  builders take the arguments followed by those values.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from cogbaxter.tr import tree as t
from cogbaxter.tr.checker import expr_vars, goal_vars, rule_action_exprs
from cogbaxter.tr.compiler import Compiler
from cogbaxter.tr.symbols import Key, Symbols
from cogbaxter.tr.terms import Term

Builder = Callable[..., tuple[Term, ...]]


@dataclass(frozen=True)
class StepCode:
    """One step of a timed sequence.

    Attributes:
        call: the step is a procedure call (else robotic actions).
        build: returns the step's action terms (one term for a call).
        duration: returns ``(seconds,)``; None for an open last step.
    """

    call: bool
    build: Builder
    duration: Builder | None


@dataclass(frozen=True)
class RuleCode:
    """One compiled TR rule.

    Attributes:
        number: 1-based position in its procedure.
        line: source line of the rule.
        text: the rule's first source line, for traces.
        kind: ``empty`` (``()``), ``actions``, ``call`` or ``timed``.
        ids: names of the identity variables, in the order ``guard`` returns them.
    """

    number: int
    line: int
    text: str
    guard: Callable[..., tuple[Term, ...] | None]
    ids: tuple[str, ...]
    while_kind: str | None
    while_test: Callable[..., Any] | None
    min_time: Builder | None
    kind: str
    build: Builder | None
    steps: tuple[StepCode, ...]
    updates: tuple[tuple[str, tuple[Builder, ...]], ...]


@dataclass(frozen=True)
class ProcedureCode:
    """One compiled TR procedure.

    Attributes:
        key: ``(name, arity)``.
        kind: ``tel``, ``tel_start`` or ``tel_atomic``.
        params: parameter names.
        resource_args: positions of resource-typed parameters.
        rules: the rules in order.
    """

    key: Key
    kind: str
    params: tuple[str, ...]
    resource_args: tuple[int, ...]
    rules: tuple[RuleCode, ...]

    @property
    def atomic(self) -> bool:
        """Whether the procedure is task atomic."""
        return self.kind == "tel_atomic"

    @property
    def name(self) -> str:
        """The procedure's name."""
        return self.key[0]


def _identity_variables(rule: t.TRRule, params: set[str]) -> tuple[str, ...]:
    guard = list(dict.fromkeys(v.name for v in goal_vars(rule.guard)))
    used: set[str] = set()
    for expr in rule_action_exprs(rule):
        used |= {v.name for v in expr_vars(expr)}
    for step in rule.timed or ():
        used |= {v.name for v in expr_vars(step.duration)}
    for update in rule.updates:
        for arg in update.args:
            used |= {v.name for v in expr_vars(arg)}
    used |= {v.name for v in goal_vars(rule.while_cond)}
    used |= {v.name for v in expr_vars(rule.min_time)}
    return tuple(name for name in guard if name not in params and name in used)


def _rule_kind(rule: t.TRRule, symbols: Symbols) -> str:
    if rule.timed is not None:
        return "timed"
    if not rule.actions:
        return "empty"
    first = rule.actions[0]
    if (
        len(rule.actions) == 1
        and isinstance(first, t.Compound)
        and ((first.name, len(first.args)) in symbols.procedures)
    ):
        return "call"
    return "actions"


def compile_procedures(symbols: Symbols, compiler: Compiler) -> dict[Key, ProcedureCode]:
    """Compiles every TR procedure of a checked program."""
    compiled: dict[Key, ProcedureCode] = {}
    lines = symbols.text.splitlines()
    for key, procedure in symbols.definitions.items():
        info = symbols.procedures[key]
        params = tuple(arg.name for arg in procedure.head.args if isinstance(arg, t.Var))
        rules = []
        for number, rule in enumerate(procedure.rules, start=1):
            rules.append(
                _compile_rule(rule, number, params, symbols=symbols, compiler=compiler, lines=lines)
            )
        compiled[key] = ProcedureCode(key, info.kind, params, info.resource_args, tuple(rules))
    return compiled


def _compile_rule(
    rule: t.TRRule,
    number: int,
    params: tuple[str, ...],
    *,
    symbols: Symbols,
    compiler: Compiler,
    lines: list[str],
) -> RuleCode:
    ids = _identity_variables(rule, set(params))
    inputs = [*params, *ids]
    guard = compiler.query(rule.guard, list(params), list(ids))
    while_test = None
    if rule.while_cond is not None:
        while_test = compiler.query(rule.while_cond, inputs, [])
    min_time = compiler.values([rule.min_time], inputs) if rule.min_time is not None else None
    kind = _rule_kind(rule, symbols)
    build = None
    steps: list[StepCode] = []
    if kind in ("actions", "call"):
        build = compiler.values(list(rule.actions), inputs)
    elif kind == "timed":
        assert rule.timed is not None
        for step in rule.timed:
            is_call = isinstance(step.action, t.Compound) and (
                (step.action.name, len(step.action.args)) in symbols.procedures
            )
            duration = (
                compiler.values([step.duration], inputs) if step.duration is not None else None
            )
            steps.append(StepCode(is_call, compiler.values([step.action], inputs), duration))
    updates = []
    for update in rule.updates:
        builders = []
        for arg in update.args:
            assert isinstance(arg, t.ListExpr)
            builders.append(compiler.values(list(arg.items), inputs))
        updates.append((update.kind, tuple(builders)))
    line = symbols.text.count("\n", 0, rule.pos) + 1
    text = lines[line - 1].strip() if line - 1 < len(lines) else ""
    return RuleCode(
        number,
        line,
        text,
        guard,
        ids,
        rule.while_kind,
        while_test,
        min_time,
        kind,
        build,
        tuple(steps),
        tuple(updates),
    )
