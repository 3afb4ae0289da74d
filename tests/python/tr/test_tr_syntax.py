"""Lexer and parser: tokens, layout, the grammar subset, and syntax errors with positions."""

import pytest

from cogbaxter.errors import SourceError
from cogbaxter.tr import tree as t
from cogbaxter.tr.lexer import Kind, tokenize
from cogbaxter.tr.parser import parse, parse_expr, parse_goal


def kinds(text):
    return [(tok.kind, tok.text) for tok in tokenize(text)[:-1]]


def test_tokens_carry_lines_columns_and_spacing():
    tokens = tokenize("foo(X, 'A b')\n  [1,..T] % note\n\"s\"")
    assert [(tok.text, tok.line, tok.column) for tok in tokens[:3]] == [
        ("foo", 1, 1),
        ("(", 1, 4),
        ("X", 1, 5),
    ]
    assert tokens[1].spaced is False
    quoted = tokens[4]
    assert (quoted.kind, quoted.text, quoted.quoted) == (Kind.ATOM, "A b", True)
    dots = [tok for tok in tokens if tok.text == ",.."]
    assert dots and dots[0].line == 2
    assert tokens[-2].kind is Kind.STRING and tokens[-2].line == 3
    assert tokens[-1].kind is Kind.END


def test_numbers_in_every_notation():
    values = [tok.value for tok in tokenize("12 0x1f 0b101 0o17 16'ff 0'A 2.5 1e3")[:-1]]
    assert values == [12, 31, 5, 15, 255, 65, 2.5, 1000.0]


def test_range_is_not_a_float():
    assert kinds("1..16") == [(Kind.INT, "1"), (Kind.PUNCT, ".."), (Kind.INT, "16")]


def test_longest_symbol_wins():
    assert [text for _, text in kinds("~+> ~> <>? <> =< \\= >>>")] == [
        "~+>",
        "~>",
        "<>?",
        "<>",
        "=<",
        "\\=",
        ">>>",
    ]


def test_an_unknown_character_is_reported_where_it_is():
    with pytest.raises(SourceError) as raised:
        tokenize("foo(a) ~> bar`", "p.qlg")
    assert (raised.value.position.line, raised.value.position.column) == (1, 14)


def test_an_unterminated_string_is_reported():
    with pytest.raises(SourceError, match="unterminated string"):
        tokenize('x = "abc')


def test_items_start_at_the_left_margin_and_continue_indented():
    tree, errors = parse("rel p(int)\np(X) <=\n    X > 1 &\n    X < 5\np(7)\n")
    assert not errors
    assert [type(item).__name__ for item in tree.items] == ["Declaration", "RelRule", "RelRule"]


def test_doc_strings_and_full_stops_are_accepted():
    tree, errors = parse('rel p(int)\n"p holds for small numbers"\np(1).\np(2)\n')
    assert not errors
    assert len(tree.items) == 3


def test_an_indented_first_item_is_an_error():
    _, errors = parse("  rel p(int)\n")
    assert errors and "left end of a line" in errors[0].message


def test_type_definitions():
    tree, errors = parse(
        "def block ::= (1 .. 16)\ndef arm ::= left | right\ndef r ::= res(arm, block)\n"
        "def loc == arm || block\ndef n ::= 1 | -2 | 3.5\n"
    )
    assert not errors
    bodies = [item.body for item in tree.items]
    assert isinstance(bodies[0], t.TRange) and (bodies[0].low, bodies[0].high) == (1, 16)
    assert [v.name for v in bodies[1].values] == ["left", "right"]
    assert isinstance(bodies[2], t.TConstructors)
    assert isinstance(bodies[3], t.TUnion) and tree.items[3].macro
    assert [v.value for v in bodies[4].values] == [1, -2, 3.5]


def test_declarations_with_modes_labels_and_results():
    tree, errors = parse(
        "rel tower(list(block), ?table)\nfun home(A : arm) -> table\n"
        "tel_percept on(block, block), holding(arm, block)\n"
    )
    assert not errors
    rel, fun, percepts = tree.items
    assert [arg.mode for arg in rel.signatures[0].args] == [None, "?"]
    assert fun.signatures[0].args[0].label == "A"
    assert fun.signatures[0].result.name == "table"
    assert [s.name for s in percepts.signatures] == ["on", "holding"]


def test_operator_precedence_and_associativity():
    expr = parse_expr("1 + 2 * 3 - 4")
    assert isinstance(expr, t.BinOp) and expr.op == "-"
    assert expr.left.op == "+" and expr.left.right.op == "*"
    concat = parse_expr("A <> B <> C")
    assert concat.op == "<>" and concat.right.op == "<>"
    assert parse_expr("-3").value == -3
    assert parse_expr("#L + 1").left.op == "#"


def test_lists_in_every_form():
    assert parse_expr("[H,..T]").tail.name == "T"
    assert parse_expr("[H|T]").tail.name == "T"
    assert parse_expr("[H,..]").tail.anonymous
    assert parse_expr("[a, b, ..Rest]").tail.name == "Rest"
    comprehension = parse_expr("[X :: exists Y (p(X, Y) & Y > 2)]")
    assert isinstance(comprehension, t.Comprehension)
    assert [v.name for v in comprehension.exists] == ["Y"]


def test_a_call_needs_its_bracket_right_after_the_name():
    assert isinstance(parse_expr("f(a)"), t.Compound)
    with pytest.raises(SourceError, match="expected the end of the text"):
        parse_expr("f (a)")


def test_conditions():
    goal = parse_goal("not on(_, B) & X in L & forall C (p(C) => q(C)) & type(X, block)")
    assert [type(g).__name__ for g in goal.goals] == ["Not", "Compare", "Forall", "TypeTest"]
    assert parse_goal("(X > 1)").op == ">"
    assert parse_goal("(X + 1) > 2").left.op == "+"


def test_list_splits_in_new_and_old_spelling():
    new = parse_goal("L =? _ <>? [B] <>? Rest")
    old = parse_goal("L =? _ <> [B] <> Rest")
    assert isinstance(new, t.ListSplit) and isinstance(old, t.ListSplit)
    assert len(new.parts) == len(old.parts) == 3
    with_condition = parse_goal("L =? X <> Y :: (#Y = 1) <> Z")
    assert with_condition.parts[1][1].op == "="


def test_tr_procedure_rules():
    text = """\
tel p(block)
p(B) {
    >>>
    near(B) or_while min_time 4 ~> avoid()
    <<<
    done(B) ~> ()
    g(B) commit_while h(B) min_time 2 ~> (a(B), b())
    k(B) ~> [turn(left):5, move(4):7, stop()]
    m(B) ~> q(B) ++ remember([seen(B)]) ; forget([old(B)])
    n(B) ~+> forget_remember([x(B)], [y(B)])
    true ~> a(B).
}
"""
    tree, errors = parse(text)
    assert not errors
    rules = tree.items[1].rules
    assert rules[0].while_kind == "or_while" and rules[0].while_cond is None
    assert rules[0].min_time.value == 4
    assert rules[1].actions == ()
    assert rules[2].while_kind == "commit_while" and len(rules[2].actions) == 2
    assert [step.duration is None for step in rules[3].timed] == [False, False, True]
    assert [u.kind for u in rules[4].updates] == ["remember", "forget"]
    assert rules[5].actions == () and rules[5].updates[0].kind == "forget_remember"


def test_syntax_errors_say_what_was_expected_and_where():
    text = "tel p()\np() {\n    g() a()\n}\nrel q(int)\nq(1 <= \n"
    _, errors = parse(text, "prog.qlg")
    assert len(errors) == 2
    first, second = errors
    assert first.message == "syntax error: expected '~>' after the guard, found atom 'a'"
    assert str(first).startswith("prog.qlg:3:9:")
    assert second.position.line == 6
    assert "expected ')'" in second.message
    assert str(second).endswith("^")


def test_a_bad_character_is_reported_and_the_rest_still_parsed():
    _, errors = parse("rel p(int)\np(1) ` \nrel q(int)\nq(X) <= X > 1 +\n")
    assert [error.position.line for error in errors] == [2, 4]
    assert "unexpected character" in errors[0].message


def test_a_missing_closing_brace_is_reported_before_the_next_item():
    _, errors = parse("tel p()\np() {\n    true ~> a()\nrel q(int)\nq(1)\n")
    assert len(errors) == 1
    assert "'}'" in errors[0].message


def test_unsupported_constructs_become_items_with_positions():
    tree, errors = parse("act go()\ngo() ~> foo()\nint count := 0\n?- init()\n")
    assert not errors
    kinds_found = [item.what for item in tree.items]
    assert any("act" in what for what in kinds_found)
    assert any("action rule" in what for what in kinds_found)
    assert any("global" in what for what in kinds_found)
    assert any("directive" in what for what in kinds_found)
    message_send = parse("tel p()\np() {\n    true ~> () ++ hello() to agent\n}\n")[0]
    assert message_send.unsupported and "to" in message_send.unsupported[0].what
