"""Positioned source errors render file:line:column and a caret under the column."""

from cogbaxter.errors import SourceError


def test_source_error_points_at_the_offending_column():
    text = "first line\nsecond ~> bad\nthird"
    error = SourceError.at("unexpected '~>'", "prog.tr", text, text.index("~>"))
    assert error.position.line == 2
    assert error.position.column == 8
    assert str(error).splitlines() == [
        "prog.tr:2:8: unexpected '~>'",
        "    second ~> bad",
        "           ^",
    ]


def test_offset_past_the_end_is_clamped_to_the_last_line():
    error = SourceError.at("unexpected end of input", "<string>", "a\nb", 99)
    assert (error.position.line, error.position.column) == (2, 2)
