"""QuLog types as predicates over run-time terms, and the subtype relation between them.

Built-in types (reference manual, "Built In Types"): ``term``, ``atomic``, ``atom``, ``num``,
``int``, ``nat``, ``string``, ``list(T)``, tuples ``(T1, ..., Tn)``. User types come from
``def`` items: ranges ``M..N``, enumerations ``a | b``, constructors ``f(T) | g(T)`` (possibly
parameterised) and unions ``t1 || t2``. Code types (``fun(...)``, ``rel(...)``, ...) are
accepted in declarations and contain every term.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

from cogbaxter.tr import tree as t
from cogbaxter.tr.terms import CONS, NIL, TUPLE, QString, Term, atom, deref, list_items

BUILTIN_TYPE_NAMES = frozenset(
    {"term", "atomic", "atom", "num", "int", "nat", "string", "list", "bool"}
)


@dataclass(frozen=True)
class Type:
    """A resolved type: a predicate on ground terms, with a readable name."""

    name: str

    def contains(self, term: Term) -> bool:  # pragma: no cover - overridden
        """Whether the ground ``term`` belongs to this type."""
        raise NotImplementedError

    def finite_values(self) -> frozenset[Term] | None:
        """Every member, when the type is a finite set of constants; else None."""
        return None

    def __str__(self) -> str:
        return self.name


@dataclass(frozen=True)
class AnyType(Type):
    """``term``: every term."""

    def contains(self, term: Term) -> bool:
        return True


def _is_number(term: Term) -> bool:
    kind = type(term)
    return kind is int or kind is float


def _is_atom(term: Term) -> bool:
    return type(term) is str and term != NIL


@dataclass(frozen=True)
class Builtin(Type):
    """``atomic``, ``atom``, ``num``, ``int``, ``nat``, ``string`` or ``bool``."""

    def contains(self, term: Term) -> bool:
        term = deref(term)
        name = self.name
        if name == "atom":
            return _is_atom(term)
        if name == "num":
            return _is_number(term)
        if name == "int":
            return type(term) is int
        if name == "nat":
            return type(term) is int and term >= 0
        if name == "string":
            return type(term) is QString
        if name == "bool":
            return term in ("true", "false")
        return _is_atom(term) or _is_number(term) or type(term) is QString  # atomic


@dataclass(frozen=True)
class ListType(Type):
    """``list(T)``."""

    element: Type

    def contains(self, term: Term) -> bool:
        items = list_items(term)
        return items is not None and all(self.element.contains(item) for item in items)


@dataclass(frozen=True)
class TupleType(Type):
    """``(T1, ..., Tn)``."""

    items: tuple[Type, ...]

    def contains(self, term: Term) -> bool:
        term = deref(term)
        return (
            type(term) is tuple
            and term[0] is TUPLE
            and len(term) == len(self.items) + 1
            and all(kind.contains(arg) for kind, arg in zip(self.items, term[1:], strict=True))
        )


@dataclass(frozen=True)
class RangeType(Type):
    """``M .. N``."""

    low: int
    high: int

    def contains(self, term: Term) -> bool:
        term = deref(term)
        return type(term) is int and self.low <= term <= self.high

    def finite_values(self) -> frozenset[Term] | None:
        return frozenset(range(self.low, self.high + 1))


@dataclass(frozen=True)
class EnumType(Type):
    """``c1 | c2 | ...`` over atoms, numbers or strings."""

    values: frozenset[tuple[type, Term]]

    def contains(self, term: Term) -> bool:
        term = deref(term)
        try:
            return (type(term), term) in self.values
        except TypeError:
            return False

    def finite_values(self) -> frozenset[Term] | None:
        return frozenset(value for _, value in self.values)


@dataclass(frozen=True)
class ConstructorType(Type):
    """``f(T1, ...) | g(...)``: argument types per constructor ``(name, arity)``."""

    constructors: Mapping[tuple[str, int], tuple[Type, ...]]

    def __hash__(self) -> int:
        return hash(self.name)

    def contains(self, term: Term) -> bool:
        term = deref(term)
        if type(term) is not tuple or term[0] is CONS or term[0] is TUPLE:
            return False
        arg_types = self.constructors.get((term[0], len(term) - 1))
        return arg_types is not None and all(
            kind.contains(arg) for kind, arg in zip(arg_types, term[1:], strict=True)
        )


@dataclass(frozen=True)
class UnionType(Type):
    """``t1 || t2 || ...``."""

    members: tuple[Type, ...]

    def contains(self, term: Term) -> bool:
        return any(member.contains(term) for member in self.members)

    def finite_values(self) -> frozenset[Term] | None:
        values: set[Term] = set()
        for member in self.members:
            found = member.finite_values()
            if found is None:
                return None
            values |= found
        return frozenset(values)


@dataclass(frozen=True)
class NamedType(Type):
    """A reference to a user type (resolved lazily, so types may be recursive)."""

    table: TypeTable
    args: tuple[Type, ...]

    def __hash__(self) -> int:
        return hash((self.name, self.args))

    def __eq__(self, other: object) -> bool:
        return isinstance(other, NamedType) and (self.name, self.args) == (
            other.name,
            other.args,
        )

    def resolve(self) -> Type:
        """The definition with the type arguments substituted."""
        return self.table.definition(self.name, self.args)

    def contains(self, term: Term) -> bool:
        return self.resolve().contains(term)

    def finite_values(self) -> frozenset[Term] | None:
        return self.resolve().finite_values()

    def __str__(self) -> str:
        if not self.args:
            return self.name
        return f"{self.name}({', '.join(map(str, self.args))})"


ANY = AnyType("term")


def constant_value(node: t.Atom | t.Num | t.Str) -> Term:
    """The run-time value of a constant in the syntax tree."""
    if isinstance(node, t.Atom):
        return atom(node.name)
    if isinstance(node, t.Num):
        return node.value
    return QString(node.value)


class TypeTable:
    """The user's type definitions, resolving type expressions into :class:`Type` values."""

    def __init__(self) -> None:
        self.defs: dict[str, t.TypeDef] = {}
        self._cache: dict[tuple[str, tuple[Type, ...]], Type] = {}

    def add(self, definition: t.TypeDef) -> None:
        """Registers a ``def``; the caller has checked that the name is new."""
        self.defs[definition.name] = definition

    def is_defined(self, name: str) -> bool:
        """Whether ``name`` names a built-in or user type."""
        return name in self.defs or name in BUILTIN_TYPE_NAMES

    def definition(self, name: str, args: tuple[Type, ...]) -> Type:
        """The resolved body of user type ``name`` applied to ``args``."""
        key = (name, args)
        found = self._cache.get(key)
        if found is None:
            definition = self.defs.get(name)
            if definition is None:
                return ANY  # an unknown name, reported where it is used
            bindings = dict(zip(definition.params, args, strict=False))
            found = self.resolve(definition.body, bindings, label=name)
            self._cache[key] = found
        return found

    def resolve(
        self, expr: t.TypeExpr, bindings: Mapping[str, Type] | None = None, label: str = ""
    ) -> Type:
        """The :class:`Type` a type expression denotes (type variables bound by ``bindings``,
        unbound ones mean ``term``)."""
        bindings = bindings or {}
        if isinstance(expr, t.TVar):
            return bindings.get(expr.name, ANY)
        if isinstance(expr, t.TName):
            args = tuple(self.resolve(arg, bindings) for arg in expr.args)
            if expr.name == "term":
                return ANY
            if expr.name == "list":
                return ListType(f"list({args[0] if args else ANY})", args[0] if args else ANY)
            if expr.name in BUILTIN_TYPE_NAMES and not args:
                return Builtin(expr.name)
            return NamedType(expr.name, self, args)
        if isinstance(expr, t.TRange):
            return RangeType(label or f"{expr.low}..{expr.high}", expr.low, expr.high)
        if isinstance(expr, t.TEnum):
            values = frozenset((type(v), v) for v in map(constant_value, expr.values))
            return EnumType(label or "enumeration", values)
        if isinstance(expr, t.TConstructors):
            constructors = {
                (c.name, len(c.args)): tuple(self.resolve(arg, bindings) for arg in c.args)
                for c in expr.constructors
            }
            return ConstructorType(label or "constructors", constructors)
        if isinstance(expr, t.TUnion):
            members = tuple(self.resolve(member, bindings) for member in expr.members)
            return UnionType(label or " || ".join(map(str, members)), members)
        if isinstance(expr, t.TTuple):
            items = tuple(self.resolve(item, bindings) for item in expr.items)
            return TupleType(f"({', '.join(map(str, items))})", items)
        return ANY  # code types: atoms or terms naming code

    def is_subtype(self, sub: Type, sup: Type, depth: int = 0) -> bool:
        """Whether every member of ``sub`` is a member of ``sup`` (conservatively false when
        that cannot be decided from the definitions)."""
        if depth > 32:
            return False
        if isinstance(sup, AnyType) or sub == sup:
            return True
        if isinstance(sub, NamedType):
            return self.is_subtype(sub.resolve(), sup, depth + 1)
        if isinstance(sup, NamedType):
            return self.is_subtype(sub, sup.resolve(), depth + 1)
        if isinstance(sub, UnionType):
            return all(self.is_subtype(m, sup, depth + 1) for m in sub.members)
        if isinstance(sup, UnionType) and any(
            self.is_subtype(sub, m, depth + 1) for m in sup.members
        ):
            return True
        values = sub.finite_values()
        if values is not None:
            return all(sup.contains(value) for value in values)
        if isinstance(sub, Builtin) and isinstance(sup, Builtin):
            chains = {
                "nat": {"int", "num", "atomic"},
                "int": {"num", "atomic"},
                "num": {"atomic"},
                "atom": {"atomic"},
                "string": {"atomic"},
            }
            return sup.name in chains.get(sub.name, set())
        if isinstance(sub, ConstructorType) and isinstance(sup, ConstructorType):
            return all(
                key in sup.constructors
                and all(
                    self.is_subtype(a, b, depth + 1)
                    for a, b in zip(args, sup.constructors[key], strict=True)
                )
                for key, args in sub.constructors.items()
            )
        if isinstance(sub, ListType) and isinstance(sup, ListType):
            return self.is_subtype(sub.element, sup.element, depth + 1)
        return False
