"""Bad programs and bad input: located load errors, TaskErrors at run time, never a hang.

Each test holds a reproducer of a failure found by trying programs and calls a careless or
hostile user would write.
"""

from __future__ import annotations

import math
import sys

import pytest

from cogbaxter import tr
from cogbaxter.tr.parser import MAX_NESTING
from cogbaxter.tr.runtime import MAX_INT_BITS, TAIL_CALL_LIMIT

HEAD = "tel_percept p(int), q(int)\ntel_action go(int)\n"


def _agent(text: str, percepts: tuple[str, ...] = ("p(1)", "p(2)", "q(7)")) -> tr.Agent:
    agent = tr.Agent(tr.load(HEAD + text))
    agent.set_percepts(percepts)
    return agent


def _react(text: str, call: str = "t(1)") -> tr.Reaction:
    agent = _agent(text)
    agent.start_task(call)
    return agent.react(now=0.0)


def _load_error(text: str) -> tr.ProgramError:
    with pytest.raises(tr.ProgramError) as caught:
        tr.load(text)
    return caught.value


def _where(error: tr.ProgramError) -> tuple[int, int]:
    return error.position.line, error.position.column


GUARDED = "tel t(int)\nt(X) {{\n    {guard} ~> go(X)\n    true ~> ()\n}}\n"


# -- recursion ------------------------------------------------------------------------------


def test_a_relation_calling_itself_for_ever_ends_the_task_naming_it() -> None:
    reaction = _react("rel r(int)\nr(X) <= r(X)\n" + GUARDED.format(guard="r(X)"))
    (error,) = reaction.errors
    assert error.task == "task1"
    assert "recursion too deep" in error.message
    assert "r/1" in error.message
    assert str(TAIL_CALL_LIMIT) in error.message
    assert reaction.actions == {}


def test_a_query_of_an_endless_relation_raises_instead_of_looping() -> None:
    agent = _agent("rel r(int)\nr(X) <= r(X)\n")
    with pytest.raises(tr.EvalError, match="r/1"):
        agent.query("r(1)")


def test_a_long_tail_recursive_loop_below_the_bound_still_runs() -> None:
    agent = _agent("rel count(int, ?int)\ncount(0, 0)\ncount(N, R) <= N > 0 & count(N - 1, R)\n")
    assert agent.query("count(200000, R)") == [{"R": 0}]


def test_mutual_recursion_still_ends_with_recursion_too_deep() -> None:
    reaction = _react(
        "rel r(int)\nr(X) <= s(X)\nrel s(int)\ns(X) <= r(X)\n" + GUARDED.format(guard="r(X)")
    )
    (error,) = reaction.errors
    assert error.message == "recursion too deep"


def test_the_recursion_limit_is_restored_after_react_and_query() -> None:
    before = sys.getrecursionlimit()
    agent = _agent("rel r(int)\nr(X) <= p(X)\n" + GUARDED.format(guard="r(X)"))
    agent.start_task("t(1)")
    agent.react(now=0.0)
    agent.query("r(1)")
    assert sys.getrecursionlimit() == before


# -- load-time errors instead of escaping exceptions ----------------------------------------


def test_a_misspelt_type_in_a_program_with_resources_is_a_located_error() -> None:
    text = (
        "def arm ::= left | right\ndef resource == arm\n"
        "tel_action go(arm)\ntel_atomic t(armm)\nt(A) {\n    true ~> go(A)\n}\n"
    )
    error = _load_error(text)
    assert error.message == "unknown type armm"
    assert _where(error) == (4, 14)


@pytest.mark.parametrize(
    "text", ["def t == t\n", "def t == u || int\ndef u == t\nrel r(t)\nr(1)\n"]
)
def test_a_type_defined_in_terms_of_itself_is_a_located_error(text: str) -> None:
    error = _load_error(text)
    assert error.message == "type t is defined in terms of itself"
    assert _where(error) == (1, 1)


@pytest.mark.parametrize(
    ("opening", "closing"),
    [("(", ")"), ("[", "]"), ("f(", ")"), ("-", ""), ("not ", "")],
)
def test_nesting_too_deep_is_a_located_error(opening: str, closing: str) -> None:
    depth = 300
    body = opening * depth + "p(X)" + closing * depth
    if opening != "not ":
        body = "X = " + opening * depth + "1" + closing * depth
    text = HEAD + f"rel r(int)\nr(X) <= {body}\n"
    error = _load_error(text)
    assert error.message == f"nested more than {MAX_NESTING} levels deep"
    line, column = _where(error)
    assert line == 4
    assert 10 < column < len(text.splitlines()[3])


def test_a_long_chain_of_operators_is_a_located_error_not_a_recursion_error() -> None:
    error = _load_error(HEAD + "rel r(?int)\nr(X) <= X = " + " + ".join(["1"] * 5000) + "\n")
    assert "levels deep" in error.message
    assert error.position.line == 4


def test_deep_nesting_is_refused_quickly_even_under_a_high_recursion_limit() -> None:
    before = sys.getrecursionlimit()
    sys.setrecursionlimit(50_000)
    try:
        error = _load_error(HEAD + "rel r(?int)\nr(X) <= X = " + "-" * 20_000 + "1\n")
    finally:
        sys.setrecursionlimit(before)
    assert "levels deep" in error.message


@pytest.mark.parametrize("literal", ["9" * 5000, "0x" + "f" * 5000])
def test_an_integer_literal_too_long_to_handle_is_a_located_error(literal: str) -> None:
    error = _load_error(HEAD + f"rel r(?int)\nr(X) <= X = {literal}\n")
    assert "more than 3000 digits" in error.message
    assert _where(error) == (4, 13)


# -- deep but legal programs compile ---------------------------------------------------------


def test_a_rule_body_of_300_conjuncts_loads_and_answers() -> None:
    body = " & ".join(f"q(X{i})" for i in range(300))
    agent = _agent(f"rel r(?int, ?int)\nr(X, Y) <= {body} & X = X0 & Y = X299\n")
    assert agent.query("r(X, Y)") == [{"X": 7, "Y": 7}]


def test_a_guard_of_200_conjuncts_fires() -> None:
    guard = " & ".join(f"q(Y{i})" for i in range(199)) + " & Y198 > X"
    reaction = _react(GUARDED.format(guard=guard))
    assert reaction.actions == {"task1": (("go", 1),)}


@pytest.mark.parametrize(("depth", "answers"), [(44, [{"X": 2}, {"X": 1}]), (45, [])])
def test_nested_nots_up_to_the_bound_compile_and_alternate(
    depth: int, answers: list[dict[str, int]]
) -> None:
    agent = _agent(f"rel r(?int)\nr(X) <= p(X) & {'not ' * depth}p(X)\n")
    assert agent.query("r(X)") == answers


def test_a_deep_head_pattern_matches() -> None:
    depth = MAX_NESTING - 4
    pattern = "f(" * depth + "z" + ")" * depth
    agent = _agent(f"def t ::= f(t) | z\nrel r(t, ?int)\nr({pattern}, X) <= p(X)\nr(z, 3)\n")
    assert agent.query(f"r({pattern}, X)") == [{"X": 2}, {"X": 1}]
    assert agent.query("r(z, X)") == [{"X": 3}]


def test_a_long_list_with_variables_is_built() -> None:
    agent = _agent("rel r(?list(int))\nr(L) <= q(X) & L = [" + ", ".join(["X"] * 1000) + "]\n")
    (answer,) = agent.query("r(L)")
    assert tr.list_items(answer["L"]) == [7] * 1000


# -- run-time errors are TaskErrors -----------------------------------------------------------


def test_a_relation_declared_without_rules_has_no_solutions() -> None:
    reaction = _react("rel r(int)\n" + GUARDED.format(guard="r(X)"))
    assert reaction.errors == ()
    assert reaction.actions == {"task1": ()}


def test_a_function_declared_without_rules_is_a_located_error() -> None:
    error = _load_error(HEAD + "fun f(int) -> int\n" + GUARDED.format(guard="f(X) > 0"))
    assert error.message == "function f/1 is declared but has no rules"
    assert _where(error) == (3, 5)


@pytest.mark.parametrize(
    ("guard", "message"),
    [
        ("10 ** 100000 > X", f"more than {MAX_INT_BITS} bits"),
        ("1 << 100000 > X", f"more than {MAX_INT_BITS} bits"),
        ("1 << -1 > X", "domain error"),
        ("(0 - 8) ** 0.5 > X", "domain error"),
    ],
)
def test_arithmetic_out_of_range_is_a_task_error(guard: str, message: str) -> None:
    reaction = _react(GUARDED.format(guard=guard))
    (error,) = reaction.errors
    assert message in error.message


def test_function_names_that_differ_only_in_punctuation_keep_their_own_rules() -> None:
    agent = _agent("fun 'a-b'(int) -> int\n'a-b'(X) -> 1\nfun a_b(int) -> int\na_b(X) -> 2\n")
    assert agent.query("X = 'a-b'(0)") == [{"X": 1}]
    assert agent.query("X = a_b(0)") == [{"X": 2}]


# -- resources -------------------------------------------------------------------------------

ONE_ARM = """\
def block == 1..9

tel_percept on(block, block), on_table(block), holding(block)
tel_action pickup(block), put_on_table(block), put_on_block(block, block)

rel clear(block)
clear(B) <= not on(_, B) & not holding(B)

rel stack(list(block))
stack([B]) <= on_table(B)
stack([Top, Below,..Rest]) <= on(Top, Below) & stack([Below,..Rest])

rel tower(list(block))
tower([Top,..Rest]) <= clear(Top) & stack([Top,..Rest])

tel_start makeTower(list(block))
makeTower(Blocks) {
    tower(Blocks) ~> ()
    Blocks = [Top, Next,..Rest] & tower([Next,..Rest]) ~> move_onto(Top, Next)
    Blocks = [Only] ~> move_to_table(Only)
    Blocks = [_,..Rest] ~> makeTower(Rest)
}

tel_atomic move_to_table(block)
move_to_table(B) {
    on_table(B) ~> ()
    holding(_) ~> put_on_table(B)
    clear(B) ~> pickup(B)
    on(Above, B) ~> move_to_table(Above)
}

tel_atomic move_onto(block, block)
move_onto(B, Target) {
    on(B, Target) ~> ()
    holding(B) & clear(Target) ~> put_on_block(B, Target)
    holding(X) ~> put_on_table(X)
    clear(B) & clear(Target) ~> pickup(B)
    on(Above, B) ~> move_to_table(Above)
    on(Above, Target) ~> move_to_table(Above)
}
"""


def test_a_finished_task_does_not_block_others_without_a_resource_type() -> None:
    """Without a resource type every tel_atomic call needs the one implicit resource; a task
    that holds nothing (its tower is built) must not keep the others waiting."""
    agent = tr.Agent(tr.load(ONE_ARM, "one_arm.qlg"))
    agent.set_percepts(["on_table(2)", "on_table(5)", "on_table(9)"])
    agent.start_task("makeTower([2])", "built")
    assert agent.react(now=0.0).actions == {"built": ()}
    agent.start_task("makeTower([5, 9])", "second")
    reaction = agent.react(now=1.0)
    assert reaction.actions == {"built": (), "second": (("pickup", 5),)}
    assert agent.resources.running == (("second", ("all__",)),)


def test_two_atomic_calls_without_a_resource_type_still_take_turns() -> None:
    agent = tr.Agent(tr.load(ONE_ARM, "one_arm.qlg"))
    agent.set_percepts(["on_table(2)", "on_table(5)", "on_table(9)", "on_table(3)"])
    agent.start_task("makeTower([5, 9])", "first")
    agent.start_task("makeTower([2, 3])", "second")
    reaction = agent.react(now=0.0)
    assert reaction.actions == {"first": (("pickup", 5),), "second": ()}


# -- the agent's arguments ---------------------------------------------------------------------


@pytest.mark.parametrize("method", ["start_task", "set_percepts"])
def test_text_that_does_not_parse_is_a_located_value_error(method: str) -> None:
    agent = _agent(GUARDED.format(guard="p(X)"))
    with pytest.raises(ValueError, match="syntax error") as caught:
        if method == "start_task":
            agent.start_task("t(")
        else:
            agent.set_percepts(["p("])
    assert isinstance(caught.value, tr.TermError)
    assert caught.value.position.column == 3


@pytest.mark.parametrize(
    "term", [("p", ("[|]", 1)), ("p", ("[|]", 1, "[]", "[]")), ("p", object()), ("p", None)]
)
def test_malformed_terms_from_python_are_value_errors(term: tuple[object, ...]) -> None:
    agent = _agent(GUARDED.format(guard="p(X)"))
    with pytest.raises(ValueError):
        agent.set_percepts([term])  # type: ignore[list-item]


def test_a_long_list_from_python_is_accepted() -> None:
    agent = tr.Agent(tr.load("tel_percept p(list(int))\n"))
    agent.set_percepts([("p", tr.make_list(range(20_000)))])
    assert len(tr.list_items(agent.query("p(L)")[0]["L"]) or []) == 20_000


@pytest.mark.parametrize("now", [math.nan, math.inf, -math.inf])
def test_react_refuses_a_time_that_is_not_finite(now: float) -> None:
    agent = _agent(GUARDED.format(guard="p(X)"))
    agent.react(now=5.0)
    with pytest.raises(ValueError, match="finite"):
        agent.react(now=now)
    with pytest.raises(ValueError, match="backwards"):
        agent.react(now=1.0)


def test_long_list_patterns_match_without_deep_code() -> None:
    ones = ", ".join(["1"] * 2000)
    agent = _agent(
        f"rel r(list(int), ?int)\nr([{ones}, X], X)\nr([H,..T], H) <= T = [{ones}]\n"
        f"rel s(?int)\ns(X) <= [{ones}] = [X]\n"
    )
    assert agent.query(f"r([{ones}, 5], X)") == [{"X": 5}]
    assert agent.query(f"r([4, {ones}], X)") == [{"X": 4}]
    assert agent.query("s(X)") == []


def test_a_structure_where_the_type_admits_none_is_a_located_error() -> None:
    text = (
        HEAD
        + "def block ::= a | b\ntel_percept on(block, block)\nrel r(block)\nr(B) <= on([B], _)\n"
    )
    error = _load_error(text)
    assert error.message == "a list is not of type block (argument 1 of on/2)"
    assert _where(error) == (6, 12)


def test_a_structure_passed_through_a_wider_type_matches_no_fact() -> None:
    """A list holding an unbound variable reaches a lookup of atoms through a variable of type
    term; it cannot be hashed, and must simply not match."""
    agent = _agent(
        "def block ::= a | b\ntel_percept on(block, block)\nrel r(?term)\nr([X])\n"
        "rel k(block)\nk(a)\nk(b)\n" + GUARDED.format(guard="r(L) & on(L, _)"),
        percepts=("on(a, b)", "p(1)"),
    )
    assert agent.query("r(L) & on(L, Y)") == []
    assert agent.query("r(L) & on(Y, L)") == []
    assert agent.query("r(L) & k(L)") == []
    agent.start_task("t(1)")
    reaction = agent.react(now=0.0)
    assert reaction.errors == ()
    assert reaction.actions == {"task1": ()}


@pytest.mark.parametrize("quote", ['"', "'"])
def test_an_unknown_escape_is_a_program_error(quote: str) -> None:
    error = _load_error(f"rel r(?term)\nr(X) <= X = {quote}\\q{quote}\n")
    assert error.message == "unknown escape '\\q'"
    assert _where(error) == (2, 15)


def test_a_text_full_of_errors_reports_the_first_hundred() -> None:
    text = "\x01\n" * 5000 + "r(X) <= \n" * 5000
    error = _load_error(text)
    assert len(error.errors) == 100
    assert _where(error) == (1, 1)


def test_a_cyclic_term_in_a_query_is_an_eval_error() -> None:
    agent = _agent("def t ::= f(term)\n")
    with pytest.raises(tr.EvalError, match="recursion too deep"):
        agent.query("X = f(X)")


def test_the_empty_tuple_as_a_pattern_compiles() -> None:
    agent = _agent("rel r(?term)\nr(X) <= q(_) & () = X\nrel s(term)\ns(()) <= q(_)\n")
    assert agent.query("r(X)") == [{"X": ("$tuple",)}]
    assert agent.query("s(())") == [{}]
    assert agent.query("s(1)") == []
