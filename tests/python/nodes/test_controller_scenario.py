"""``cogbaxter run pick-place``: its moves, and one run of it."""

import argparse

import pytest

from cogbaxter.cli import main
from cogbaxter.cli.pick_place import parse_move
from cogbaxter.nodes.pick_place import Move


def test_moves_parse_and_bad_ones_say_what_is_expected():
    assert parse_move("left:A:L") == Move("left", "A", "L")
    assert parse_move("right:C:0.40,-0.70") == Move("right", "C", (0.40, -0.70))
    with pytest.raises(argparse.ArgumentTypeError, match="expected ARM:BLOCK:TARGET"):
        parse_move("middle:A:L")
    with pytest.raises(argparse.ArgumentTypeError, match="expected X,Y for the spot"):
        parse_move("left:A:0.4,x")


def test_the_scenario_stacks_a_block_and_prints_what_happened(capsys):
    assert main(["run", "pick-place", "--move", "right:C:O"]) == 0
    out = capsys.readouterr().out
    assert "right sees: " in out
    assert "Pick(arm='right', block='C'" in out and "succeeded" in out
    assert "right_table: CO" in out  # the world's ground truth: C stands on O
