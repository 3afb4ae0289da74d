"""Every fuzz target of tests/fuzz, for a bounded, deterministic run: no finding.

Each target runs its seeds and then ``smoke_inputs`` generated inputs from a fixed seed, in a
child process (one per target module), so a crash, hang or memory blow-up is reported with
its input instead of ending the test run. The long campaign is ``scripts/fuzz``.
"""

import importlib.util
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


def _runner():
    spec = importlib.util.spec_from_file_location(
        "tests.fuzz.runner", ROOT / "tests/fuzz/runner.py"
    )
    module = importlib.util.module_from_spec(spec)
    sys.modules.setdefault("tests.fuzz.runner", module)
    spec.loader.exec_module(module)
    return module


runner = _runner()
TARGETS = runner.discover()


@pytest.fixture(scope="module")
def workers():
    pool = {}
    yield pool
    for worker in pool.values():
        worker.__exit__()


def test_every_area_with_targets_is_found():
    modules = {path.stem for path, _ in TARGETS}
    assert "kinematics" in modules
    assert len(TARGETS) >= 5
    assert all(t.name.startswith(f"{path.stem}.") for path, t in TARGETS)


@pytest.mark.parametrize(("path", "target"), TARGETS, ids=[t.name for _, t in TARGETS])
def test_target_survives_a_smoke_run(workers, path, target):
    worker = workers.setdefault(path, runner.Worker(path))
    report = runner.fuzz(worker, target, seed=0, count=len(target.seeds) + target.smoke_inputs)
    assert report.inputs == len(target.seeds) + target.smoke_inputs
    findings = [
        f"{f.outcome.signature} ({f.count}x) on {runner.preview(f.data, 200)}\n{f.outcome.detail}"
        for f in report.findings.values()
    ]
    assert findings == [], "\n\n".join(findings)
    # Not vacuous: the entry point was reached, and bad inputs met its documented errors.
    assert report.kinds["ok"] + report.kinds["expected"] == report.inputs


def test_runner_reports_crashes_hangs_and_undocumented_errors(tmp_path):
    # A module of its own with one target per kind of finding, run through the same worker.
    module = tmp_path / "selftest.py"
    module.write_text(
        "import ctypes, time\n"
        "from tests.fuzz.target import Target\n"
        "def run(data):\n"
        "    if data == b'crash': ctypes.string_at(0)\n"
        "    if data == b'hang': time.sleep(60)\n"
        "    if b'key' in data: {}['x']\n"
        "    if data == b'memory': bytearray(1 << 33)\n"
        "    if data.startswith(b'bad'): raise ValueError(data)\n"
        "TARGETS = [Target('selftest.all', lambda rng: b'ok', run, (ValueError,),\n"
        "                  seeds=(b'ok', b'bad', b'crash', b'ok', b'hang', b'key', b'memory',\n"
        "                         b'bad again', b'xxxxkeyxxxx'),\n"
        "                  time_limit=2.0, memory_limit=2 << 30)]\n"
    )
    ((path, target),) = runner.discover([module])
    with runner.Worker(path) as worker:
        report = runner.fuzz(worker, target, seed=0, count=len(target.seeds), out=tmp_path / "out")
        kinds = {f.outcome.kind: f for f in report.findings.values()}
        assert set(kinds) == {"crash", "hang", "exception", "memory"}
        assert kinds["crash"].outcome.what == "SIGSEGV"
        assert kinds["exception"].outcome.what == "builtins.KeyError"
        assert report.kinds == {
            "ok": 2,
            "expected": 2,
            "crash": 1,
            "hang": 1,
            "exception": 2,
            "memory": 1,
        }
        assert worker.starts == 3  # restarted after the crash and after the hang
        saved = sorted(p.name for p in (tmp_path / "out" / "findings").glob("*.bin"))
        assert len(saved) == 4 and all(p.endswith(".bin") for p in saved)
        # Delta debugging keeps what the failure needs.
        assert runner.minimise(worker, target, b"xxxxkeyxxxx", "exception:builtins.KeyError") == (
            b"key"
        )
