"""Runs every test of cogbaxter, the C++ gtest suite (ctest) and the Python suite (pytest),
and ends with one summary line over both: ``total: N passed, N failed, N skipped``.

Usage: .venv/bin/python scripts/run_tests.py [pytest arguments...]
Run scripts/setup first (the README's test command does both). Exits non-zero if any test
failed or either runner could not run its suite.
"""

from __future__ import annotations

import os
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


@dataclass
class Counts:
    passed: int = 0
    failed: int = 0
    skipped: int = 0

    def __add__(self, other: Counts) -> Counts:
        return Counts(
            self.passed + other.passed, self.failed + other.failed, self.skipped + other.skipped
        )

    def __str__(self) -> str:
        return f"{self.passed} passed, {self.failed} failed, {self.skipped} skipped"


def junit_counts(path: Path) -> Counts:
    """Counts the test cases of a JUnit XML report (ctest's and pytest's both write one)."""
    counts = Counts()
    for case in ET.parse(path).getroot().iter("testcase"):
        if case.find("failure") is not None or case.find("error") is not None:
            counts.failed += 1
        elif case.find("skipped") is not None or case.get("status") in {"notrun", "disabled"}:
            counts.skipped += 1
        else:
            counts.passed += 1
    return counts


def build_dir() -> Path:
    """The CMake build tree of the development install (scripts/setup makes it)."""
    trees = sorted(ROOT.glob("build/*/CTestTestfile.cmake"), key=lambda p: p.stat().st_mtime)
    if not trees:
        sys.exit("run_tests: no build tree with tests under build/; run scripts/setup first")
    return trees[-1].parent


def run_ctest(report: Path) -> tuple[int, Counts]:
    ctest = ROOT / ".venv" / "bin" / "ctest"
    command = [str(ctest if ctest.exists() else "ctest"), "--test-dir", str(build_dir())]
    command += ["--output-on-failure", "--output-junit", str(report)]
    command += ["-j", str(os.cpu_count() or 1)]
    print("run_tests: " + " ".join(command), flush=True)
    status = subprocess.call(command)
    return status, junit_counts(report) if report.exists() else Counts()


def run_pytest(report: Path, extra: list[str]) -> tuple[int, Counts]:
    command = [sys.executable, "-m", "pytest", f"--junitxml={report}", *extra]
    print("run_tests: " + " ".join(command), flush=True)
    status = subprocess.call(command, cwd=ROOT)
    return status, junit_counts(report) if report.exists() else Counts()


def main() -> int:
    with tempfile.TemporaryDirectory() as tmp:
        ctest_status, cpp = run_ctest(Path(tmp) / "ctest.xml")
        pytest_status, python = run_pytest(Path(tmp) / "pytest.xml", sys.argv[1:])
    print(f"\nrun_tests: C++ (ctest): {cpp}")
    print(f"run_tests: Python (pytest): {python}")
    total = cpp + python
    # A runner that failed without reporting a failed test (a crash, a collection error)
    # still fails the run.
    ok = ctest_status == 0 and pytest_status == 0 and total.failed == 0
    if not ok and total.failed == 0:
        total.failed = 1
        print("run_tests: a runner failed without a test report; counted as one failure")
    print(f"total: {total}")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
