"""Runs fuzz targets in a child process and reports what went wrong.

Both the smoke test (``tests/python/test_fuzz_smoke.py``) and the campaign (``scripts/fuzz``)
use this module. It finds every module of this folder that defines ``TARGETS`` (see
``target.py``), feeds a target's inputs one at a time to a worker process that has imported
the target's module, and classifies each outcome:

- ``ok`` / ``expected``: ``run`` returned, or raised one of the target's ``expected`` types;
- ``exception``: ``run`` raised anything else (an undocumented exception type, or a failed
  assertion of the target's own checks);
- ``memory``: ``MemoryError``, or the sanitizer's RSS limit: the input needed more than
  ``memory_limit`` (enforced with ``RLIMIT_AS``);
- ``crash``: the worker died from a signal (a segfault, an abort, a sanitizer report);
- ``exit``: the worker exited on its own;
- ``hang``: no answer within ``time_limit``; the worker is killed.

After a crash, a hang or an exit the worker is started again and the run goes on. Findings
(and the inputs that first showed each distinct outcome, the corpus) can be saved under an
output folder, and :func:`minimise` shrinks a finding's input by delta debugging.

Run as a script with ``--worker`` it is the worker process itself; that is an internal
interface between the two halves of this module.
"""

from __future__ import annotations

import contextlib
import dataclasses
import hashlib
import importlib.util
import os
import random
import re
import resource
import signal
import socket
import subprocess
import sys
import tempfile
import time
import traceback
import types
from collections import Counter
from collections.abc import Callable, Iterator, Mapping, Sequence
from importlib.machinery import ExtensionFileLoader, ModuleSpec
from multiprocessing.connection import Connection
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[2]
FUZZ_DIR = ROOT / "tests" / "fuzz"
# Modules of this folder that are part of the machinery, not areas with targets.
MACHINERY = frozenset({"target", "runner", "campaign"})
# A worker that takes longer than this to import its module is broken.
STARTUP_SECONDS = 300.0
FINDING_KINDS = ("exception", "memory", "crash", "exit", "hang")


@dataclasses.dataclass(frozen=True)
class Outcome:
    """What one input did.

    Attributes:
        kind: ``ok``, ``expected`` or one of :data:`FINDING_KINDS`.
        what: the exception type (``module.Name``), the signal name, ``hang``, ...
        detail: the message, traceback or the worker's last output, for the report.
        where: the innermost frame of a traceback (``file:line``), to tell findings apart.
        seconds: wall-clock time of the input.
    """

    kind: str
    what: str = ""
    detail: str = ""
    where: str = ""
    seconds: float = 0.0

    @property
    def is_finding(self) -> bool:
        """True unless the target passed on the input."""
        return self.kind in FINDING_KINDS

    @property
    def key(self) -> str:
        """Kind and type: what a minimised input must still show."""
        return f"{self.kind}:{self.what}"

    @property
    def signature(self) -> str:
        """Kind, type and place: one finding per signature."""
        return f"{self.key}@{self.where}" if self.where else self.key


@dataclasses.dataclass
class Finding:
    """The first input that showed an outcome signature, and how often it recurred."""

    target: str
    outcome: Outcome
    data: bytes
    count: int = 1
    path: Path | None = None


@dataclasses.dataclass
class Report:
    """The result of fuzzing one target."""

    target: str
    inputs: int = 0
    seconds: float = 0.0
    kinds: Counter[str] = dataclasses.field(default_factory=Counter)
    findings: dict[str, Finding] = dataclasses.field(default_factory=dict)
    corpus: int = 0

    @property
    def rate(self) -> float:
        """Inputs per second of wall-clock time."""
        return self.inputs / self.seconds if self.seconds > 0 else 0.0

    def summary(self) -> str:
        """One line: inputs, rate, outcomes by kind, findings."""
        kinds = ", ".join(f"{k} {n}" for k, n in sorted(self.kinds.items()))
        return (
            f"{self.target}: {self.inputs} inputs in {self.seconds:.1f} s "
            f"({self.rate:.1f}/s; {kinds}); {len(self.findings)} distinct findings"
        )


@dataclasses.dataclass(frozen=True)
class Sanitizer:
    """How workers run against the AddressSanitizer build of the extension.

    Attributes:
        core: the instrumented ``_core`` extension file, loaded instead of the installed one.
        preload: the sanitizer runtime(s) for ``LD_PRELOAD`` (the interpreter is not
            instrumented, so the runtime must come first).
    """

    core: Path
    preload: tuple[Path, ...]

    def environment(self, memory_limit: int) -> dict[str, str]:
        """Variables for a worker: the preload, and options that fit CPython (which frees
        nothing at exit) and turn every report into an abort the runner sees as a crash."""
        rss_mb = max(memory_limit >> 20, 256)
        return {
            "LD_PRELOAD": ":".join(str(p) for p in self.preload),
            "ASAN_OPTIONS": (
                "detect_leaks=0:abort_on_error=1:allocator_may_return_null=1:"
                f"hard_rss_limit_mb={rss_mb}:handle_segv=1:symbolize=1"
            ),
            "UBSAN_OPTIONS": "halt_on_error=1:abort_on_error=1:print_stacktrace=1",
        }


# ---------------------------------------------------------------------------------------------
# Discovery


def _install_packages() -> None:
    """Makes ``tests.fuzz`` importable as a package rooted at this folder, whatever else is on
    sys.path, so that target modules may import the contract as ``tests.fuzz.target``,
    ``.target`` or ``target``."""
    for name, path in (("tests", ROOT / "tests"), ("tests.fuzz", FUZZ_DIR)):
        module = sys.modules.get(name)
        if module is None or list(getattr(module, "__path__", [])) != [str(path)]:
            package = types.ModuleType(name)
            package.__path__ = [str(path)]
            sys.modules[name] = package
    for path in (FUZZ_DIR, ROOT):
        if str(path) not in sys.path:
            sys.path.insert(0, str(path))


def load_module(path: Path) -> types.ModuleType:
    """Imports the target module at ``path`` as ``tests.fuzz.<stem>``."""
    _install_packages()
    name = f"tests.fuzz.{path.stem}"
    if name in sys.modules and getattr(sys.modules[name], "__file__", None) == str(path):
        return sys.modules[name]
    spec = importlib.util.spec_from_file_location(name, path)
    if spec is None or spec.loader is None:
        raise ImportError(f"{path}: not a Python module")
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module
    spec.loader.exec_module(module)
    return module


def module_paths() -> list[Path]:
    """The target modules of this folder, in name order."""
    return sorted(p for p in FUZZ_DIR.glob("*.py") if p.stem not in MACHINERY | {"__init__"})


def discover(paths: Sequence[Path] | None = None) -> list[tuple[Path, Any]]:
    """Every target of every target module, as (module path, target), in module order.

    Raises:
        ImportError, or whatever a module raises on import: a broken module is not skipped.
        ValueError: for two targets with one name, or a module whose TARGETS is not a list.
    """
    found: list[tuple[Path, Any]] = []
    names: set[str] = set()
    for path in module_paths() if paths is None else paths:
        module = load_module(path)
        targets = getattr(module, "TARGETS", None)
        if targets is None:
            continue
        if not isinstance(targets, list | tuple):
            raise ValueError(f"{path}: TARGETS must be a list of Target")
        for target in targets:
            if target.name in names:
                raise ValueError(f"{path}: a second target named {target.name!r}")
            names.add(target.name)
            found.append((path, target))
    return found


# ---------------------------------------------------------------------------------------------
# The worker process


class Worker:
    """A child process that has imported one target module and runs inputs of its targets.

    It is started on first use and again after it died or was killed. Its output (stdout and
    stderr, where sanitizer reports go) is kept in a log file whose tail goes into crash
    findings.
    """

    def __init__(self, module: Path, sanitizer: Sanitizer | None = None) -> None:
        self.module = module
        self.sanitizer = sanitizer
        self._process: subprocess.Popen[bytes] | None = None
        self._conn: Connection | None = None
        self._log = tempfile.NamedTemporaryFile(prefix="fuzz-worker-", suffix=".log")  # noqa: SIM115
        self.starts = 0

    def _start(self, memory_limit: int) -> None:
        parent, child = socket.socketpair()
        env = dict(os.environ)
        # One thread per library: the machine is shared, and threads reserve address space.
        env.update({"OMP_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1", "PYTHONHASHSEED": "0"})
        if self.sanitizer is not None:
            env.update(self.sanitizer.environment(memory_limit))
        self._log.seek(0)
        self._log.truncate()
        command = [sys.executable, str(Path(__file__).resolve()), "--worker", str(child.fileno())]
        command += [str(self.module), str(self.sanitizer.core) if self.sanitizer else ""]
        self._process = subprocess.Popen(
            command,
            pass_fds=(child.fileno(),),
            stdin=subprocess.DEVNULL,
            stdout=self._log,
            stderr=subprocess.STDOUT,
            env=env,
            cwd=ROOT,
        )
        child.close()
        self._conn = Connection(parent.detach())
        self.starts += 1
        if not self._conn.poll(STARTUP_SECONDS):
            self.close()
            raise RuntimeError(f"{self.module.name}: the worker did not start\n{self.log_tail()}")
        try:
            ready = self._conn.recv()
        except EOFError:
            self.close()
            raise RuntimeError(
                f"{self.module.name}: the worker died while importing\n{self.log_tail()}"
            ) from None
        if ready != "ready":
            self.close()
            raise RuntimeError(f"{self.module.name}: the worker failed to import:\n{ready}")

    def log_tail(self, size: int = 6000) -> str:
        """The end of the worker's output."""
        self._log.flush()
        with open(self._log.name, "rb") as log:
            log.seek(0, os.SEEK_END)
            log.seek(max(0, log.tell() - size))
            return log.read().decode("utf-8", errors="replace")

    def run(self, target: Any, data: bytes) -> Outcome:
        """Runs one input of ``target`` (a target of this worker's module)."""
        if self._process is None or self._process.poll() is not None:
            self._start(target.memory_limit)
        assert self._conn is not None and self._process is not None
        start = time.monotonic()
        try:
            self._conn.send((target.name, data, target.memory_limit, self.sanitizer is not None))
        except OSError:  # it died between the check above and now
            return self._death(start)
        if not self._conn.poll(target.time_limit):
            self._kill()
            return Outcome(
                "hang",
                "hang",
                f"no answer after {target.time_limit} s",
                seconds=time.monotonic() - start,
            )
        try:
            kind, what, detail, where = self._conn.recv()
        except (EOFError, ConnectionError):
            return self._death(start)
        return Outcome(kind, what, detail, where, time.monotonic() - start)

    def _death(self, start: float) -> Outcome:
        assert self._process is not None
        try:
            code = self._process.wait(timeout=30)
        except subprocess.TimeoutExpired:
            self._kill()
            code = -signal.SIGKILL
        seconds = time.monotonic() - start
        log = self.log_tail()
        self._discard()
        if "hard rss limit exhausted" in log or "rss_limit_exceeded" in log:
            return Outcome("memory", "rss limit", log, seconds=seconds)
        if code < 0:
            name = signal.Signals(-code).name
            return Outcome("crash", name, log, _sanitizer_frame(log), seconds)
        return Outcome("exit", f"exit status {code}", log, seconds=seconds)

    def _kill(self) -> None:
        if self._process is not None and self._process.poll() is None:
            self._process.kill()
            self._process.wait()
        self._discard()

    def _discard(self) -> None:
        if self._conn is not None:
            self._conn.close()
        self._conn = None
        self._process = None

    def close(self) -> None:
        """Stops the worker (it is started again by the next run)."""
        if self._conn is not None and self._process is not None and self._process.poll() is None:
            with contextlib.suppress(OSError):
                self._conn.close()
            with contextlib.suppress(subprocess.TimeoutExpired):
                self._process.wait(timeout=10)
        self._kill()

    def __enter__(self) -> Worker:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
        self._log.close()


def _sanitizer_frame(log: str) -> str:
    """The first stack frame of a sanitizer report that lies in the project's sources."""
    for line in log.splitlines():
        match = re.search(r"#\d+ 0x[0-9a-f]+ in (\S+) (\S*cpp/\S+)", line)
        if match:
            return f"{match.group(1)} {Path(match.group(2)).name}"
    return ""


def _describe(error: BaseException) -> tuple[str, str, str]:
    kind = type(error)
    what = f"{kind.__module__}.{kind.__qualname__}"
    frames = traceback.extract_tb(error.__traceback__)
    where = f"{Path(frames[-1].filename).name}:{frames[-1].lineno}" if frames else ""
    detail = "".join(traceback.format_exception(error))[-6000:]
    return what, detail, where


def _install_core(core: Path) -> None:
    """Makes ``import cogbaxter._core`` load ``core`` (the sanitizer build) instead."""

    class Finder:
        @staticmethod
        def find_spec(name: str, path: object = None, target: object = None) -> ModuleSpec | None:
            if name != "cogbaxter._core":
                return None
            return importlib.util.spec_from_loader(name, ExtensionFileLoader(name, str(core)))

    sys.meta_path.insert(0, Finder)  # type: ignore[arg-type]


def worker_main(fd: int, module_path: Path, core: str) -> None:
    """The worker's loop: receive (target name, input), run it, send back the outcome."""
    conn = Connection(fd)
    try:
        if core:
            _install_core(Path(core))
        module = load_module(module_path)
        targets = {t.name: t for t in getattr(module, "TARGETS", [])}
    except BaseException:
        conn.send(traceback.format_exc())
        return
    conn.send("ready")
    _, hard = resource.getrlimit(resource.RLIMIT_AS)
    while True:
        try:
            name, data, memory_limit, sanitized = conn.recv()
        except EOFError:
            return
        target = targets[name]
        if not sanitized:  # the sanitizer reserves terabytes of address space for itself
            soft = memory_limit if hard == resource.RLIM_INFINITY else min(memory_limit, hard)
            resource.setrlimit(resource.RLIMIT_AS, (soft, hard))
        try:
            target.run(data)
            reply = ("ok", "", "", "")
        except MemoryError as error:
            reply = ("memory", *_describe(error))
        except target.expected as error:
            what, _, where = _describe(error)
            reply = ("expected", what, str(error)[:300], where)
        except BaseException as error:  # every other type is a finding, KeyboardInterrupt too
            reply = ("exception", *_describe(error))
        finally:
            if not sanitized:
                resource.setrlimit(resource.RLIMIT_AS, (hard, hard))
        conn.send(reply)


# ---------------------------------------------------------------------------------------------
# Runs, corpus and findings


def inputs(target: Any, seed: int) -> Iterator[bytes]:
    """The target's seeds, then generated inputs from ``random.Random(seed)``, for ever."""
    yield from target.seeds
    rng = random.Random(seed)
    while True:
        yield target.generate(rng)


def _digest(data: bytes) -> str:
    return hashlib.sha1(data).hexdigest()[:16]


def _behaviour(outcome: Outcome) -> str:
    """What the corpus keeps one input of: the outcome's type and message shape."""
    first = outcome.detail.splitlines()[0] if outcome.detail else ""
    return f"{outcome.key}:{re.sub(r'[0-9.e+-]+', '#', first)[:80]}"


def save_finding(folder: Path, finding: Finding) -> Path:
    """Writes a finding's input (``<kind>-<digest>.bin``) and its report (``.txt``)."""
    folder.mkdir(parents=True, exist_ok=True)
    stem = f"{finding.outcome.kind}-{_digest(finding.data)}"
    (folder / f"{stem}.bin").write_bytes(finding.data)
    report = [
        f"target: {finding.target}",
        f"outcome: {finding.outcome.signature}",
        f"seen: {finding.count} times",
        f"seconds: {finding.outcome.seconds:.3f}",
        f"input ({len(finding.data)} bytes): {preview(finding.data)}",
        "",
        finding.outcome.detail,
    ]
    (folder / f"{stem}.txt").write_text("\n".join(report), encoding="utf-8")
    finding.path = folder / f"{stem}.bin"
    return finding.path


def preview(data: bytes, limit: int = 300) -> str:
    """A printable prefix of an input."""
    text = repr(data[:limit])
    return text + (f" ... ({len(data) - limit} more bytes)" if len(data) > limit else "")


def fuzz(
    worker: Worker,
    target: Any,
    *,
    seed: int,
    count: int | None = None,
    seconds: float | None = None,
    out: Path | None = None,
    on_finding: Callable[[Finding], None] | None = None,
) -> Report:
    """Runs the target's seeds and then generated inputs, until ``count`` inputs have run or
    ``seconds`` have passed (whichever is given; both: the first reached).

    With ``out``, the inputs that first show each behaviour go to ``out/corpus`` and the first
    input of each finding to ``out/findings``.
    """
    if count is None and seconds is None:
        raise ValueError("fuzz: give count or seconds")
    report = Report(target.name)
    behaviours: set[str] = set()
    start = time.monotonic()
    for data in inputs(target, seed):
        if count is not None and report.inputs >= count:
            break
        if seconds is not None and time.monotonic() - start >= seconds:
            break
        outcome = worker.run(target, data)
        report.inputs += 1
        report.kinds[outcome.kind] += 1
        if out is not None and _behaviour(outcome) not in behaviours:
            behaviours.add(_behaviour(outcome))
            corpus = out / "corpus"
            corpus.mkdir(parents=True, exist_ok=True)
            (corpus / f"{_digest(data)}.bin").write_bytes(data)
            report.corpus += 1
        if not outcome.is_finding:
            continue
        known = report.findings.get(outcome.signature)
        if known is not None:
            known.count += 1
            continue
        finding = Finding(target.name, outcome, data)
        report.findings[outcome.signature] = finding
        if out is not None:
            save_finding(out / "findings", finding)
        if on_finding is not None:
            on_finding(finding)
    report.seconds = time.monotonic() - start
    return report


def minimise(worker: Worker, target: Any, data: bytes, key: str, *, seconds: float = 60.0) -> bytes:
    """Shrinks ``data`` while its outcome keeps ``key`` (kind and type), by delta debugging
    (Zeller's ddmin: remove chunks, halving them when none can go), within ``seconds``."""
    deadline = time.monotonic() + seconds

    def fails(candidate: bytes) -> bool:
        return worker.run(target, candidate).key == key

    chunks = 2
    while len(data) >= 2 and time.monotonic() < deadline:
        size = -(-len(data) // chunks)
        removed = False
        for start in range(0, len(data), size):
            if time.monotonic() >= deadline:
                break
            candidate = data[:start] + data[start + size :]
            if candidate and fails(candidate):
                data = candidate
                chunks = max(chunks - 1, 2)
                removed = True
                break
        if not removed:
            if size == 1:
                break
            chunks = min(chunks * 2, len(data))
    return data


def replay(worker: Worker, target: Any, data: bytes) -> Outcome:
    """Runs one saved input again in a fresh worker."""
    worker.close()
    return worker.run(target, data)


def by_module(found: Sequence[tuple[Path, Any]]) -> Mapping[Path, list[Any]]:
    """Targets grouped by the module that defines them (one worker per module)."""
    grouped: dict[Path, list[Any]] = {}
    for path, target in found:
        grouped.setdefault(path, []).append(target)
    return grouped


if __name__ == "__main__" and len(sys.argv) == 5 and sys.argv[1] == "--worker":
    worker_main(int(sys.argv[2]), Path(sys.argv[3]), sys.argv[4])
