"""The TeleoR parser: tokens to a :class:`~cogbaxter.tr.tree.ProgramTree`.

A recursive-descent parser for the subset of the QuLog/TeleoR 1.0 grammar (reference manual,
appendix C) that cogbaxter runs. Program items are separated by layout: an item starts with
a token at the left end of a line; inside a TR procedure's braces rules may start anywhere.
A syntax error abandons its item (reported with what was expected) and parsing resumes with
the next item, so one pass reports every syntax error.
"""

from __future__ import annotations

import itertools
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from typing import NoReturn, TypeVar

from cogbaxter.errors import SourceError
from cogbaxter.tr import tree as t
from cogbaxter.tr.lexer import MAX_ERRORS, Kind, Token, tokenize

_R = TypeVar("_R")

# Operator table for terms (reference manual, "Standard Operators"): precedence, associativity.
_INFIX: dict[str, tuple[int, str]] = {
    "<>": (600, "xfy"),
    "++": (600, "xfy"),
    "+": (500, "yfx"),
    "-": (500, "yfx"),
    "/\\": (500, "yfx"),
    "\\/": (500, "yfx"),
    "*": (400, "yfx"),
    "/": (400, "yfx"),
    "//": (400, "yfx"),
    "mod": (400, "yfx"),
    "rem": (400, "yfx"),
    "<<": (400, "yfx"),
    ">>": (400, "yfx"),
    "**": (200, "xfx"),
}
_WORD_OPERATORS = frozenset({"mod", "rem"})
_SET_OPERATORS = frozenset({"union", "diff", "inter"})
_COMPARISONS = frozenset(
    {"=", "\\=", "==", "\\==", "<", ">", "=<", ">=", "@<", "@>", "@=<", "@>=", "=@", "in"}
)
RESERVED = frozenset(
    [
        "act",
        "atomic_action",
        "tel_atomic",
        "case",
        "commit_while",
        "def",
        "default",
        "dyn",
        "except",
        "exists",
        "forall",
        "from",
        "from_thread",
        "fun",
        "mfun",
        "min_time",
        "mrel",
        "or_while",
        "query_at",
        "receive",
        "rel",
        "repeat",
        "retry",
        "tel_start",
        "tel",
        "tel_action",
        "tel_percept",
        "timeout",
        "to",
        "to_thread",
        "try",
        "until",
        "wait",
        "wait_case",
        "not",
        "once",
        "in",
        "mod",
        "rem",
        "union",
        "diff",
        "inter",
    ]
)
DECLARATION_KINDS = frozenset(
    {
        "rel",
        "dyn",
        "fun",
        "mrel",
        "mfun",
        "act",
        "tel",
        "tel_start",
        "tel_atomic",
        "tel_percept",
        "tel_action",
        "tel_percepts",
        "tel_actions",
    }
)
_ITEM_KEYWORDS = DECLARATION_KINDS | {"def"}
_CODE_TYPES = frozenset({"fun", "rel", "act", "tel", "dyn"})
_MODES = frozenset({"!", "?", "??", "@"})
_UPDATE_KINDS = {"remember": 1, "forget": 1, "forget_remember": 2}

MAX_NESTING = 50
"""How deeply terms, conditions and types may nest (brackets, operands, ``not``, ...).

Every later stage walks the tree recursively, so a bound here keeps them all within Python's
default recursion limit; real programs nest a dozen levels at most."""


class _AbandonItemError(Exception):
    """Raised inside an item to abandon it (syntax error or unsupported construct)."""

    def __init__(self, error: SourceError | None, unsupported: t.Unsupported | None) -> None:
        super().__init__()
        self.error = error
        self.unsupported = unsupported


class _TooDeepError(_AbandonItemError):
    """Nesting over :data:`MAX_NESTING`: abandons the item, never retried another way."""


class Parser:
    """Parses one source text; see :func:`parse`."""

    def __init__(self, text: str, source: str) -> None:
        self.text = text
        self.source = source
        self.errors: list[SourceError] = []
        self.tokens = tokenize(text, source, self.errors)
        self.index = 0
        self.stop = 0
        self.end_token = self.tokens[-1]
        self.no_concat = 0
        self.depth = 0
        self.unsupported: list[t.Unsupported] = []

    # -- token access ---------------------------------------------------------------------

    def peek(self, ahead: int = 0) -> Token:
        index = self.index + ahead
        return self.tokens[index] if index < self.stop else self.end_token

    def advance(self) -> Token:
        token = self.peek()
        if self.index < self.stop:
            self.index += 1
        return token

    def at(self, text: str, kind: Kind = Kind.PUNCT) -> bool:
        token = self.peek()
        return token.kind is kind and token.text == text and not token.quoted

    def at_word(self, word: str) -> bool:
        return self.at(word, Kind.ATOM)

    def accept(self, text: str, kind: Kind = Kind.PUNCT) -> bool:
        if self.at(text, kind):
            self.advance()
            return True
        return False

    def expect(self, text: str, what: str | None = None) -> Token:
        if not self.at(text):
            self.fail(f"'{text}'" if what is None else what)
        return self.advance()

    def fail(self, expected: str, token: Token | None = None) -> NoReturn:
        token = token or self.peek()
        raise _AbandonItemError(
            SourceError.at(
                f"syntax error: expected {expected}, found {token.describe()}",
                self.source,
                self.text,
                token.offset,
            ),
            None,
        )

    @contextmanager
    def nested(self) -> Iterator[None]:
        """One level of nesting, and any that a left-associative chain adds inside it."""
        self.nest()
        entered = self.depth
        try:
            yield
        finally:
            self.depth = entered - 1

    def nest(self) -> None:
        """Enters one level of nesting (left by :meth:`nested`)."""
        self.depth += 1
        if self.depth > MAX_NESTING:
            token = self.peek()
            raise _TooDeepError(
                SourceError.at(
                    f"nested more than {MAX_NESTING} levels deep",
                    self.source,
                    self.text,
                    token.offset,
                ),
                None,
            )

    def unsupported_here(self, what: str, offset: int) -> NoReturn:
        raise _AbandonItemError(None, t.Unsupported(what, offset))

    def note_unsupported(self, what: str, offset: int) -> None:
        self.unsupported.append(t.Unsupported(what, offset))

    # -- items ----------------------------------------------------------------------------

    def _item_starts(self) -> list[int]:
        """Indices of the tokens that start program items (layout rule)."""
        starts = []
        braces = 0
        for index, token in enumerate(self.tokens[:-1]):
            # A doc string may sit at the margin under its declaration.
            at_margin = token.column == 1 and token.kind is not Kind.STRING
            if at_margin and (
                braces == 0 or (token.kind is Kind.ATOM and token.text in _ITEM_KEYWORDS)
            ):
                braces = 0
                starts.append(index)
            elif index == 0:
                starts.append(index)
            if token.kind is Kind.PUNCT:
                if token.text == "{":
                    braces += 1
                elif token.text == "}":
                    braces = max(0, braces - 1)
        return starts

    def parse(self) -> t.ProgramTree:
        items: list[t.Item] = []
        starts = self._item_starts()
        bounds = [*starts, len(self.tokens) - 1]
        for begin, end in itertools.pairwise(bounds):
            if len(self.errors) >= MAX_ERRORS:
                break
            self.index = begin
            self.stop = end
            last = self.tokens[end - 1]
            self.end_token = Token(
                Kind.END,
                "",
                None,
                last.end,
                last.line,
                last.column + last.end - last.offset,
                True,
                end=last.end,
            )
            first = self.tokens[begin]
            if first.column != 1:
                self.errors.append(
                    SourceError.at(
                        "a program item must start at the left end of a line "
                        "(continuation lines are indented)",
                        self.source,
                        self.text,
                        first.offset,
                    )
                )
            try:
                item = self.item()
                if self.at(".") and self.peek(1).kind is Kind.END:
                    self.advance()
                if self.peek().kind is not Kind.END:
                    self.fail("the end of the item (a new item starts at the left margin)")
                items.append(item)
            except _AbandonItemError as abandon:
                if abandon.error is not None:
                    self.errors.append(abandon.error)
                if abandon.unsupported is not None:
                    items.append(abandon.unsupported)
        return t.ProgramTree(self.source, self.text, tuple(items), tuple(self.unsupported))

    def item(self) -> t.Item:
        token = self.peek()
        if token.kind is Kind.ATOM and not token.quoted:
            if token.text == "def":
                return self.type_definition()
            if token.text in DECLARATION_KINDS:
                return self.declaration()
            if (
                token.text in ("int", "num")
                and self.peek(1).kind is Kind.ATOM
                and (self.peek(2).text == ":=")
            ):
                self.unsupported_here("global variable declaration", token.offset)
        if self.at("?-"):
            self.unsupported_here("'?-' directive", token.offset)
        return self.rule()

    # -- type definitions and declarations ------------------------------------------------

    def type_definition(self) -> t.TypeDef:
        start = self.advance()
        name_token = self.peek()
        if name_token.kind is not Kind.ATOM:
            self.fail("a type name")
        self.advance()
        params: list[str] = []
        if self.at("(") and not self.peek().spaced:
            self.advance()
            if not self.at(")"):
                while True:
                    var = self.peek()
                    if var.kind is not Kind.VAR:
                        self.fail("a type variable")
                    params.append(self.advance().text)
                    if not self.accept(","):
                        break
            self.expect(")")
        if self.accept("::="):
            body = self.enumeration()
            macro = False
        elif self.accept("=="):
            body = self.type_union()
            macro = True
        else:
            self.fail("'::=' or '=='")
        if self.peek().kind is Kind.STRING:
            self.advance()
        return t.TypeDef(name_token.text, tuple(params), macro, body, start.offset)

    def enumeration(self) -> t.TypeExpr:
        start = self.peek()
        if self.at("(") and self._range_ahead(1):
            self.advance()
            body = self.enumeration()
            self.expect(")")
            return body
        if self._range_ahead(0):
            low = self.signed_int()
            self.expect("..")
            high = self.signed_int()
            if high < low:
                raise _AbandonItemError(
                    SourceError.at(
                        f"empty range {low} .. {high}", self.source, self.text, start.offset
                    ),
                    None,
                )
            return t.TRange(low, high, start.offset)
        constants: list[t.Atom | t.Num | t.Str] = []
        constructors: list[t.TName] = []
        while True:
            token = self.peek()
            if token.kind is Kind.ATOM and self.peek(1).text == "(" and not self.peek(1).spaced:
                constructors.append(self.type_term())
            elif token.kind is Kind.ATOM:
                constants.append(t.Atom(self.advance().text, token.offset))
            elif token.kind is Kind.STRING:
                constants.append(t.Str(self.advance().text, token.offset))
            elif token.kind in (Kind.INT, Kind.FLOAT) or self.at("-"):
                constants.append(t.Num(self.signed_number(), token.offset))
            else:
                self.fail("a constant or a constructor such as f(T)")
            if not self.accept("|"):
                break
        enum = t.TEnum(tuple(constants), start.offset) if constants else None
        cons = t.TConstructors(tuple(constructors), start.offset) if constructors else None
        if enum is not None and cons is not None:
            return t.TUnion((enum, cons), start.offset)
        return enum if enum is not None else cons  # type: ignore[return-value]

    def _range_ahead(self, skip: int) -> bool:
        ahead = skip
        if self.peek(ahead).text == "-":
            ahead += 1
        return self.peek(ahead).kind is Kind.INT and self.peek(ahead + 1).text == ".."

    def signed_int(self) -> int:
        negative = self.accept("-")
        token = self.peek()
        if token.kind is not Kind.INT:
            self.fail("an integer")
        self.advance()
        assert isinstance(token.value, int)
        return -token.value if negative else token.value

    def signed_number(self) -> int | float:
        negative = self.accept("-")
        token = self.peek()
        if token.kind not in (Kind.INT, Kind.FLOAT):
            self.fail("a number")
        self.advance()
        assert token.value is not None
        return -token.value if negative else token.value

    def type_union(self) -> t.TypeExpr:
        start = self.peek()
        members = [self.type_expr()]
        while self.accept("||"):
            members.append(self.type_expr())
        return members[0] if len(members) == 1 else t.TUnion(tuple(members), start.offset)

    def type_term(self) -> t.TName:
        token = self.advance()
        args: list[t.TypeExpr] = []
        self.expect("(")
        if not self.at(")"):
            while True:
                if self.peek().kind is Kind.PUNCT and self.peek().text in _MODES:
                    self.advance()  # inner modes: the checker uses the outer mode only
                args.append(self.type_expr())
                if not self.accept(","):
                    break
        self.expect(")")
        return t.TName(token.text, tuple(args), token.offset)

    def type_expr(self) -> t.TypeExpr:
        with self.nested():
            return self._type_expr()

    def _type_expr(self) -> t.TypeExpr:
        token = self.peek()
        if token.kind is Kind.VAR:
            self.advance()
            return t.TVar(token.text, token.offset)
        if token.kind is Kind.ATOM:
            following = self.peek(1)
            has_args = following.text == "(" and not following.spaced
            if token.text in _CODE_TYPES and not token.quoted and has_args:
                return self.code_type()
            if has_args:
                return self.type_term()
            self.advance()
            return t.TName(token.text, (), token.offset)
        if self.at("("):
            self.advance()
            items = [self.type_expr()]
            while self.accept(","):
                items.append(self.type_expr())
            self.expect(")")
            return items[0] if len(items) == 1 else t.TTuple(tuple(items), token.offset)
        if self._range_ahead(0):
            return self.enumeration()
        self.fail("a type")

    def code_type(self) -> t.TCode:
        token = self.advance()
        self.expect("(")
        args: list[t.ModedType] = []
        if not self.at(")"):
            while True:
                args.append(self.moded_type())
                if not self.accept(","):
                    break
        self.expect(")")
        result = None
        if token.text == "fun":
            self.expect("->")
            result = self.type_expr()
        return t.TCode(token.text, tuple(args), result, token.offset)

    def moded_type(self) -> t.ModedType:
        start = self.peek()
        label = None
        if start.kind is Kind.VAR and self.peek(1).text == ":":
            label = self.advance().text
            self.advance()
        mode = None
        if self.peek().kind is Kind.PUNCT and self.peek().text in _MODES:
            mode = self.advance().text
            if self.at(",") or self.at(")"):
                return t.ModedType(mode, t.TName("term", (), start.offset), start.offset, label)
        type_expr = self.type_expr()
        default = None
        if self.at_word("default"):
            self.advance()
            default = self.expr()
        return t.ModedType(mode, type_expr, start.offset, label, default)

    def declaration(self) -> t.Item:
        start = self.advance()
        kind = {"tel_percepts": "tel_percept", "tel_actions": "tel_action"}.get(
            start.text, start.text
        )
        signatures = [self.signature(kind)]
        while self.accept(","):
            signatures.append(self.signature(kind))
        if self.peek().kind is Kind.STRING:
            self.advance()
        if kind == "act":
            self.unsupported_here("'act' declaration (QuLog action)", start.offset)
        return t.Declaration(kind, tuple(signatures), start.offset)

    def signature(self, kind: str) -> t.Signature:
        token = self.peek()
        if token.kind is not Kind.ATOM:
            self.fail("a name to declare")
        self.advance()
        args: list[t.ModedType] = []
        if not (self.at("(") and not self.peek().spaced):
            self.fail(f"'(' right after '{token.text}' (write {token.text}() for no arguments)")
        self.advance()
        if not self.at(")"):
            while True:
                args.append(self.moded_type())
                if not self.accept(","):
                    break
        self.expect(")")
        result = None
        if kind in ("fun", "mfun"):
            self.expect("->", "'->' and the result type")
            result = self.type_expr()
        return t.Signature(token.text, tuple(args), result, token.offset)

    # -- rules ----------------------------------------------------------------------------

    def rule(self) -> t.Item:
        start = self.peek()
        head_expr = self.primary()
        if not isinstance(head_expr, t.Compound):
            self.fail("a rule head such as name(Args)", start)
        head = head_expr
        commit = None
        if self.accept("::"):
            commit = self.conditions()
        if self.at("{"):
            if commit is not None:
                self.fail("'<=', '->' or '~>' (a TR procedure head has no '::' guard)")
            return self.procedure(head)
        if self.accept("<="):
            return t.RelRule(head, commit, self.conditions(), start.offset)
        if self.accept("->"):
            return t.FunRule(head, commit, self.expr(), start.offset)
        if self.at("~>"):
            self.unsupported_here("action rule '~>' (QuLog action definition)", start.offset)
        if self.peek().kind is Kind.END or (self.at(".") and self.peek(1).kind is Kind.END):
            return t.RelRule(head, commit, None, start.offset)
        self.fail("'<=', '->', '~>', '{' or the end of the rule")

    def procedure(self, head: t.Compound) -> t.Procedure:
        self.expect("{")
        rules: list[t.TRRule] = []
        while True:
            while self.accept(">>>") or self.accept("<<<") or self.accept("."):
                pass
            if self.accept("}"):
                break
            if self.peek().kind is Kind.END:
                self.fail("'}' to close the procedure body")
            rules.append(self.tr_rule())
        if not rules:
            raise _AbandonItemError(
                SourceError.at(
                    f"procedure {head.name} has no rules", self.source, self.text, head.pos
                ),
                None,
            )
        return t.Procedure(head, tuple(rules), head.pos)

    def tr_rule(self) -> t.TRRule:
        start = self.peek()
        guard = self.conditions()
        while_kind = None
        while_cond = None
        min_time = None
        for kind in ("or_while", "commit_while"):
            if self.at_word(kind):
                self.advance()
                while_kind = kind
                if not self.at_word("min_time"):
                    while_cond = self.conditions()
                if self.at_word("min_time"):
                    self.advance()
                    min_time = self.expr()
                break
        if self.at_word("min_time"):
            self.fail("'or_while' or 'commit_while' before 'min_time'")
        if self.accept("~+>"):
            updates = self.updates()
            return t.TRRule(
                guard, while_kind, while_cond, min_time, (), None, updates, start.offset
            )
        self.expect("~>", "'~>' after the guard")
        actions: tuple[t.Expr, ...] = ()
        timed = None
        if self.at("(") and self.peek(1).text == ")":
            self.advance()
            self.advance()
        elif self.at("["):
            timed = self.timed_sequence()
        elif self.at("("):
            self.advance()
            actions = tuple(self.action_list())
            self.expect(")")
        else:
            actions = tuple(self.action_list())
        updates: tuple[t.Update, ...] = ()
        if self.accept("++"):
            updates = self.updates()
        return t.TRRule(
            guard, while_kind, while_cond, min_time, actions, timed, updates, start.offset
        )

    def action_list(self) -> list[t.Expr]:
        actions = [self.action()]
        while self.accept(","):
            actions.append(self.action())
        return actions

    def action(self) -> t.Expr:
        token = self.peek()
        if token.kind not in (Kind.ATOM, Kind.VAR):
            self.fail("a robotic action or a procedure call such as name(Args)")
        return self.primary()

    def timed_sequence(self) -> tuple[t.TimedStep, ...]:
        self.expect("[")
        steps: list[t.TimedStep] = []
        while True:
            token = self.peek()
            action = self.action()
            duration = None
            if self.accept(":"):
                duration = self.expr()
            steps.append(t.TimedStep(action, duration, token.offset))
            if duration is None or not self.accept(","):
                break
        self.expect("]", "']' (only the last step of a timed sequence may omit ':Duration')")
        return tuple(steps)

    def updates(self) -> tuple[t.Update, ...]:
        if self.accept("{"):
            found = self.update_sequence()
            self.expect("}")
            return found
        return self.update_sequence()

    def update_sequence(self) -> tuple[t.Update, ...]:
        found: list[t.Update] = []
        while True:
            update = self.update()
            if update is not None:
                found.append(update)
            if not self.accept(";"):
                break
        return tuple(found)

    def update(self) -> t.Update | None:
        token = self.peek()
        if token.kind is Kind.ATOM and self.peek(1).text in (":=", "+:=", "-:="):
            self.advance()
            self.advance()
            self.expr()
            self.note_unsupported("global variable assignment", token.offset)
            return None
        term = self.primary()
        if self.at_word("to") or self.at_word("to_thread"):
            self.advance()
            self.primary()
            if self.accept("@"):
                self.primary()
            self.note_unsupported("message send 'to'", token.offset)
            return None
        if isinstance(term, t.Compound) and term.name in _UPDATE_KINDS:
            wanted = _UPDATE_KINDS[term.name]
            if len(term.args) != wanted:
                raise _AbandonItemError(
                    SourceError.at(
                        f"{term.name} takes {wanted} list argument{'s' if wanted > 1 else ''}",
                        self.source,
                        self.text,
                        term.pos,
                    ),
                    None,
                )
            return t.Update(term.name, term.args, term.pos)
        self.note_unsupported(
            f"QuLog action '{getattr(term, 'name', '?')}' after '++'", token.offset
        )
        return None

    # -- conditions -----------------------------------------------------------------------

    def conditions(self) -> t.Goal:
        start = self.peek()
        goals = [self.a_condition()]
        while self.accept("&"):
            goals.append(self.a_condition())
        return goals[0] if len(goals) == 1 else t.Conj(tuple(goals), start.offset)

    def var_sequence(self) -> tuple[t.Var, ...]:
        found = []
        parenthesised = (
            self.at("(")
            and self.peek(1).kind is Kind.VAR
            and (self.peek(2).text in (",", ")"))
            and self._closes_var_list()
        )
        if parenthesised:
            self.advance()
        while True:
            token = self.peek()
            if token.kind is not Kind.VAR:
                self.fail("a variable")
            found.append(t.Var(self.advance().text, token.offset))
            if not self.accept(","):
                break
        if parenthesised:
            self.expect(")")
        return tuple(found)

    def _closes_var_list(self) -> bool:
        ahead = 1
        while self.peek(ahead).kind is Kind.VAR:
            if self.peek(ahead + 1).text == ")":
                return self.peek(ahead + 2).text == "("
            if self.peek(ahead + 1).text != ",":
                return False
            ahead += 2
        return False

    def a_condition(self) -> t.Goal:
        with self.nested():
            return self._a_condition()

    def _a_condition(self) -> t.Goal:
        token = self.peek()
        if token.kind is Kind.ATOM and not token.quoted:
            if token.text == "forall":
                self.advance()
                variables = self.var_sequence()
                self.expect("(", "'(' after the forall variables")
                antecedent = self.exists_conditions()
                self.expect("=>", "'=>' in forall")
                consequent = self.exists_conditions()
                self.expect(")")
                return t.Forall(variables, antecedent, consequent, token.offset)
            if token.text == "not":
                self.advance()
                if self.at_word("exists"):
                    self.advance()
                    variables = self.var_sequence()
                    return t.Not(variables, self.a_condition(), token.offset)
                return t.Not((), self.a_condition(), token.offset)
            if token.text == "once":
                self.advance()
                return t.Once(self.a_condition(), token.offset)
            if token.text == "exists":
                self.advance()
                variables = self.var_sequence()
                return t.Exists(variables, self.a_condition(), token.offset)
        return self.simple_condition()

    def exists_conditions(self) -> t.Goal:
        token = self.peek()
        if self.at_word("exists"):
            self.advance()
            variables = self.var_sequence()
            return t.Exists(variables, self.conditions(), token.offset)
        return self.conditions()

    def simple_condition(self) -> t.Goal:
        token = self.peek()
        if self.at("("):
            saved = self.index
            try:
                self.advance()
                inner = self.exists_conditions()
                self.expect(")")
                if not self._continues_a_term(self.peek()):
                    return inner
            except _TooDeepError:
                raise
            except _AbandonItemError:
                pass
            self.index = saved
        if (
            token.kind is Kind.ATOM
            and token.text == "type"
            and not token.quoted
            and (self.peek(1).text == "(" and not self.peek(1).spaced)
        ):
            self.advance()
            self.advance()
            term = self.expr()
            self.expect(",", "',' and a type")
            type_expr = self.moded_type()
            self.expect(")")
            return t.TypeTest(term, type_expr.type, token.offset)
        left = self.expr()
        follower = self.peek()
        if (
            follower.kind is Kind.PUNCT or (follower.kind is Kind.ATOM and not follower.quoted)
        ) and follower.text in _COMPARISONS:
            self.advance()
            right = self.expr()
            return t.Compare(follower.text, left, right, follower.offset)
        if self.accept("=?"):
            return self.list_split(left, follower)
        if isinstance(left, t.Compound):
            return t.Call(left.name, left.args, left.pos)
        if isinstance(left, t.Atom) and left.name in ("true", "false"):
            return t.Call(left.name, (), left.pos)
        if isinstance(left, t.Atom):
            self.fail(f"a condition (write {left.name}() to call a zero-argument relation)", token)
        self.fail("a condition", token)

    def _continues_a_term(self, token: Token) -> bool:
        """Whether ``token`` after ``( ... )`` makes the bracket part of a term, as in
        ``(X + 1) > 2``, rather than a bracketed condition."""
        if self.no_concat and token.text in ("<>", "++"):
            return False
        if token.kind is Kind.PUNCT:
            return token.text in _COMPARISONS or token.text in _INFIX or token.text == "=?"
        return token.kind is Kind.ATOM and token.text in (_COMPARISONS | _WORD_OPERATORS)

    def list_split(self, subject: t.Expr, operator: Token) -> t.ListSplit:
        parts = [self.split_part()]
        while self.at("<>?") or self.at("<>"):
            self.advance()
            parts.append(self.split_part())
        if self.at("++?"):
            self.unsupported_here("string pattern '=? ... ++? ...'", operator.offset)
        if len(parts) < 2:
            self.fail("'<>?' and a second list pattern")
        return t.ListSplit(subject, tuple(parts), operator.offset)

    def split_part(self) -> tuple[t.Expr, t.Goal | None]:
        self.no_concat += 1
        try:
            pattern = self.expr()
            condition = self.conditions() if self.accept("::") else None
        finally:
            self.no_concat -= 1
        return pattern, condition

    # -- terms ----------------------------------------------------------------------------

    def expr(self, max_precedence: int = 600) -> t.Expr:
        with self.nested():
            return self._expr(max_precedence)

    def _expr(self, max_precedence: int) -> t.Expr:
        left = self.prefix_expr()
        while True:
            token = self.peek()
            if token.kind is Kind.PUNCT or (
                token.kind is Kind.ATOM
                and not token.quoted
                and (token.text in _WORD_OPERATORS or token.text in _SET_OPERATORS)
            ):
                op = token.text
            else:
                break
            if op in _SET_OPERATORS:
                self.unsupported_here(f"set operator '{op}'", token.offset)
            if op not in _INFIX:
                break
            precedence, associativity = _INFIX[op]
            if precedence > max_precedence or (self.no_concat and op in ("<>", "++")):
                break
            self.advance()
            right_max = precedence if associativity == "xfy" else precedence - 1
            right = self.expr(right_max)
            left = t.BinOp(op, left, right, token.offset)
            self.nest()  # a left-associative chain nests its earlier operands
            if associativity == "xfx":
                max_precedence = precedence - 1
        return left

    def prefix_expr(self) -> t.Expr:
        token = self.peek()
        if token.kind is Kind.PUNCT:
            if token.text == "-":
                self.advance()
                following = self.peek()
                if following.kind in (Kind.INT, Kind.FLOAT) and not following.spaced:
                    self.advance()
                    assert following.value is not None
                    return t.Num(-following.value, token.offset)
                return t.UnOp("-", self.expr(200), token.offset)
            if token.text == "+":
                self.advance()
                return self.expr(200)
            if token.text == "\\":
                self.advance()
                return t.UnOp("\\", self.expr(200), token.offset)
            if token.text == "#":
                self.advance()
                return t.UnOp("#", self.expr(50), token.offset)
            if token.text == "$":
                self.unsupported_here("global variable '$name'", token.offset)
        return self.primary()

    def primary(self) -> t.Expr:
        token = self.peek()
        kind = token.kind
        if kind is Kind.VAR:
            self.advance()
            if self.at("(") and not self.peek().spaced:
                self.unsupported_here("call through a variable functor", token.offset)
            return t.Var(token.text, token.offset)
        if kind in (Kind.INT, Kind.FLOAT):
            self.advance()
            assert token.value is not None
            return t.Num(token.value, token.offset)
        if kind is Kind.STRING:
            self.advance()
            return t.Str(token.text, token.offset)
        if kind is Kind.ATOM:
            if token.text in RESERVED and not token.quoted:
                self.fail("a term", token)
            self.advance()
            if self.at("(") and not self.peek().spaced:
                self.advance()
                args: list[t.Expr] = []
                if not self.at(")"):
                    while True:
                        args.append(self.expr())
                        if not self.accept(","):
                            break
                self.expect(")", "')' or ',' in the argument list")
                if self.at("(") and not self.peek().spaced:
                    self.unsupported_here("higher-order application f(...)(...)", token.offset)
                return t.Compound(token.text, tuple(args), token.offset)
            return t.Atom(token.text, token.offset)
        if kind is Kind.PUNCT:
            if token.text == "(":
                self.advance()
                if self.accept(")"):
                    return t.TupleExpr((), token.offset)
                first = self.expr()
                if self.accept(","):
                    items = [first, self.expr()]
                    while self.accept(","):
                        items.append(self.expr())
                    self.expect(")")
                    return t.TupleExpr(tuple(items), token.offset)
                self.expect(")")
                return first
            if token.text == "[":
                return self.list_expr()
            if token.text == "{":
                self.unsupported_here("set term '{...}'", token.offset)
        self.fail("a term", token)

    def list_expr(self) -> t.Expr:
        start = self.advance()
        if self.accept("]"):
            return t.Atom("[]", start.offset)
        saved_concat = self.no_concat
        self.no_concat = 0
        try:
            first = self.expr()
            if self.accept("::"):
                exists: tuple[t.Var, ...] = ()
                if self.at_word("exists"):
                    self.advance()
                    exists = self.var_sequence()
                condition = self.conditions()
                self.expect("]", "']' to close the list comprehension")
                return t.Comprehension(first, exists, condition, start.offset)
            items = [first]
            tail: t.Expr | None = None
            while True:
                if self.accept(","):
                    if self.at(".."):
                        dots = self.advance()
                        tail = t.Var("_", dots.offset) if self.at("]") else self.expr()
                        break
                    items.append(self.expr())
                    continue
                if self.at(",.."):
                    dots = self.advance()
                    tail = t.Var("_", dots.offset) if self.at("]") else self.expr()
                elif self.accept("|"):
                    tail = self.expr()
                break
            self.expect("]", "',', ',..', '|' or ']' in the list")
        finally:
            self.no_concat = saved_concat
        return t.ListExpr(tuple(items), tail, start.offset)


def parse(text: str, source: str = "<string>") -> tuple[t.ProgramTree, list[SourceError]]:
    """Parses a program; returns its tree and the syntax errors found (the first
    :data:`~cogbaxter.tr.lexer.MAX_ERRORS`; parsing stops there).

    Items with a syntax error are left out of the tree. Constructs outside the supported
    subset appear as :class:`~cogbaxter.tr.tree.Unsupported` items, or in the tree's
    ``unsupported`` list when they sit inside a TR rule's ``++`` part.
    """
    parser = Parser(text, source)
    program = parser.parse()
    return program, parser.errors


def _parse_fragment(text: str, source: str, rule: Callable[[Parser], _R]) -> _R:
    parser = Parser(text, source)
    if parser.errors:
        raise parser.errors[0]
    parser.index = 0
    parser.stop = len(parser.tokens) - 1
    parser.end_token = parser.tokens[-1]
    try:
        result = rule(parser)
        if parser.peek().kind is not Kind.END:
            parser.fail("the end of the text")
    except _AbandonItemError as abandon:
        if abandon.error is not None:
            raise abandon.error from None
        assert abandon.unsupported is not None
        raise SourceError.at(
            f"unsupported: {abandon.unsupported.what}", source, text, abandon.unsupported.pos
        ) from None
    return result


def parse_expr(text: str, source: str = "<term>") -> t.Expr:
    """Parses one term (for task calls and percepts given as text).

    Raises:
        SourceError: on a syntax error.
    """
    return _parse_fragment(text, source, Parser.expr)


def parse_goal(text: str, source: str = "<query>") -> t.Goal:
    """Parses a condition (a query).

    Raises:
        SourceError: on a syntax error.
    """
    return _parse_fragment(text, source, Parser.conditions)
