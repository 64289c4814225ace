"""Sockets of the server: readiness polling (epoll where there is one) and a connection with its
input and output buffers (length-prefixed frames, never cut; a slow reader skips whole ones)."""

from __future__ import annotations

import select
import selectors
import socket

from mjsim.sexp import frame


class Poller:
    """Which sockets are readable: epoll directly where there is one (less work per call than
    ``selectors``), else the platform's default selector."""

    def __init__(self) -> None:
        self._ep = select.epoll() if hasattr(select, "epoll") else None
        self._sel = None if self._ep is not None else selectors.DefaultSelector()
        self._data: dict[int, object] = {}

    def register(self, sock: socket.socket, data: object) -> None:
        if self._ep is not None:
            fd = sock.fileno()
            self._ep.register(fd, select.EPOLLIN)
            self._data[fd] = data
        else:
            assert self._sel is not None
            self._sel.register(sock, selectors.EVENT_READ, data)

    def unregister(self, sock: socket.socket) -> None:
        """Forget ``sock`` (before closing it); KeyError/ValueError when it is not known."""
        if self._ep is not None:
            fd = sock.fileno()
            del self._data[fd]
            try:
                self._ep.unregister(fd)
            except OSError as e:
                raise ValueError(str(e)) from e
        else:
            assert self._sel is not None
            self._sel.unregister(sock)

    def ready(self, timeout: float) -> list[object]:
        """The data of every readable socket (waits at most ``timeout`` seconds)."""
        if self._ep is not None:
            data = self._data
            return [data[fd] for fd, _ in self._ep.poll(max(timeout, 0.0)) if fd in data]
        assert self._sel is not None
        return [key.data for key, _ in self._sel.select(timeout)]

    def close(self) -> None:
        if self._ep is not None:
            self._ep.close()
        elif self._sel is not None:
            self._sel.close()


class Client:
    """One TCP connection (agent or monitor)."""

    def __init__(self, sock: socket.socket, index: int) -> None:
        self.sock = sock
        self.index = index
        self.inbuf = bytearray()
        self.outbuf = bytearray()
        self.closed = False

    def queue(self, payload: str, skip_if_busy: bool = True) -> bool:
        """Queue one message; a slow reader skips whole messages (never cut) unless
        ``skip_if_busy`` is False (sync mode: every perception must arrive)."""
        if self.closed:
            return False
        if self.outbuf:
            if skip_if_busy:
                return False
            self.outbuf += frame(payload)
            return True
        # nothing queued: send at once, keep what the socket does not take
        data = frame(payload)
        try:
            n = self.sock.send(data)
        except (BlockingIOError, InterruptedError):
            n = 0
        except OSError:
            self.closed = True
            return True
        if n < len(data):
            self.outbuf += data[n:]
        return True

    def flush(self) -> None:
        if self.closed or not self.outbuf:
            return
        try:
            n = self.sock.send(self.outbuf)
            del self.outbuf[:n]
        except (BlockingIOError, InterruptedError):
            pass
        except OSError:
            self.closed = True
