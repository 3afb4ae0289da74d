"""Load-time checks: every error is reported with file:line:column, all of them at once."""

import textwrap

import pytest

from cogbaxter.errors import SourceError
from cogbaxter.tr import ProgramError, check_text, load

HEADER = """\
def arm ::= left | right
def table ::= left_table | right_table | shared_table
def block ::= a | b | c | d
tel_percept holding(arm, block), on(block, block), on_table(block, table)
tel_action pickup(arm, block, table), put_on_table(arm, table)
"""


def errors_of(body, skip_unsupported=False):
    text = HEADER + textwrap.dedent(body)
    errors, _, _, _ = check_text(text, "prog.qlg", skip_unsupported)
    return errors, text


def single_error(body):
    errors, text = errors_of(body)
    assert len(errors) == 1, [str(e) for e in errors]
    return errors[0], text


def at(error, text, fragment, occurrence=1):
    """Whether the error points at the given occurrence of fragment in text."""
    offset = -1
    for _ in range(occurrence):
        offset = text.index(fragment, offset + 1)
    line = text.count("\n", 0, offset) + 1
    column = offset - (text.rfind("\n", 0, offset) + 1) + 1
    return (error.position.line, error.position.column) == (line, column)


def test_a_correct_program_has_no_errors():
    errors, _ = errors_of("""\
        tel go(block)
        go(B) {
            holding(left, B) ~> put_on_table(left, left_table)
            on_table(B, T) ~> pickup(left, B, T)
        }
        """)
    assert errors == []


def test_syntax_errors_are_load_errors():
    error, _ = single_error("""\
        rel clear(block)
        clear(B) <= not on(_, B) &
        """)
    assert "syntax error: expected" in error.message
    assert error.position.source == "prog.qlg"


def test_undefined_relation():
    error, text = single_error("""\
        tel go()
        go() {
            covered(a) ~> ()
            true ~> ()
        }
        """)
    assert error.message == "undefined relation covered/1"
    assert at(error, text, "covered")


def test_undefined_function():
    error, text = single_error("""\
        tel go()
        go() {
            on_table(a, T) ~> put_on_table(left, other_table(T))
            true ~> ()
        }
        """)
    assert error.message == "undefined function or constructor other_table/1"
    assert at(error, text, "other_table")


def test_undefined_procedure_or_action():
    error, text = single_error("""\
        tel go()
        go() {
            true ~> fly(left)
        }
        """)
    assert error.message == "undefined action or procedure fly/1"
    assert at(error, text, "fly")


def test_arity_mismatch():
    errors, _ = errors_of("""\
        tel go()
        go() {
            on(a) ~> ()
            true ~> pickup(left, a)
        }
        """)
    messages = sorted(e.message for e in errors)
    assert messages == [
        "arity mismatch: on is used with 1 argument but declared with 2 arguments",
        "arity mismatch: pickup is used with 2 arguments but declared with 3 arguments",
    ]


def test_an_action_argument_the_guard_leaves_unbound():
    error, text = single_error("""\
        tel go()
        go() {
            on(a, _) ~> pickup(left, a, T)
        }
        """)
    assert error.message == (
        "variable T in action pickup of rule 1 is not bound by the "
        "guard or the procedure's arguments"
    )
    assert at(error, text, "T)")


def test_an_argument_that_must_be_bound_is_not():
    error, _ = single_error("""\
        rel clear(block)
        clear(B) <= not on(_, B)
        tel go()
        go() {
            clear(X) ~> pickup(left, X, left_table)
        }
        """)
    assert error.message == "argument 1 of clear must be bound (mode !), but X is not bound here"


def test_a_constant_outside_its_declared_type():
    errors, _ = errors_of("""\
        tel go()
        go() {
            on_table(e, left_table) ~> ()
            true ~> pickup(middle, a, left_table)
        }
        """)
    messages = sorted(e.message for e in errors)
    assert messages == [
        "constant e is not of type block (argument 1 of on_table/2)",
        "constant middle is not of type arm (argument 1 of pickup/3)",
    ]


def test_a_tel_atomic_procedure_that_uses_resources_not_named_in_its_call():
    error, text = single_error("""\
        def resource == arm || table
        tel_start go(arm, block)
        go(Arm, B) {
            holding(Arm, B) ~> ()
            true ~> move(Arm, B)
        }
        tel_atomic move(arm, block)
        move(Arm, B) {
            holding(Arm, B) ~> ()
            true ~> pickup(Arm, B, shared_table)
        }
        """)
    assert error.message == (
        "tel_atomic procedure move (rule 2) uses resource shared_table in pickup, which is "
        "not one of the resources named in its call (Arm)"
    )
    assert at(error, text, "shared_table)", 1)


def test_the_resource_check_follows_procedures_called_from_tel_atomic_ones():
    error, _ = single_error("""\
        def resource == arm || table
        tel_start go(arm, block)
        go(Arm, B) {
            holding(Arm, B) ~> ()
            true ~> move(Arm, B, left_table)
        }
        tel_atomic move(arm, block, table)
        move(Arm, B, T) {
            holding(Arm, B) ~> ()
            true ~> fetch(Arm, B, T)
        }
        tel fetch(arm, block, table)
        fetch(Arm, B, T) {
            true ~> put_on_table(right, T)
        }
        """)
    assert "procedure fetch (rule 1) uses resource right in put_on_table" in error.message


def test_the_first_rule_of_a_tel_atomic_procedure_is_its_goal():
    error, _ = single_error("""\
        def resource == arm
        tel_start go(arm)
        go(Arm) { true ~> move(Arm) }
        tel_atomic move(arm)
        move(Arm) {
            true ~> put_on_table(Arm, left_table)
        }
        """)
    assert "first rule of tel_atomic procedure move must be its goal" in error.message


def test_resources_without_tel_atomic_procedures():
    error, _ = single_error("""\
        def resource == arm
        tel go()
        go() { true ~> () }
        """)
    assert "no procedure is tel_atomic" in error.message


def test_declared_but_undefined_and_defined_but_undeclared():
    errors, _ = errors_of("""\
        tel go()
        rel near(block)
        near(a)
        far(b)
        fun f(block) -> block
        """)
    messages = sorted(e.message for e in errors)
    assert messages == [
        "function f/1 is declared but has no rules",
        "procedure go/0 is declared but has no definition",
        "relation far/1 has no rel declaration",
    ]


def test_rules_for_a_percept_are_an_error():
    error, _ = single_error("""\
        on(a, b)
        """)
    assert "is a percept" in error.message


def test_unsupported_constructs_are_reported_or_skipped():
    body = """\
        act go()
        go() ~> start_agent(sim, all)
        tel p()
        p() {
            true ~> () ++ hello() to sim
        }
        """
    errors, text = errors_of(body)
    assert len(errors) == 3
    assert all(e.message.startswith("unsupported:") for e in errors)
    assert at(errors[0], text, "act go()")
    skipped, text2 = errors_of(body, skip_unsupported=True)
    assert skipped == []
    _, warnings, _, _ = check_text(text2, "prog.qlg", skip_unsupported=True)
    assert [w.position.line for w in warnings] == [6, 7, 10]
    program = load(text2, "prog.qlg", skip_unsupported=True)
    assert len(program.warnings) == 3


def test_load_raises_one_error_listing_them_all():
    text = HEADER + "tel go()\ngo() {\n    nowhere(a) ~> fly()\n}\n"
    with pytest.raises(ProgramError) as raised:
        load(text, "prog.qlg")
    error = raised.value
    assert isinstance(error, SourceError)
    assert len(error.errors) == 2
    rendered = str(error)
    assert "prog.qlg:8:5: undefined relation nowhere/1" in rendered
    assert "prog.qlg:8:19: undefined action or procedure fly/0" in rendered
    assert rendered.endswith("2 errors")
