"""``cogbaxter tr check``, ``cogbaxter tr run`` and ``cogbaxter run towers-symbolic``."""

from cogbaxter.cli import main
from cogbaxter.data import program_path


def test_check_prints_ok_and_a_summary(capsys):
    assert main(["tr", "check", str(program_path("two_arm_towers"))]) == 0
    out = capsys.readouterr().out
    assert ": ok" in out
    assert "procedures (3): makeTower/3 (tel_start), move_to_table/4 (tel_atomic)" in out
    assert "percepts (3): holding/2, on/2, on_table/2" in out


def test_check_prints_every_error_with_its_position(tmp_path, capsys):
    bad = tmp_path / "bad.qlg"
    bad.write_text(
        "tel_percept on(block)\ntel go()\ngo() {\n    on(a, b) ~> fly()\n}\nact hello()\n"
    )
    assert main(["tr", "check", str(bad)]) == 1
    out = capsys.readouterr().out
    assert f"{bad}:1:16: unknown type block" in out
    assert f"{bad}:4:5: arity mismatch" in out
    assert f"{bad}:4:17: undefined action or procedure fly/0" in out
    assert f"{bad}:6:1: unsupported: 'act' declaration" in out
    assert out.rstrip().endswith("4 errors")
    assert main(["tr", "check", "--skip-unsupported", str(bad)]) == 1
    assert "skipped unsupported 'act' declaration" in capsys.readouterr().out


def test_check_reports_a_missing_file(capsys):
    assert main(["tr", "check", "/no/such/program.qlg"]) == 1
    assert "cannot read" in capsys.readouterr().err


def test_run_drives_the_symbolic_world(capsys):
    status = main(
        [
            "tr",
            "run",
            str(program_path("nilsson_tower")),
            "--world",
            "symbolic",
            "--task",
            "makeTower([a, b, c])",
            "--layout",
            "left_table:AB/C",
        ]
    )
    out = capsys.readouterr().out
    assert status == 0
    assert "task1: makeTower([a, b, c])" in out
    assert "makeTower([a, b, c]) rule 1 fired" in out
    assert out.rstrip().endswith("left_table: CBA")


def test_the_towers_scenario_builds_its_towers(capsys):
    assert main(["run", "towers-symbolic", "--seed", "3"]) == 0
    out = capsys.readouterr().out
    assert "t1: makeTower(right, [l, a, b], right_table)" in out
    assert "LAB on right_table  built at" in out
    assert "COT on left_table   built at" in out
    assert "0 arm clashes" in out


def test_the_scenario_rejects_bad_towers(capsys):
    assert main(["run", "towers-symbolic", "--tower", "middle:AB"]) == 2
    assert "the arm must be one of" in capsys.readouterr().err
