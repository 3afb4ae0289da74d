"""The one place where world names and TR program atoms meet.

Outside a TR program a block is named by its capital letter (``A``); inside it is the atom
with the same lower-case letter (``a``), since a capital letter would be a variable in TeleoR.
Arms and tables (``left``, ``shared_table``, ...) have the same name on both sides. Facts and
actions cross as ``(name, arg, ...)`` tuples of strings on the world side.
"""

from __future__ import annotations

from collections.abc import Sequence

from cogbaxter.tr.terms import Term, atom, format_term, make_list


def name_to_atom(name: str) -> str:
    """The program atom for a world name: ``A`` -> ``a``, ``left`` -> ``left``."""
    if len(name) == 1 and name.isupper():
        return atom(name.lower())
    return atom(name)


def atom_to_name(value: str) -> str:
    """The world name for a program atom: ``a`` -> ``A``, ``left`` -> ``left``."""
    if len(value) == 1 and value.islower():
        return value.upper()
    return value


def fact_to_term(fact: Sequence[str]) -> Term:
    """A world fact ``("on", "A", "B")`` as the program term ``on(a, b)``."""
    name, *args = fact
    return (atom(name), *(name_to_atom(arg) for arg in args))


def term_to_action(term: Term) -> tuple[str, ...]:
    """A program action term ``pickup(left, a, left_table)`` as a world action tuple.

    Raises:
        ValueError: if an argument is not an atom.
    """
    if type(term) is not tuple:
        raise ValueError(f"not an action: {format_term(term)}")
    args = []
    for arg in term[1:]:
        if type(arg) is not str:
            raise ValueError(f"action {format_term(term)} has a non-atom argument")
        args.append(atom_to_name(arg))
    return (term[0], *args)


def blocks_term(blocks: Sequence[str]) -> Term:
    """A tower's world block names as a program list: ``["A", "B"]`` -> ``[a, b]``."""
    return make_list([name_to_atom(block) for block in blocks])
