"""``cogbaxter bench``: an explicit registry of the benchmark scripts."""

import ast
from pathlib import Path

from cogbaxter.cli import bench, main

ROOT = Path(__file__).resolve().parents[3]


def is_script(path):
    tree = ast.parse(path.read_text(encoding="utf-8"))
    return any(
        isinstance(node, ast.If) and "__main__" in ast.unparse(node.test) for node in tree.body
    )


def test_the_registry_names_every_benchmark_script_of_the_checkout():
    scripts = {f"bench/{p.name}" for p in (ROOT / "bench").glob("*.py") if is_script(p)}
    assert {b.script for b in bench.BENCHMARKS.values()} == scripts
    for name, benchmark in bench.BENCHMARKS.items():
        assert Path(benchmark.script).stem == name and benchmark.description


def test_from_a_source_checkout_the_listing_has_no_warning(capsys):
    assert bench.source_root() == ROOT
    assert main(["bench"]) == 0
    out = capsys.readouterr().out
    assert out.startswith("benchmarks:\n") and "source checkout" not in out


def test_from_a_wheel_the_command_says_benchmarks_need_a_source_checkout(monkeypatch, capsys):
    monkeypatch.setattr(bench, "source_root", lambda: None)
    assert main(["bench"]) == 0
    assert "benchmarks need a source checkout" in capsys.readouterr().out
    assert main(["bench", "hierarchy"]) == 1
    err = capsys.readouterr().err
    assert "benchmarks need a source checkout" in err and "bench/hierarchy.py" in err


def test_a_benchmark_with_a_bad_option_exits_2(capsys):
    assert main(["bench", "hierarchy", "--no-such-option"]) == 2
    assert "unrecognized arguments: --no-such-option" in capsys.readouterr().err
