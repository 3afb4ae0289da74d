"""The TR language's example (docs/examples/tr.py) runs and prints what its comments say."""

from pathlib import Path

EXAMPLE = Path(__file__).resolve().parents[3] / "docs" / "examples" / "tr.py"


def test_the_tr_language_example_runs_and_prints_what_it_says(run_example):
    expected = [
        line.split("# ", 1)[1].strip()
        for line in EXAMPLE.read_text(encoding="utf-8").splitlines()
        if line.startswith("print(") and "# " in line
    ]
    printed = run_example("tr.py").output.splitlines()
    assert len(printed) == len(expected) == 2
    assert printed[0] == expected[0]
    prefix = expected[1].replace("...", "").split(")")[0]
    assert printed[1].startswith(prefix) and printed[1].endswith(expected[1].split(") ")[-1])
