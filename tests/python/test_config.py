"""Scenario-file reading: every error, syntactic or semantic, names file:line:column."""

import pytest

from cogbaxter import config
from cogbaxter.errors import CogbaxterError, SourceError

TEXT = """\
name = "demo"
rate = 20

[camera]
mode = "640x400"
noise = -3.0

[[blocks]]
letter = "A"
at = [0.1, 0.2]

[[blocks]]
letter = "B"
on = "A"
colour = "red"

[[events]]
time = 5.0
to = { table = "shared", at = [0, 0] }
"""


def doc():
    return config.parse(TEXT, "demo.toml")


def test_a_syntax_error_has_file_line_and_column():
    with pytest.raises(SourceError) as raised:
        config.parse('a = 1\nb = "unterminated\n', "bad.toml")
    assert raised.value.position.source == "bad.toml"
    assert raised.value.position.line == 2
    assert str(raised.value).startswith("bad.toml:2:")


def test_a_range_error_points_at_the_key():
    camera = doc().root().section("camera")
    with pytest.raises(SourceError) as raised:
        camera.number("noise", minimum=0.0)
    error = raised.value
    assert (error.position.line, error.position.column) == (6, 1)
    assert "camera.noise: must be at least 0, got -3" in str(error)
    assert error.line_text == "noise = -3.0"


def test_keys_in_arrays_of_tables_are_located_per_entry():
    blocks = doc().root().sections("blocks")
    assert [b.string("letter") for b in blocks] == ["A", "B"]
    assert blocks[0].vector("at", 2) == (0.1, 0.2)
    with pytest.raises(SourceError, match=r"demo.toml:14:1: blocks\[1\].on: expected a number"):
        blocks[1].number("on")


def test_an_unknown_key_is_refused_with_a_suggestion():
    block = doc().root().sections("blocks")[1]
    block.string("letter")
    block.string("on")
    block.value("color", str, "a colour", default=None)
    with pytest.raises(SourceError, match=r"15:1: .*unknown key 'colour'.*did you mean 'color'"):
        block.finish()


def test_inline_table_keys_are_located():
    event = doc().root().sections("events")[0]
    to = event.section("to")
    with pytest.raises(SourceError) as raised:
        to.string("table", choices=["left_table", "right_table", "shared_table"])
    assert raised.value.position.line == 19
    assert raised.value.position.column == 8
    assert "did you mean 'shared_table'" in str(raised.value)


def test_missing_required_key_and_wrong_types():
    root = doc().root()
    with pytest.raises(SourceError, match=r"missing required key 'seed'"):
        root.integer("seed")
    with pytest.raises(SourceError, match=r"1:1: name: expected a number, got a string"):
        root.number("name")
    assert root.integer("rate", minimum=1) == 20
    assert root.number("duration", default=60.0) == 60.0


def test_two_alternatives_at_once_are_refused():
    block = doc().root().sections("blocks")[0]
    assert config.choose(block, ["on", "at"]) == "at"
    text = 'on = "A"\nat = [0, 0]\n'
    with pytest.raises(SourceError, match=r"give only one of on, at"):
        config.choose(config.parse(text).root(), ["on", "at"])


def test_an_unreadable_file_names_the_path(tmp_path):
    with pytest.raises(CogbaxterError, match=r"missing\.toml: cannot read"):
        config.load(tmp_path / "missing.toml")


def test_non_finite_numbers_are_refused_at_their_key():
    doc = config.parse("a = nan\nb = [1.0, -inf]\nc = 1.0\n", "n.toml")
    top = doc.root()
    with pytest.raises(SourceError, match=r"n.toml:1:1: a: expected a finite number, got nan"):
        top.number("a", minimum=0.0, maximum=1.0)
    with pytest.raises(SourceError, match=r"n.toml:2:1: b: expected 2 finite numbers"):
        top.vector("b", 2)
    assert top.number("c") == 1.0


def test_keys_of_inline_tables_are_found_past_strings_that_look_like_keys():
    text = 'a = { b = "x = {y = 1}", c = { d = 2 } }\ne = "f = 1, g = 2"\n'
    doc = config.parse(text, "i.toml")
    assert doc.position(("a", "b")).column == 7
    assert doc.position(("a", "c")).column == 26
    assert doc.position(("a", "c", "d")).column == 32
    assert doc.position(("e",)).line == 2
    # Text inside strings is never taken for a key.
    assert doc.position(("a", "y")) == doc.position(("a",))
    assert doc.position(("f",)).line == 1 and doc.position(("f",)).column == 1
