"""The ``cogbaxter`` command line: help, scenario listing and errors for unknown names."""

import subprocess
import sys

import pytest

from cogbaxter.cli import main
from cogbaxter.cli.scenarios import SCENARIOS


def test_help_lists_every_scenario(capsys):
    with pytest.raises(SystemExit) as exited:
        main(["--help"])
    assert exited.value.code == 0
    out = capsys.readouterr().out
    for name in SCENARIOS:
        assert name in out


def test_unknown_scenario_fails_with_a_clear_message(capsys):
    assert main(["run", "no-such-scenario"]) == 2
    err = capsys.readouterr().err
    assert "unknown scenario 'no-such-scenario'" in err


def test_unknown_command_exits_non_zero():
    with pytest.raises(SystemExit) as exited:
        main(["frobnicate"])
    assert exited.value.code != 0


def test_console_script_is_installed():
    result = subprocess.run(
        [sys.executable, "-m", "cogbaxter.cli", "list"], capture_output=True, text=True, check=False
    )
    assert result.returncode == 0
    assert result.stdout.startswith("scenarios")


def test_bench_lists_the_benchmarks_and_rejects_unknown_ones(capsys):
    assert main(["bench"]) == 0
    assert "hierarchy" in capsys.readouterr().out
    assert main(["bench", "no-such-bench"]) == 2
    assert "unknown benchmark 'no-such-bench'" in capsys.readouterr().err


def test_bench_runs_a_benchmark_with_its_options(capsys):
    assert main(["bench", "hierarchy", "--quick", "--layers", "2", "--width", "2"]) == 0
    assert "framework overhead" in capsys.readouterr().out


def test_a_reader_that_stops_early_is_no_error(tmp_path):
    # `cogbaxter run parking --table | head -1`: the pipe closes while rows are still coming.
    command = [sys.executable, "-m", "cogbaxter.cli", "run", "parking", "--table"]
    command += ["--plot", str(tmp_path / "parking.png")]
    with subprocess.Popen(
        command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True
    ) as process:
        assert process.stdout is not None and process.stderr is not None
        assert process.stdout.readline()
        process.stdout.close()
        errors = process.stderr.read()
        assert process.wait(timeout=60) == 0
    assert "Traceback" not in errors
