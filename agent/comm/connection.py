"""TCP connection to rcssserver3d's agent port: connect, handshake, per-cycle receive/send."""

from __future__ import annotations

import logging
import socket
import time
from collections import deque
from dataclasses import dataclass

from agent.comm.commands import init
from agent.comm.commands import scene as scene_cmd
from agent.comm.commands import syn as syn_cmd
from agent.comm.frames import DEFAULT_MAX_FRAME, FrameReader, encode_frame
from agent.comm.parse import parse_perception
from agent.comm.perception import Perception
from agent.errors import (
    ConnectError,
    CycleTimeout,
    FrameTooLarge,
    HandshakeError,
    ParseError,
    ServerClosed,
)

log = logging.getLogger(__name__)

#: Server cycle (agent step) in seconds.
CYCLE = 0.02
_RECV_CHUNK = 65536


@dataclass(frozen=True, slots=True)
class CycleStats:
    """Counters: perceptions received (parsed), cycles lost (server time gaps: never sent or
    skipped by the server), late (perceptions that piled up and were skipped by us), malformed
    (perceptions that did not parse and were skipped, with ``skip_malformed``)."""

    received: int
    lost: int
    late: int
    malformed: int = 0


def open_socket(
    host: str, port: int, *, timeout: float = 2.0, retries: int = 5, retry_delay: float = 0.5
) -> socket.socket:
    """Connect a TCP socket, trying ``retries + 1`` times; raise :class:`ConnectError` at the end."""
    if retries < 0:
        raise ValueError("retries must be >= 0")
    last: OSError | None = None
    for attempt in range(retries + 1):
        try:
            sock = socket.create_connection((host, port), timeout=timeout)
        except OSError as e:
            last = e
            log.debug("connect %s:%d attempt %d failed: %s", host, port, attempt + 1, e)
            if attempt < retries:
                time.sleep(retry_delay)
            continue
        sock.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
        return sock
    raise ConnectError(f"cannot connect to {host}:{port} after {retries + 1} attempts: {last}")


class FramedSocket:
    """Length-prefixed frames over a connected socket, with the frame-size cap."""

    def __init__(self, sock: socket.socket, max_frame: int = DEFAULT_MAX_FRAME) -> None:
        self.sock: socket.socket | None = sock
        self.reader = FrameReader(max_frame)
        self.frames: deque[bytes] = deque()

    def send(self, payload: bytes | str) -> None:
        """Send one frame; a dead peer raises :class:`ServerClosed`."""
        if self.sock is None:
            raise ServerClosed("connection is closed")
        try:
            self.sock.sendall(encode_frame(payload))
        except OSError as e:
            self.close()
            raise ServerClosed(f"server closed the connection ({e})") from None

    def _fill(self, timeout: float | None) -> None:
        """Read once from the socket into the frame queue (blocking up to ``timeout``)."""
        if self.sock is None:
            raise ServerClosed("connection is closed")
        self.sock.settimeout(timeout)
        try:
            data = self.sock.recv(_RECV_CHUNK)
        except (TimeoutError, BlockingIOError):  # timeout 0 makes the socket non-blocking: EAGAIN
            raise CycleTimeout(f"no data from the server within {timeout} s") from None
        except OSError as e:
            self.close()
            raise ServerClosed(f"server closed the connection ({e})") from None
        if not data:
            mid = self.reader.in_frame
            self.close()
            raise ServerClosed(
                "server closed the connection" + (" in the middle of a frame" if mid else "")
            )
        try:
            self.frames.extend(self.reader.feed(data))
        except FrameTooLarge:
            self.close()
            raise

    def recv(self, timeout: float | None) -> bytes:
        """Next complete frame payload; waits at most ``timeout`` seconds overall."""
        deadline = None if timeout is None else time.monotonic() + timeout
        while not self.frames:
            left = None if deadline is None else max(0.0, deadline - time.monotonic())
            self._fill(left)
        return self.frames.popleft()

    def drain(self) -> None:
        """Move everything already readable into the frame queue without blocking."""
        if self.sock is None:
            return
        while True:
            try:
                self.sock.setblocking(False)
                data = self.sock.recv(_RECV_CHUNK)
            except (BlockingIOError, InterruptedError):
                return
            except OSError:
                return
            finally:
                if self.sock is not None:
                    self.sock.setblocking(True)
            if not data:
                return  # the close is reported by the next blocking read
            try:
                self.frames.extend(self.reader.feed(data))
            except FrameTooLarge:
                self.close()
                raise

    def close(self) -> None:
        """Close the socket (idempotent)."""
        sock, self.sock = self.sock, None
        if sock is not None:
            try:
                sock.shutdown(socket.SHUT_RDWR)
            except OSError:
                pass
            sock.close()


class Connection:
    """An agent's connection to rcssserver3d (port 3100).

    ``sync_mode=True`` sends ``(syn)`` after the commands of every cycle (server started with
    ``$agentSyncMode = true``). In real-time mode, perceptions that piled up while the agent was
    busy are skipped (``drop_stale``) and counted as late; gaps in the server time count as lost.
    """

    def __init__(
        self,
        host: str = "127.0.0.1",
        port: int = 3100,
        *,
        sync_mode: bool = False,
        timeout: float = 5.0,
        connect_timeout: float = 2.0,
        retries: int = 5,
        retry_delay: float = 0.5,
        max_frame: int = DEFAULT_MAX_FRAME,
        drop_stale: bool | None = None,
        skip_malformed: bool = False,
    ) -> None:
        self.host = host
        self.port = port
        self.sync_mode = sync_mode
        self.timeout = timeout
        self.connect_timeout = connect_timeout
        self.retries = retries
        self.retry_delay = retry_delay
        self.max_frame = max_frame
        self.drop_stale = (not sync_mode) if drop_stale is None else drop_stale
        self.skip_malformed = skip_malformed
        self._io: FramedSocket | None = None
        self._received = self._lost = self._late = self._malformed = 0
        self._last_time: float | None = None
        self.last: Perception | None = None
        #: Our uniform number and side once a GS has carried them (it does so only once).
        self.unum: int | None = None
        self.side: str | None = None

    # -- lifecycle ------------------------------------------------------------------------
    def connect(self) -> Connection:
        """Open the TCP connection (bounded retries); returns self."""
        if self._io is not None:
            return self
        sock = open_socket(
            self.host,
            self.port,
            timeout=self.connect_timeout,
            retries=self.retries,
            retry_delay=self.retry_delay,
        )
        self._io = FramedSocket(sock, self.max_frame)
        log.info("connected to %s:%d (sync mode %s)", self.host, self.port, self.sync_mode)
        return self

    @property
    def connected(self) -> bool:
        """True while the socket is open."""
        return self._io is not None and self._io.sock is not None

    def close(self) -> None:
        """Close the connection (the server then removes the robot). Idempotent."""
        if self._io is not None:
            self._io.close()
            self._io = None
            log.info("connection closed (%s)", self.stats)

    def __enter__(self) -> Connection:
        return self.connect()

    def __exit__(self, *exc: object) -> None:
        self.close()

    # -- handshake ------------------------------------------------------------------------
    def handshake(
        self,
        robot_type: int = 0,
        unum: int = 0,
        team: str = "nao3d",
        *,
        wait_init: bool = True,
        max_cycles: int = 20,
    ) -> Perception:
        """Send ``scene``, wait for the first perception, send ``init``.

        With ``wait_init`` it keeps cycling (no commands) until a GS carries our uniform number
        and side (then in ``self.unum``, ``self.side``), at most ``max_cycles`` perceptions, and
        raises :class:`HandshakeError` if the server never confirms (team name refused, number
        taken, …). Returns the last perception received.
        """
        scene = scene_cmd(robot_type)
        init_cmd = init(unum, team)
        self.connect()
        self.send(scene)
        first = self.receive(timeout=max(self.timeout, 5.0))
        self.send(init_cmd, syn_cmd() if self.sync_mode else "")
        if not wait_init:
            return first
        for _ in range(max_cycles):
            p = self.receive()
            if self.unum is not None:
                log.info("init done: unum %s side %s", self.unum, self.side)
                return p
            self.end_cycle()
        raise HandshakeError(
            f"server did not confirm (init (unum {unum}) (teamname {team})) within "
            f"{max_cycles} cycles (team name refused, number taken or robot type rule?)"
        )

    # -- per cycle ------------------------------------------------------------------------
    def send(self, *commands: str) -> None:
        """Send the given command strings as one frame (nothing is added)."""
        if self._io is None:
            raise ServerClosed("not connected")
        payload = "".join(commands)
        if payload:
            self._io.send(payload)

    def end_cycle(self, *commands: str) -> None:
        """Send this cycle's commands, plus ``(syn)`` in sync mode."""
        if self.sync_mode:
            self.send(*commands, syn_cmd())
        else:
            self.send(*commands)

    def receive(self, timeout: float | None = None) -> Perception:
        """Wait for the next perception (raises CycleTimeout, ServerClosed, ProtocolError).

        With ``skip_malformed`` a perception that does not parse is logged, counted and skipped
        (in sync mode its ``(syn)`` is sent, so the server goes on) instead of raising.
        """
        if self._io is None:
            raise ServerClosed("not connected")
        io = self._io
        while True:
            payload = io.recv(self.timeout if timeout is None else timeout)
            skipped = 0
            if self.drop_stale:
                io.drain()
                if io.frames:
                    skipped = len(io.frames)
                    self._late += skipped
                    log.warning("agent is late: skipping %d stale perception(s)", skipped)
                    while io.frames:
                        if b"(unum " in payload:  # the one GS that tells our number: keep it
                            try:
                                self._note_gs(parse_perception(payload))
                            except ParseError:
                                pass
                        payload = io.frames.popleft()
            try:
                p = parse_perception(payload)
            except ParseError as e:
                if not self.skip_malformed:
                    raise
                self._malformed += 1
                log.warning("skipping a malformed perception (%d so far): %s", self._malformed, e)
                if self.sync_mode:
                    self.send(syn_cmd())
                continue
            self._note_gs(p)
            self._count(p, skipped)
            self.last = p
            return p

    def _note_gs(self, p: Perception) -> None:
        gs = p.game_state
        if gs is not None and gs.unum is not None:
            self.unum, self.side = gs.unum, gs.side

    def step(self, *commands: str, timeout: float | None = None) -> Perception:
        """``end_cycle(*commands)`` then ``receive()``: the agent's main-loop call."""
        self.end_cycle(*commands)
        return self.receive(timeout)

    def _count(self, p: Perception, skipped: int = 0) -> None:
        """Count the perception; a time gap not explained by skipped stale ones is lost."""
        self._received += 1
        t = p.time
        if t is not None and self._last_time is not None:
            dt = t - self._last_time
            missed = round(dt / CYCLE) - 1 - skipped if dt > 1.75 * CYCLE else 0
            if missed > 0:
                self._lost += missed
                log.warning("lost %d cycle(s): server time %.2f -> %.2f", missed,
                            self._last_time, t)
        if t is not None:
            self._last_time = t

    @property
    def stats(self) -> CycleStats:
        """Counters so far."""
        return CycleStats(self._received, self._lost, self._late, self._malformed)
