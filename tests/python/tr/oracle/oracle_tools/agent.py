"""Drive the reference TeleoR agent over Pedro on loopback, playing the robot's part.

The reference interpreter runs as a child process reading its command prompt from a pipe; it
registers with a Pedro server (also a child process) that listens on 127.0.0.1 only. The agent
sends ``initialise_`` to the robot until it gets a first percept message, then
``actions(Task, Actions)`` with each task's complete action list whenever that task's call stack
changes. With logging directed at the robot's address it also reports each percept message it
processed, each evaluation cycle and each task's fired rules, which lets the driver know when a
reaction is complete.
"""

from __future__ import annotations

import contextlib
import queue
import re
import shutil
import socket
import subprocess
import tempfile
import threading
import time
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path

from .pedro import Message, PedroClient
from .terms import Atom, Compound, PList, String, parse_term, to_pedro, to_teleor

__all__ = ["AgentError", "Reaction", "ReferenceAgent", "ReferencePaths"]

ROBOT = "sim"
AGENT = "agent"


class AgentError(RuntimeError):
    """The reference agent misbehaved (refused a command, stopped answering, died)."""


@dataclass(frozen=True)
class ReferencePaths:
    """Where the reference programs are.

    Attributes:
        teleor: the ``teleor`` launcher script of QuLog/TeleoR.
        pedro: the ``pedro`` server executable.
    """

    teleor: Path
    pedro: Path


@dataclass
class Reaction:
    """What the agent did between two points in time.

    Attributes:
        cycles: evaluation cycles started, as ``"bs"`` (belief store changed) or ``"timeout"``.
        first_cycle_at: ``time.perf_counter()`` when the first cycle began (None if none did).
        action_messages: the ``actions`` messages received, as (task, actions) in arrival order.
        chains: for each task whose call stack changed, the reference's fired-rule lines.
        resources: the last resource report (running and waiting tasks with their resources).
        evaluations: task evaluations reported (changed or unchanged call stacks). The agent
            does not announce a belief-store cycle while a timer is pending, so these are the
            evidence that it has re-evaluated.
    """

    cycles: list[str] = field(default_factory=list)
    first_cycle_at: float | None = None
    action_messages: list[tuple[str, list[str]]] = field(default_factory=list)
    chains: dict[str, list[str]] = field(default_factory=dict)
    resources: dict[str, dict[str, list[str]]] | None = None
    evaluations: int = 0


_CHAIN_HEAD = re.compile(r"^(\w+): New call stack evaluation:\n")
_NEXT_TS = re.compile(r" next TS action at [-+0-9.e]+")
_RESOURCE_LINE = re.compile(r"^(\w+)\s*-\s*(.*)$")


def _parse_resources(text: str) -> dict[str, dict[str, list[str]]]:
    running: dict[str, list[str]] = {}
    waiting: dict[str, list[str]] = {}
    target = running
    for line in text.splitlines():
        if line.startswith("Tasks waiting on resources"):
            target = waiting
            continue
        m = _RESOURCE_LINE.match(line.strip())
        if m:
            res = parse_term(m.group(2))
            items = res.items if isinstance(res, PList) else (res,)
            target[m.group(1)] = [to_teleor(r) for r in items]
    return {"running": running, "waiting": waiting}


def _note_log(text: str, received: float, reaction: Reaction) -> str:
    """Fold one log line of the agent into ``reaction``; return its kind."""
    if text.startswith("Received new percept message"):
        return "percepts"
    if text.startswith("Task evaluator ::: Evaluator wakes up"):
        kind = "timeout" if "timeout" in text else "bs"
        reaction.cycles.append(kind)
        if reaction.first_cycle_at is None:
            reaction.first_cycle_at = received
        return "cycle"
    m = _CHAIN_HEAD.match(text)
    if m:
        body_text = text[m.end() :].split("\nRobotic actions for", 1)[0]
        # The reference prints when the next element of a timed sequence is due in its
        # own wall-clock time; that varies between runs, so it is dropped.
        body_text = _NEXT_TS.sub("", body_text)
        lines = [ln.strip() for ln in body_text.splitlines() if ln.strip()]
        reaction.chains[m.group(1)] = [ln for ln in lines if not ln.startswith("***")]
        reaction.evaluations += 1
        return "chain"
    if text.startswith("Task evaluator ::: No change to call stack"):
        reaction.evaluations += 1
        return "unchanged"
    if text.lstrip().startswith("Tasks using resources"):
        reaction.resources = _parse_resources(text)
        return "resources"
    return "log"


class ReferenceAgent:
    """A running reference agent with one program consulted and the driver as its robot.

    Args:
        paths: where the reference binaries are.
        program: the TeleoR program file to consult.
        port: the Pedro port to use on 127.0.0.1; 0 picks a free one (the server does not
            reuse a port whose old connections linger in TIME_WAIT).
        convention: the percept convention, ``"all"`` (full sets) or ``"updates"``.
        log: ask the agent to report its evaluation to the driver (needed to know when a
            reaction is complete; turn it off to time reactions).
        startup_timeout: seconds allowed for each interpreter command.

    Raises:
        AgentError: a process did not start or the program did not load.
    """

    def __init__(
        self,
        paths: ReferencePaths,
        program: Path,
        *,
        port: int = 0,
        convention: str = "all",
        log: bool = True,
        startup_timeout: float = 60.0,
    ) -> None:
        if convention not in ("all", "updates"):
            raise ValueError(f"convention must be 'all' or 'updates', not {convention!r}")
        self.convention = convention
        self.logging = log
        self._timeout = startup_timeout
        self._workdir = Path(tempfile.mkdtemp(prefix="teleor-oracle-"))
        self._output: queue.Queue[str] = queue.Queue()
        self._transcript: list[str] = []
        self._pedro: subprocess.Popen[bytes] | None = None
        self._teleor: subprocess.Popen[str] | None = None
        self._client: PedroClient | None = None
        self._percepts_addr = ""
        self._last_percepts: list[str] | None = None
        self.actions_by_task: dict[str, list[str]] = {}
        self.last_message_time = 0.0
        try:
            self._start(paths, program, port)
        except BaseException:
            self.close()
            raise

    # -- processes ------------------------------------------------------------------------

    def _start(self, paths: ReferencePaths, program: Path, port: int) -> None:
        if port == 0:
            with socket.socket() as probe:
                probe.bind(("127.0.0.1", 0))
                port = probe.getsockname()[1]
        self._pedro = subprocess.Popen(
            [str(paths.pedro), "-P", str(port), "-S", "65536", "-L", "stdout"],
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
        )
        deadline = time.monotonic() + 10
        while True:
            try:
                self._client = PedroClient("127.0.0.1", port, ROBOT)
                break
            except OSError:
                if time.monotonic() > deadline or self._pedro.poll() is not None:
                    raise AgentError(f"the Pedro server did not start on port {port}") from None
                time.sleep(0.05)
        shutil.copy(program, self._workdir / program.name)
        self._teleor = subprocess.Popen(
            ["sh", str(paths.teleor), "-A", AGENT, "-N", "127.0.0.1", "-P", str(port)],
            stdin=subprocess.PIPE,
            stdout=subprocess.PIPE,
            stderr=subprocess.STDOUT,
            text=True,
            cwd=self._workdir,
        )
        threading.Thread(target=self._read_output, daemon=True).start()
        self._command(f"consult {program.stem}.", expect="consulted")
        if self.logging:
            self._command(f"logging({ROBOT}).", expect="success")

    def _read_output(self) -> None:
        assert self._teleor is not None and self._teleor.stdout is not None
        for line in self._teleor.stdout:
            self._output.put(line)

    def _command(self, text: str | None, expect: str) -> None:
        """Type one interpreter command (if any) and wait for a line containing ``expect``."""
        assert self._teleor is not None and self._teleor.stdin is not None
        if text is not None:
            self._teleor.stdin.write(text + "\n")
            self._teleor.stdin.flush()
        deadline = time.monotonic() + self._timeout
        seen: list[str] = []
        while True:
            try:
                line = self._output.get(timeout=max(0.0, deadline - time.monotonic()))
            except queue.Empty:
                raise AgentError(f"no {expect!r} after {text!r}:\n{''.join(seen)}") from None
            seen.append(line)
            self._transcript.append(line)
            low = line.lower()
            if "error" in low or line.strip() in ("fail", "no"):
                # The explanation follows on later lines: collect it until output pauses.
                with contextlib.suppress(queue.Empty):
                    while True:
                        seen.append(self._output.get(timeout=1.0))
                raise AgentError(f"the interpreter refused {text!r}:\n{''.join(seen)}")
            if expect in line:
                return

    def output(self) -> str:
        """Everything the interpreter printed so far (for error reports)."""
        while True:
            try:
                self._transcript.append(self._output.get_nowait())
            except queue.Empty:
                return "".join(self._transcript)

    def close(self) -> None:
        """Stop the interpreter, then the Pedro server, and remove the scratch folder."""
        if self._teleor is not None and self._teleor.poll() is None:
            with contextlib.suppress(OSError):
                assert self._teleor.stdin is not None
                self._teleor.stdin.close()
            try:
                self._teleor.wait(timeout=3)
            except subprocess.TimeoutExpired:
                self._teleor.kill()
                self._teleor.wait()
        if self._client is not None:
            self._client.close()
        if self._pedro is not None and self._pedro.poll() is None:
            self._pedro.terminate()
            self._pedro.wait()
        shutil.rmtree(self._workdir, ignore_errors=True)

    def __enter__(self) -> ReferenceAgent:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    # -- messages -------------------------------------------------------------------------

    def _note(self, message: Message, reaction: Reaction) -> str:
        """Fold one message into ``reaction``; return its kind."""
        body = message.body
        if isinstance(body, Compound) and body.functor == "actions" and len(body.args) == 2:
            task, acts = body.args
            if not isinstance(task, Atom) or not isinstance(acts, PList):
                raise AgentError(f"malformed action message {to_teleor(body)}")
            listed = [to_teleor(a) for a in acts.items]
            self.actions_by_task[task.name] = listed
            reaction.action_messages.append((task.name, listed))
            return "actions"
        if isinstance(body, Atom):
            return body.name  # initialise_ while the agent waits for its first percepts
        if not isinstance(body, String):
            raise AgentError(f"unexpected message {to_teleor(body)}")
        return _note_log(body.text, message.received, reaction)

    def receive(self, timeout: float, reaction: Reaction) -> str | None:
        """Receive one message within ``timeout`` seconds and fold it into ``reaction``.

        Returns:
            The message kind, or None if nothing arrived.

        Raises:
            AgentError: the interpreter died.
        """
        assert self._client is not None
        message = self._client.receive(timeout)
        if message is None:
            if self._teleor is not None and self._teleor.poll() is not None:
                raise AgentError(f"the interpreter exited:\n{self.output()}")
            return None
        self.last_message_time = message.received
        return self._note(message, reaction)

    def echo(self) -> float:
        """Send a message to the driver itself through Pedro; return the round trip (s).

        The transport floor for reaction times: two hops through the server, no agent.
        """
        assert self._client is not None
        sent = time.perf_counter()
        self._client.send(f"{ROBOT}@'{self._client.host}'", "echo_")
        while True:
            message = self._client.receive(5.0)
            if message is None:
                raise AgentError("Pedro did not return a message sent to the driver itself")
            if message.body == Atom("echo_"):
                return message.received - sent
            self._note(message, Reaction())

    def settle(self, reaction: Reaction, quiet: float, until: float | None = None) -> None:
        """Fold messages into ``reaction`` until none arrives for ``quiet`` seconds.

        Args:
            reaction: where to collect what arrives.
            quiet: the silence (seconds) taken to mean the agent has finished reacting.
            until: also keep listening at least until this ``time.perf_counter()`` value.
        """
        while True:
            wait = quiet
            if until is not None:
                wait = max(wait, until - time.perf_counter())
            if self.receive(wait, reaction) is None and (
                until is None or time.perf_counter() >= until
            ):
                return

    # -- the robot's side -----------------------------------------------------------------

    def _percept_message(self, percepts: Sequence[str]) -> str:
        terms = [parse_term(p) for p in percepts]
        if self.convention == "all":
            return "[" + ", ".join(to_pedro(t) for t in terms) + "]"
        old = set(self._last_percepts or [])
        new = set(percepts)
        wrapped = [f"f_({to_pedro(parse_term(p))})" for p in sorted(old - new)]
        wrapped += [
            f"r_({to_pedro(t)})" for p, t in zip(percepts, terms, strict=True) if p not in old
        ]
        return "[" + ", ".join(wrapped) + "]"

    def start(self, percepts: Sequence[str], tasks: Iterable[tuple[str, str]]) -> Reaction:
        """Start the agent with the initial percepts, then start the tasks in order.

        Args:
            percepts: the initial percept set (TeleoR terms).
            tasks: (task name, TeleoR call) pairs, started in one command in this order.

        Returns:
            What the agent did before the tasks were started (their first reaction follows).
        """
        assert self._client is not None and self._teleor is not None
        assert self._teleor.stdin is not None
        self._teleor.stdin.write(f"start_agent({ROBOT}, {self.convention}).\n")
        self._teleor.stdin.flush()
        reaction = Reaction()
        deadline = time.monotonic() + self._timeout
        while True:
            message = self._client.receive(max(0.0, deadline - time.monotonic()))
            if message is None:
                raise AgentError(f"the agent never asked for percepts:\n{self.output()}")
            if self._note(message, reaction) == "initialise_":
                self._percepts_addr = to_pedro(message.sender)
                break
        self.send_percepts(percepts)
        self._command(None, expect="Agent initialised")
        # Let the agent fall idle first: its Pedro connection batches small writes (Nagle),
        # so the first message after a pause is the only one whose arrival time is its send
        # time, and the tasks' first evaluation must carry a trustworthy time stamp.
        self.settle(reaction, quiet=0.3)
        calls = " ; ".join(f"start_named_task({call}, {name})" for name, call in tasks)
        self._command(calls + ".", expect="success")
        return reaction

    def send_percepts(self, percepts: Sequence[str]) -> float:
        """Send a percept set (``all``) or its changes (``updates``); return the send time."""
        assert self._client is not None
        message = self._percept_message(percepts)
        self._last_percepts = list(percepts)
        sent = time.perf_counter()
        self._client.send(self._percepts_addr, message)
        return sent
