"""Bad command lines: one line on stderr naming the argument, exit status 2, no traceback."""

from pathlib import Path

import pytest

from cogbaxter.cli import main

PROGRAM = str(
    Path(__file__).resolve().parents[3] / "python/cogbaxter/data/programs/nilsson_tower.qlg"
)


def rejected(capsys, argv):
    with pytest.raises(SystemExit) as exited:
        main(argv)
    err = capsys.readouterr().err
    lines = [line for line in err.splitlines() if line.strip()]
    assert exited.value.code == 2, err
    assert "Traceback" not in err
    return lines[-1]


@pytest.mark.parametrize("value", ["nan", "inf", "1e309", "0", "-1", "abc", ""])
def test_world_seconds_must_be_finite_and_positive(capsys, tmp_path, value):
    line = rejected(capsys, ["run", "world", "--seconds", value, "--out", str(tmp_path)])
    assert "argument --seconds:" in line


@pytest.mark.parametrize(
    ("option", "value"),
    [
        ("--steps", "0"),
        ("--steps", "nan"),
        ("--start", "inf"),
        ("--start", "-0.5"),
        ("--camera-std", "1e-320"),
        ("--laser-std", "nan"),
        ("--seed", "-1"),
    ],
)
def test_parking_numbers(capsys, option, value):
    line = rejected(capsys, ["run", "parking", "--no-plot", option, value])
    assert f"argument {option}:" in line


@pytest.mark.parametrize(
    ("option", "value"),
    [
        ("--dt", "1e-320"),
        ("--dt", "inf"),
        ("--until", "nan"),
        ("--rate", "-1"),
        ("--failure-rate", "1"),
        ("--interfere-until", "inf"),
        ("--seed", "x"),
    ],
)
def test_towers_numbers(capsys, option, value):
    line = rejected(capsys, ["run", "towers-symbolic", "--quiet", option, value])
    assert f"argument {option}:" in line


@pytest.mark.parametrize("name", ["chart", "chart.jpgx", "chart."])
def test_a_plot_path_must_name_a_known_format(capsys, tmp_path, name):
    line = rejected(capsys, ["run", "parking", "--steps", "2", "--plot", str(tmp_path / name)])
    assert "argument --plot:" in line and ".png, .pdf, .svg" in line


def test_a_plot_path_that_is_a_folder_or_under_a_file_is_refused(capsys, tmp_path):
    line = rejected(capsys, ["run", "parking", "--plot", str(tmp_path)])
    assert "argument --plot:" in line and "is a folder" in line
    blocker = tmp_path / "file"
    blocker.write_text("")
    line = rejected(capsys, ["run", "parking", "--plot", str(blocker / "chart.png")])
    assert "argument --plot:" in line and "is not a folder" in line


def test_an_unwritable_out_folder_is_refused(capsys, tmp_path):
    # A file where the folder should be (permissions alone do not stop root).
    blocker = tmp_path / "file"
    blocker.write_text("")
    for out in (blocker, blocker / "frames"):
        line = rejected(capsys, ["run", "world", "--seconds", "0.1", "--out", str(out)])
        assert "argument --out:" in line and "is not a folder" in line


@pytest.mark.parametrize(
    ("layout", "problem"),
    [
        ("nowhere:AB", "unknown table 'nowhere'"),
        ("left_table", "write TABLE:PILES"),
        ("left_table:ab", "write capital block letters"),
        ("left_table:A//B", "pile ''"),
        ("left_table:A;right_table:A", "block A is placed twice"),
    ],
)
def test_a_bad_layout_is_refused(capsys, layout, problem):
    argv = ["tr", "run", PROGRAM, "--task", "makeTower([a, b])", "--layout", layout]
    line = rejected(capsys, argv)
    assert "argument --layout:" in line and problem in line


@pytest.mark.parametrize("task", ["makeTower(", "fly()", "makeTower([A])", ""])
def test_a_task_the_program_cannot_start_is_a_usage_error(capsys, task):
    assert main(["tr", "run", PROGRAM, "--task", task]) == 2
    err = capsys.readouterr().err
    assert err.startswith("cogbaxter tr run: argument --task:") and err.count("\n") == 1


def test_a_program_argument_must_be_a_readable_file(capsys, tmp_path):
    line = rejected(capsys, ["run", "towers-symbolic", "--program", str(tmp_path)])
    assert "argument --program:" in line and "is a folder" in line
    line = rejected(capsys, ["run", "towers-symbolic", "--program", str(tmp_path / "no.qlg")])
    assert "no such file" in line


@pytest.mark.parametrize(
    ("content", "message"),
    [(b"", "makeTower/3 is not a TR procedure"), (b"\xff\xfe", "not UTF-8 text at byte 0")],
)
def test_a_program_file_without_the_procedure_or_not_text_fails_with_status_1(
    capsys, tmp_path, content, message
):
    program = tmp_path / "p.qlg"
    program.write_bytes(content)
    assert main(["run", "towers-symbolic", "--quiet", "--program", str(program)]) == 1
    assert message in capsys.readouterr().err


def test_tr_check_of_a_folder_or_an_empty_file(capsys, tmp_path):
    assert main(["tr", "check", str(tmp_path)]) == 1
    assert "cannot read" in capsys.readouterr().err
    empty = tmp_path / "empty.qlg"
    empty.write_text("")
    assert main(["tr", "check", str(empty)]) == 0
    assert ": ok" in capsys.readouterr().out
