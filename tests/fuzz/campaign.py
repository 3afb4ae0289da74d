"""The long fuzz campaign behind ``scripts/fuzz``.

Runs every target of tests/fuzz (or those named with ``--target``: full names or an area
prefix such as ``kinematics``) for a share of ``--minutes``, from ``--seed``. The inputs that
first showed each behaviour go to ``out/fuzz/<target>/corpus``, the first input of each finding
to ``out/fuzz/<target>/findings`` with a report; each finding is then minimised by delta
debugging (``*.min.bin``) and printed. A summary line per target ends the run; the exit
status is 1 if anything was found.

``--sanitize`` first builds the C++ tests and the extension with AddressSanitizer and
UndefinedBehaviorSanitizer into build/sanitize (CMake option COGBAXTER_SANITIZE), runs those
tests, and then runs the targets against that extension with the sanitizer runtime preloaded,
so that a memory error aborts with a report that names the line.

``--replay FILE --target NAME`` runs one saved input again and prints its outcome.
"""

from __future__ import annotations

import argparse
import datetime
import importlib.util
import os
import shutil
import subprocess
import sys
from pathlib import Path
from typing import Any

import pybind11

_spec = importlib.util.spec_from_file_location(
    "tests.fuzz.runner", Path(__file__).with_name("runner.py")
)
assert _spec is not None and _spec.loader is not None
runner = importlib.util.module_from_spec(_spec)
sys.modules.setdefault("tests.fuzz.runner", runner)
_spec.loader.exec_module(runner)

ROOT = runner.ROOT
SANITIZE_BUILD = ROOT / "build" / "sanitize"


def _tool(name: str) -> str:
    local = Path(sys.executable).parent / name
    found = str(local) if local.exists() else shutil.which(name)
    if found is None:
        sys.exit(f"fuzz: {name} not found (run scripts/setup)")
    return found


def build_sanitized(jobs: int, gtests: bool) -> Any:
    """Configures and builds build/sanitize, runs its C++ tests (unless ``gtests`` is false:
    then only the extension is built), and returns how to use it."""
    cmake = _tool("cmake")
    if not (SANITIZE_BUILD / "CMakeCache.txt").exists():
        subprocess.run(
            [
                cmake,
                "-S",
                str(ROOT),
                "-B",
                str(SANITIZE_BUILD),
                "-G",
                "Ninja",
                f"-DCMAKE_MAKE_PROGRAM={_tool('ninja')}",
                "-DCOGBAXTER_SANITIZE=ON",
                "-DCOGBAXTER_BUILD_TESTS=ON",
                "-DCMAKE_BUILD_TYPE=RelWithDebInfo",
                f"-DPython_EXECUTABLE={sys.executable}",
                f"-Dpybind11_DIR={pybind11.get_cmake_dir()}",
            ],
            check=True,
        )
    only = [] if gtests else ["--target", "_core"]
    subprocess.run([cmake, "--build", str(SANITIZE_BUILD), "-j", str(jobs), *only], check=True)
    cores = sorted((SANITIZE_BUILD / "cpp").glob("_core*.so"))
    if not cores:
        sys.exit(f"fuzz: no _core extension in {SANITIZE_BUILD / 'cpp'}")
    preload = []
    for library in ("libasan.so", "libubsan.so"):
        path = subprocess.run(
            ["g++", f"-print-file-name={library}"], check=True, capture_output=True, text=True
        ).stdout.strip()
        if not os.path.isabs(path):
            sys.exit(f"fuzz: the compiler has no {library}")
        preload.append(Path(path))
    if gtests:
        print(f"fuzz: C++ tests of {SANITIZE_BUILD} under the sanitizers", flush=True)
        command = [_tool("ctest"), "--test-dir", str(SANITIZE_BUILD), "--output-on-failure"]
        if subprocess.run([*command, "-j", str(jobs)], check=False).returncode != 0:
            print("fuzz: C++ tests FAILED under the sanitizers (see above)", flush=True)
    return runner.Sanitizer(core=cores[-1], preload=tuple(preload))


def select(found: list[tuple[Path, Any]], names: list[str]) -> list[tuple[Path, Any]]:
    """The targets named (full name, or area prefix), all without names."""
    if not names:
        return found
    chosen = [
        (p, t) for p, t in found if any(t.name == n or t.name.startswith(f"{n}.") for n in names)
    ]
    if not chosen:
        sys.exit(f"fuzz: no target matches {names}; known: {[t.name for _, t in found]}")
    return chosen


def report_finding(finding: Any) -> None:
    print(
        f"  FINDING {finding.outcome.signature} on {runner.preview(finding.data, 120)}", flush=True
    )


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="scripts/fuzz", description=__doc__.splitlines()[0])
    parser.add_argument(
        "--minutes",
        type=float,
        default=20.0,
        help="total wall time, shared equally by the targets (default 20)",
    )
    parser.add_argument(
        "--target",
        action="append",
        default=[],
        help="a target name or area prefix (repeatable; default: all)",
    )
    parser.add_argument("--seed", type=int, default=1, help="seed of the input generators")
    parser.add_argument(
        "--sanitize",
        action="store_true",
        help="build and use the AddressSanitizer + UBSan extension",
    )
    parser.add_argument(
        "--out",
        type=Path,
        default=ROOT / "out" / "fuzz",
        help="where corpus and findings go (default out/fuzz)",
    )
    parser.add_argument(
        "--minimise-seconds",
        type=float,
        default=120.0,
        help="time to minimise each finding (default 120)",
    )
    parser.add_argument("--jobs", type=int, default=2, help="build jobs for --sanitize")
    parser.add_argument(
        "--no-gtests",
        action="store_true",
        help="with --sanitize, build only the extension (skip the C++ tests)",
    )
    parser.add_argument("--replay", type=Path, help="run one saved input of --target again")
    args = parser.parse_args(argv)

    found = select(runner.discover(), args.target)
    sanitizer = build_sanitized(args.jobs, not args.no_gtests) if args.sanitize else None
    if args.replay is not None:
        if len(found) != 1:
            sys.exit("fuzz: --replay needs exactly one --target")
        path, target = found[0]
        with runner.Worker(path, sanitizer) as worker:
            outcome = worker.run(target, args.replay.read_bytes())
        print(f"{target.name}: {outcome.signature}\n{outcome.detail}")
        return 1 if outcome.is_finding else 0

    share = args.minutes * 60.0 / len(found)
    build = "sanitized" if sanitizer else "plain"
    print(
        f"fuzz: {len(found)} targets, {share:.0f} s each, seed {args.seed}, {build} build",
        flush=True,
    )
    reports = []
    for path, targets in runner.by_module(found).items():
        with runner.Worker(path, sanitizer) as worker:
            for target in targets:
                print(f"fuzz: {target.name} ...", flush=True)
                out = args.out / target.name
                report = runner.fuzz(
                    worker,
                    target,
                    seed=args.seed,
                    seconds=share,
                    out=out,
                    on_finding=report_finding,
                )
                for finding in report.findings.values():
                    small = runner.minimise(
                        worker,
                        target,
                        finding.data,
                        finding.outcome.key,
                        seconds=args.minimise_seconds,
                    )
                    assert finding.path is not None
                    finding.path.with_suffix(".min.bin").write_bytes(small)
                    print(
                        f"  minimised {finding.outcome.key} to {len(small)} bytes "
                        f"({finding.path.with_suffix('.min.bin')}):\n    "
                        f"{runner.preview(small, 600)}",
                        flush=True,
                    )
                print("  " + report.summary(), flush=True)
                reports.append(report)
    lines = [
        f"{datetime.datetime.now(datetime.UTC):%Y-%m-%d %H:%M} UTC, seed {args.seed}, "
        f"{build} build, {args.minutes} min"
    ]
    lines += ["  " + r.summary() for r in reports]
    args.out.mkdir(parents=True, exist_ok=True)
    with open(args.out / "summary.txt", "a", encoding="utf-8") as summary:
        summary.write("\n".join(lines) + "\n")
    print("\n".join(lines))
    return 1 if any(r.findings for r in reports) else 0


if __name__ == "__main__":
    sys.exit(main())
