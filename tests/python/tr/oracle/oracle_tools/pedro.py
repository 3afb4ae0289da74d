"""A minimal Pedro client: connect, register a name, send and receive peer-to-peer messages.

Pedro's client protocol (its reference manual, "Connecting to Pedro"): a client connects to the
server's info port and reads ``<ip> <ack port> <data port>``; it connects an acknowledgement
socket and reads its client id; it connects a data socket, writes the id back and reads ``ok``.
Every request written on the data socket (a newline-terminated term) is answered by a number on
the acknowledgement socket (0 means refused). Notifications and peer-to-peer messages arrive on
the data socket as ``<rock> <term>`` lines; a peer-to-peer message is the term
``p2pmsg(ToAddress, FromAddress, Message)`` with addresses ``Name@Host`` or ``Thread:Name@Host``.
"""

from __future__ import annotations

import queue
import socket
import threading
import time
from dataclasses import dataclass

from .terms import Compound, Term, parse_term, to_pedro

__all__ = ["Message", "PedroClient", "PedroError"]


class PedroError(RuntimeError):
    """The Pedro server refused a request or closed the connection."""


@dataclass(frozen=True)
class Message:
    """A peer-to-peer message as delivered by the server.

    Attributes:
        sender: the sender's address term (``Thread:Name@Host`` or ``Name@Host``).
        body: the message term.
        received: ``time.perf_counter()`` when the line arrived (a reader thread stamps each
            line as soon as the socket delivers it, so the stamp does not depend on when the
            caller asks for the message).
    """

    sender: Term
    body: Term
    received: float


def _read_line(sock: socket.socket, timeout: float) -> str:
    sock.settimeout(timeout)
    data = b""
    while not data.endswith(b"\n"):
        chunk = sock.recv(1)
        if not chunk:
            raise PedroError("connection closed during the handshake")
        data += chunk
    return data.decode()


class PedroClient:
    """A blocking Pedro client for one registered name.

    Args:
        host: the server's address (use loopback).
        port: the server's info port.
        name: the name to register, used as this client's address ``name@host``.
        timeout: seconds to wait for any handshake or acknowledgement.

    Raises:
        PedroError: the handshake or the registration failed.
    """

    def __init__(self, host: str, port: int, name: str, timeout: float = 5.0) -> None:
        self._timeout = timeout
        with socket.create_connection((host, port), timeout=timeout) as info:
            server_ip, ack_port, data_port = _read_line(info, timeout).split()
        self._ack = socket.create_connection((server_ip, int(ack_port)), timeout=timeout)
        client_id = _read_line(self._ack, timeout)
        self._data = socket.create_connection((server_ip, int(data_port)), timeout=timeout)
        self._data.sendall(client_id.encode())
        status = _read_line(self._data, timeout)
        if status != "ok\n":
            self.close()
            raise PedroError(f"Pedro refused the connection: {status.strip()!r}")
        for sock in (self._ack, self._data):
            sock.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
        self._data.settimeout(None)
        self._lines: queue.Queue[tuple[float, bytes] | None] = queue.Queue()
        self._closed = False
        threading.Thread(target=self._read_lines, daemon=True).start()
        self.host = server_ip
        self.name = name
        self._request(f"register({name})")

    def _read_lines(self) -> None:
        buffer = b""
        try:
            while True:
                chunk = self._data.recv(65536)
                if not chunk:
                    break
                stamp = time.perf_counter()
                buffer += chunk
                *lines, buffer = buffer.split(b"\n")
                for line in lines:
                    self._lines.put((stamp, line))
        except OSError:
            pass
        self._lines.put(None)

    def close(self) -> None:
        """Close both sockets (the server then drops the registration)."""
        for sock in (getattr(self, "_ack", None), getattr(self, "_data", None)):
            if sock is not None:
                sock.close()

    def __enter__(self) -> PedroClient:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def _request(self, line: str) -> int:
        if "\n" in line:
            raise ValueError(f"a Pedro request is one line: {line!r}")
        self._data.sendall(line.encode() + b"\n")
        ack = int(_read_line(self._ack, self._timeout))
        if ack == 0:
            raise PedroError(f"Pedro refused {line!r}")
        return ack

    def send(self, to: str, body: Term | str) -> None:
        """Send a peer-to-peer message.

        Args:
            to: the recipient's address in Pedro syntax, e.g. ``"percepts:agent@'127.0.0.1'"``.
            body: the message, a term or its Pedro text.

        Raises:
            PedroError: the server refused the message (for example it does not parse).
        """
        text = body if isinstance(body, str) else to_pedro(body)
        self._request(f"p2pmsg({to}, {self.name}@'{self.host}', {text})")

    def receive(self, timeout: float) -> Message | None:
        """Wait up to ``timeout`` seconds for the next peer-to-peer message.

        Returns:
            The message, or None when none arrived in time.

        Raises:
            PedroError: the server closed the connection or sent something that is not a
                ``p2pmsg`` term.
        """
        if self._closed:
            raise PedroError("Pedro closed the connection")
        try:
            item = self._lines.get(timeout=max(0.0, timeout))
        except queue.Empty:
            return None
        if item is None:
            self._closed = True
            raise PedroError("Pedro closed the connection")
        received, line = item
        _rock, _, text = line.decode().partition(" ")
        term = parse_term(text)
        if not (isinstance(term, Compound) and term.functor == "p2pmsg" and len(term.args) == 3):
            raise PedroError(f"not a peer-to-peer message: {text!r}")
        return Message(sender=term.args[1], body=term.args[2], received=received)
