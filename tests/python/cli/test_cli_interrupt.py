"""Ctrl-C and closed pipes: the command stops cleanly, says what it completed, exits 130 (or 0)."""

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

from cogbaxter.cli import main
from cogbaxter.examples.parking import scenario as parking_run
from cogbaxter.hierarchy import update
from cogbaxter.scenarios import symbolic_run

PROGRAMS = Path(__file__).resolve().parents[3] / "python/cogbaxter/data/programs"


def interrupt_after(cycles):
    """An update that raises KeyboardInterrupt in place of cycle ``cycles`` + 1."""
    count = [0]

    def interrupted_update(x, observer=None):
        if count[0] == cycles:
            raise KeyboardInterrupt
        count[0] += 1
        return update(x, observer)

    return interrupted_update


def test_an_interrupted_parking_run_reports_and_draws_the_steps_it_completed(
    monkeypatch, tmp_path, capsys
):
    monkeypatch.setattr(parking_run, "update", interrupt_after(25))
    png = tmp_path / "parking.png"
    assert main(["run", "parking", "--steps", "300", "--plot", str(png)]) == 130
    captured = capsys.readouterr()
    assert "parking: 25 steps, final true distance" in captured.out
    assert png.stat().st_size > 0
    assert "interrupted; 25 of 300 steps completed" in captured.err


def test_an_interrupted_tower_run_prints_its_summary_so_far(monkeypatch, capsys):
    monkeypatch.setattr(symbolic_run, "update", interrupt_after(40))
    assert main(["run", "towers-symbolic", "--quiet"]) == 130
    captured = capsys.readouterr()
    assert "summary" in captured.out and "NOT built" in captured.out
    assert "  40 TR cycles over 10.00 simulated s" in captured.out
    assert "interrupted" in captured.err and "Traceback" not in captured.err


def test_an_interrupted_tr_run_prints_the_timeline_so_far(monkeypatch, capsys):
    monkeypatch.setattr(symbolic_run, "update", interrupt_after(3))
    program = str(PROGRAMS / "nilsson_tower.qlg")
    argv = ["tr", "run", program, "--task", "makeTower([a, b, c])", "--layout", "left_table:AB/C"]
    assert main(argv) == 130
    out = capsys.readouterr().out
    assert "task1: makeTower([a, b, c])" in out and "goal not reached" in out
    assert out.rstrip().splitlines()[-1].startswith("3 cycles, 0.75 simulated s")


def test_ctrl_c_stops_a_real_process_cleanly():
    command = [sys.executable, "-m", "cogbaxter.cli", "run", "towers-symbolic"]
    command += ["--failure-rate", "0.999999", "--until", "86400"]
    env = {**os.environ, "PYTHONUNBUFFERED": "1"}  # the first line arrives as it is printed
    with subprocess.Popen(
        command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env
    ) as process:
        assert process.stdout is not None and process.stderr is not None
        assert process.stdout.readline().startswith("program two_arm_towers.qlg")
        time.sleep(1.0)  # well into the run, which would take hours
        process.send_signal(signal.SIGINT)
        out, err = process.communicate(timeout=60)
    assert process.returncode == 130, err
    assert "summary" in out and "TR cycles over" in out
    assert "interrupted" in err and "Traceback" not in err


def test_a_reader_that_closes_the_pipe_is_no_error():
    # `cogbaxter list | head -1`
    command = [sys.executable, "-m", "cogbaxter.cli", "list"]
    with subprocess.Popen(
        command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True
    ) as process:
        assert process.stdout is not None and process.stderr is not None
        process.stdout.close()
        errors = process.stderr.read()
        assert process.wait(timeout=60) == 0
    assert errors == ""
