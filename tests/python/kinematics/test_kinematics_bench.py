"""The IK benchmark's C++ executable runs the TRAC-IK protocol and checks every success
independently (KDL's FK, the tolerance, the limits); a short run must be clean."""

import json
import subprocess
from pathlib import Path

import pytest

from cogbaxter import kinematics

ROOT = Path(__file__).resolve().parents[3]


def ik_bench():
    found = sorted(ROOT.glob("build/*/bench/ik_bench"), key=lambda p: p.stat().st_mtime)
    if not found:
        pytest.skip("ik_bench is built with the tests (scripts/setup)")
    return found[-1]


def run(*arguments):
    command = [str(ik_bench()), "--urdf", str(kinematics.baxter_urdf_path()), *arguments]
    return subprocess.run(command, check=False, capture_output=True, text=True)


def test_protocol_run_reports_both_solvers():
    result = run("--tip", "right_gripper", "--samples", "40", "--seed", "9", "--timeout", "0.05")
    assert result.returncode == 0, result.stderr
    report = json.loads(result.stdout)
    assert report["chain"] == "base -> right_gripper"
    assert report["joints"] == 7
    assert report["ours"]["runs"] == report["kdl"]["runs"] == 40
    assert report["ours"]["successes"] == 40, result.stderr
    assert report["ours"]["rejected"] == report["kdl"]["rejected"] == 0
    assert 0 <= report["kdl"]["solve_rate"] <= 1
    assert report["fk_per_call"]["ours"] > 0 and report["fk_per_call"]["kdl"] > 0


def test_bad_invocations_are_refused():
    assert run("--samples", "0").returncode == 2
    assert "unknown option --frobnicate" in run("--frobnicate", "1").stderr
    missing = run("--tip", "left_nowhere")
    assert missing.returncode == 1
    assert "no link named 'left_nowhere'" in missing.stderr
