"""The physics and stacking benchmarks run (smoke runs; their figures are in the README)."""

from cogbaxter.cli import main


def test_physics_benchmark_prints_every_setting_against_the_baseline(capsys):
    assert main(["bench", "physics", "--quick", "--seconds", "0.1"]) == 0
    out = capsys.readouterr().out
    for setting in ("baseline", "stacking", "default", "settled"):
        assert setting in out
    assert "x baseline" in out


def test_stacking_benchmark_reports_tallest_towers(capsys):
    assert main(["bench", "stacking", "--quick", "--seconds", "1"]) == 0
    out = capsys.readouterr().out
    assert out.count("tallest always standing") == 6
