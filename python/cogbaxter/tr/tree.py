"""The syntax tree of a TeleoR program, as the parser builds it.

Every node records ``pos``, the 0-based character offset in the source where it starts, so
the checker and the compiler can report file:line:column. Nodes are frozen dataclasses;
later stages never modify them.
"""

from __future__ import annotations

from dataclasses import dataclass, field

# ---------------------------------------------------------------------------------------------
# Terms and expressions


@dataclass(frozen=True)
class Var:
    """A variable; ``_`` is anonymous (every occurrence is a different variable)."""

    name: str
    pos: int

    @property
    def anonymous(self) -> bool:
        """Whether this is the anonymous variable ``_``."""
        return self.name == "_"


@dataclass(frozen=True)
class Atom:
    """An atom such as ``left`` or ``'A b'``."""

    name: str
    pos: int


@dataclass(frozen=True)
class Num:
    """An integer or floating-point number."""

    value: int | float
    pos: int


@dataclass(frozen=True)
class Str:
    """A double-quoted string."""

    value: str
    pos: int


@dataclass(frozen=True)
class Compound:
    """``name(args)``: a relation call, function call, constructor or action, by context."""

    name: str
    args: tuple[Expr, ...]
    pos: int


@dataclass(frozen=True)
class ListExpr:
    """``[a, b,..Tail]``; ``tail`` is None for a complete list."""

    items: tuple[Expr, ...]
    tail: Expr | None
    pos: int


@dataclass(frozen=True)
class TupleExpr:
    """``(a, b, ...)`` with at least two elements, or ``()``."""

    items: tuple[Expr, ...]
    pos: int


@dataclass(frozen=True)
class BinOp:
    """An infix function application such as ``X + 1`` or ``L1 <> L2``."""

    op: str
    left: Expr
    right: Expr
    pos: int


@dataclass(frozen=True)
class UnOp:
    """A prefix function application: ``-X``, ``#L`` (length), ``\\X``."""

    op: str
    operand: Expr
    pos: int


@dataclass(frozen=True)
class Comprehension:
    """``[Template :: exists Vars Condition]``: the list of Template over the solutions."""

    template: Expr
    exists: tuple[Var, ...]
    condition: Goal
    pos: int


Expr = Var | Atom | Num | Str | Compound | ListExpr | TupleExpr | BinOp | UnOp | Comprehension

# ---------------------------------------------------------------------------------------------
# Conditions


@dataclass(frozen=True)
class Call:
    """A call of a relation (user, percept, dynamic or built-in), e.g. ``on(X, Y)``."""

    name: str
    args: tuple[Expr, ...]
    pos: int


@dataclass(frozen=True)
class Conj:
    """``G1 & G2 & ...``."""

    goals: tuple[Goal, ...]
    pos: int


@dataclass(frozen=True)
class Not:
    """``not G`` (negation as failure); ``exists`` names G's local variables."""

    exists: tuple[Var, ...]
    goal: Goal
    pos: int


@dataclass(frozen=True)
class Once:
    """``once G``: the first solution of G only."""

    goal: Goal
    pos: int


@dataclass(frozen=True)
class Exists:
    """``exists Vars G``: G with Vars local (only meaningful inside not, forall, ...)."""

    vars: tuple[Var, ...]
    goal: Goal
    pos: int


@dataclass(frozen=True)
class Forall:
    """``forall Vars (Antecedent => Consequent)``."""

    vars: tuple[Var, ...]
    antecedent: Goal
    consequent: Goal
    pos: int


@dataclass(frozen=True)
class Compare:
    """A binary test: ``=``, ``\\=``, ``==``, ``\\==``, ``<``, ``=<``, ``>``, ``>=``,
    ``@<``, ``@=<``, ``@>``, ``@>=``, ``=@`` or ``in``."""

    op: str
    left: Expr
    right: Expr
    pos: int


@dataclass(frozen=True)
class ListSplit:
    """``L =? P1 :: C1 <>? P2 :: C2 <>? ...``: every way of splitting list L into parts
    that match the patterns and satisfy their conditions (``<>`` is accepted for ``<>?``)."""

    subject: Expr
    parts: tuple[tuple[Expr, Goal | None], ...]
    pos: int


@dataclass(frozen=True)
class TypeTest:
    """``type(Term, Type)``: Term is bound and of the given type."""

    term: Expr
    type: TypeExpr
    pos: int


Goal = Call | Conj | Not | Once | Exists | Forall | Compare | ListSplit | TypeTest

# ---------------------------------------------------------------------------------------------
# Types


@dataclass(frozen=True)
class TName:
    """A named type, built-in (``int``, ``atom``, ``list(T)``, ...) or user-defined."""

    name: str
    args: tuple[TypeExpr, ...]
    pos: int


@dataclass(frozen=True)
class TVar:
    """A type variable (``T`` in ``list(T)``)."""

    name: str
    pos: int


@dataclass(frozen=True)
class TRange:
    """``M .. N``: the integers from M to N."""

    low: int
    high: int
    pos: int


@dataclass(frozen=True)
class TEnum:
    """``a | b | c``: an enumeration of atoms, numbers or strings."""

    values: tuple[Atom | Num | Str, ...]
    pos: int


@dataclass(frozen=True)
class TConstructors:
    """``f(T1) | g(T2, T3)``: compound terms built with these constructors."""

    constructors: tuple[TName, ...]
    pos: int


@dataclass(frozen=True)
class TUnion:
    """``t1 || t2 || ...``."""

    members: tuple[TypeExpr, ...]
    pos: int


@dataclass(frozen=True)
class TTuple:
    """``(T1, T2, ...)``: the type of QuLog tuples."""

    items: tuple[TypeExpr, ...]
    pos: int


@dataclass(frozen=True)
class TCode:
    """A code type: ``fun(...) -> T``, ``rel(...)``, ``act(...)``, ``tel(...)``, ``dyn(...)``."""

    kind: str
    args: tuple[ModedType, ...]
    result: TypeExpr | None
    pos: int


TypeExpr = TName | TVar | TRange | TEnum | TConstructors | TUnion | TTuple | TCode


@dataclass(frozen=True)
class ModedType:
    """An argument type with its mode (``!``, ``?``, ``??``, ``@``; None = the default)."""

    mode: str | None
    type: TypeExpr
    pos: int
    label: str | None = None
    default: Expr | None = None


# ---------------------------------------------------------------------------------------------
# TR rules


@dataclass(frozen=True)
class TimedStep:
    """One step of a timed sequence ``[a:5, b]``; ``duration`` None for an open last step."""

    action: Expr
    duration: Expr | None
    pos: int


@dataclass(frozen=True)
class Update:
    """A belief-store update of a ``++``/``~+>`` part: remember, forget or forget_remember.

    ``kind`` is ``remember``, ``forget`` or ``forget_remember``; ``args`` holds one list
    expression (two for forget_remember).
    """

    kind: str
    args: tuple[Expr, ...]
    pos: int


@dataclass(frozen=True)
class TRRule:
    """``Guard [or_while|commit_while Cond] [min_time D] ~> Action [++ Updates]``.

    Attributes:
        guard: the rule's guard.
        while_kind: None, ``"or_while"`` or ``"commit_while"``.
        while_cond: the or_while / commit_while condition (None when only min_time).
        min_time: the min_time duration expression, or None.
        actions: the robotic actions (empty tuple for ``()``), or one procedure call; see
            ``timed``.
        timed: the steps of a timed sequence, or None when ``actions`` is used.
        updates: belief-store updates run after every task has been re-evaluated.
        pos: where the rule starts.
    """

    guard: Goal
    while_kind: str | None
    while_cond: Goal | None
    min_time: Expr | None
    actions: tuple[Expr, ...]
    timed: tuple[TimedStep, ...] | None
    updates: tuple[Update, ...]
    pos: int


# ---------------------------------------------------------------------------------------------
# Program items


@dataclass(frozen=True)
class Signature:
    """One declared name with its argument types (and result type for functions)."""

    name: str
    args: tuple[ModedType, ...]
    result: TypeExpr | None
    pos: int


@dataclass(frozen=True)
class Declaration:
    """``rel``, ``dyn``, ``fun``, ``mrel``, ``mfun``, ``act``, ``tel``, ``tel_start``,
    ``tel_atomic``, ``tel_percept`` or ``tel_action`` with its signatures."""

    kind: str
    signatures: tuple[Signature, ...]
    pos: int


@dataclass(frozen=True)
class TypeDef:
    """``def name ::= ...`` (``macro`` False) or ``def name == ...`` (``macro`` True)."""

    name: str
    params: tuple[str, ...]
    macro: bool
    body: TypeExpr
    pos: int


@dataclass(frozen=True)
class RelRule:
    """``Head :: Commit <= Body`` (both parts optional; neither for a fact)."""

    head: Compound
    commit: Goal | None
    body: Goal | None
    pos: int


@dataclass(frozen=True)
class FunRule:
    """``Head :: Commit -> Expression``."""

    head: Compound
    commit: Goal | None
    value: Expr
    pos: int


@dataclass(frozen=True)
class Procedure:
    """A TR procedure ``name(Params) { rules }``."""

    head: Compound
    rules: tuple[TRRule, ...]
    pos: int


@dataclass(frozen=True)
class Unsupported:
    """A construct outside the supported subset, kept so it can be reported or skipped."""

    what: str
    pos: int


Item = Declaration | TypeDef | RelRule | FunRule | Procedure | Unsupported


@dataclass(frozen=True)
class ProgramTree:
    """A parsed program: its items in source order plus anything unsupported found inside."""

    source: str
    text: str
    items: tuple[Item, ...]
    unsupported: tuple[Unsupported, ...] = field(default=())
