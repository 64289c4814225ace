"""A scripted TCP peer on 127.0.0.1 for connection tests (runs in a thread)."""

from __future__ import annotations

import socket
import struct
import threading
from collections.abc import Callable
from pathlib import Path


def load_tsv(path: Path) -> list[tuple[str, bytes]]:
    """(index, payload) pairs of a ``<index>\t<payload>`` recording."""
    out = []
    for line in path.read_text(encoding="latin-1").splitlines():
        if line:
            idx, _, msg = line.partition("\t")
            out.append((idx, msg.encode("latin-1")))
    return out


def frame(payload: bytes) -> bytes:
    """Length-prefixed frame (written independently of agent.comm.parse)."""
    return struct.pack(">I", len(payload)) + payload


class Peer:
    """Wraps the accepted socket: read frames the client sent, send raw bytes back."""

    def __init__(self, sock: socket.socket) -> None:
        self.sock = sock
        self.buf = b""

    def read_frame(self) -> bytes:
        while True:
            if len(self.buf) >= 4:
                (n,) = struct.unpack(">I", self.buf[:4])
                if len(self.buf) >= 4 + n:
                    out, self.buf = self.buf[4 : 4 + n], self.buf[4 + n :]
                    return out
            data = self.sock.recv(65536)
            if not data:
                raise EOFError("client closed")
            self.buf += data

    def send(self, data: bytes) -> None:
        self.sock.sendall(data)


class LoopbackServer:
    """Accept one client and run ``script(peer)`` in a thread; errors are re-raised by join()."""

    def __init__(self, script: Callable[[Peer], None]) -> None:
        self.listener = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
        self.listener.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        self.listener.bind(("127.0.0.1", 0))
        self.listener.listen(1)
        self.port = self.listener.getsockname()[1]
        self.script = script
        self.error: BaseException | None = None
        self.thread = threading.Thread(target=self._run, daemon=True)
        self.thread.start()

    def _run(self) -> None:
        try:
            self.listener.settimeout(10)
            conn, _ = self.listener.accept()
            conn.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
            conn.settimeout(10)
            try:
                self.script(Peer(conn))
            finally:
                conn.close()
        except BaseException as e:  # noqa: BLE001 - handed to the test thread
            self.error = e
        finally:
            self.listener.close()

    def join(self) -> None:
        self.thread.join(10)
        assert not self.thread.is_alive(), "loopback script did not finish"
        if self.error is not None:
            raise self.error
