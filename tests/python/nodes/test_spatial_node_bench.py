"""The Spatial node's benchmark runs (a smoke run; its figures are in docs/spatial-node.md)."""

from cogbaxter.cli import main


def test_spatial_benchmark_prints_every_figure_against_the_baseline(capsys) -> None:
    assert main(["bench", "spatial", "--quick"]) == 0
    out = capsys.readouterr().out
    for line in ("bare physics cycle", "sensing update", "put prediction", "restore_state"):
        assert line in out
    assert "x baseline" in out
