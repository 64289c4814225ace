"""Connection against a loopback server: framing edge cases, handshake, sync cycle, counters."""

from __future__ import annotations

import logging
import socket
import struct
import threading
import time
from pathlib import Path

import pytest
from agent_loopback import LoopbackServer, Peer, frame, load_tsv

from agent.cli import main
from agent.comm.connection import Connection
from agent.comm.parse import parse_sexprs
from agent.errors import ConnectError, CycleTimeout, FrameTooLarge, HandshakeError, ServerClosed

GS0 = b"(GS (sl 0) (sr 0) (t 0.00) (pm BeforeKickOff))"


def percept(t: float, gs: bytes = GS0) -> bytes:
    return (b"(time (now %.2f))" % t) + gs + b"(GYR (n torso) (rt 0.00 0.00 0.00))" \
        b"(ACC (n torso) (a 0.00 0.00 9.81))(HJ (n hj1) (ax 1.00))"


def conn_for(server: LoopbackServer, **kw: object) -> Connection:
    return Connection("127.0.0.1", server.port, timeout=5.0, retries=0, **kw)  # type: ignore[arg-type]


def test_one_byte_reads() -> None:
    data = frame(percept(1.0)) + frame(percept(1.02))

    def script(peer: Peer) -> None:
        for i in range(len(data)):
            peer.send(data[i : i + 1])
            time.sleep(0.0005)
        peer.read_frame()  # wait for the client to finish

    srv = LoopbackServer(script)
    with conn_for(srv, drop_stale=False) as c:
        assert c.receive().time == 1.0
        assert c.receive().time == 1.02
        c.send("(syn)")
    srv.join()


def test_many_frames_in_one_read_sync_mode_keeps_all() -> None:
    def script(peer: Peer) -> None:
        peer.send(b"".join(frame(percept(2 + i * 0.02)) for i in range(10)))
        peer.read_frame()

    srv = LoopbackServer(script)
    with conn_for(srv, sync_mode=True) as c:
        times = [c.receive().time for _ in range(10)]
        c.send("(syn)")
    srv.join()
    assert times == pytest.approx([2 + i * 0.02 for i in range(10)])
    assert c.stats.received == 10 and c.stats.lost == 0 and c.stats.late == 0


def test_real_time_mode_skips_stale_and_counts_late(caplog: pytest.LogCaptureFixture) -> None:
    sent = threading.Event()

    def script(peer: Peer) -> None:
        peer.send(b"".join(frame(percept(3 + i * 0.02)) for i in range(4)))
        sent.set()
        peer.read_frame()

    srv = LoopbackServer(script)
    with caplog.at_level(logging.WARNING), conn_for(srv) as c:
        assert sent.wait(10)  # all four frames are waiting in our socket
        p = c.receive()
        c.send("(syn)")
    srv.join()
    assert p.time == pytest.approx(3.06)
    assert c.stats.late == 3
    assert "late" in caplog.text


def test_lost_cycles_counted(caplog: pytest.LogCaptureFixture) -> None:
    def script(peer: Peer) -> None:
        for t in (5.00, 5.02, 5.08, 5.10, 5.13):
            peer.send(frame(percept(t)))
            peer.read_frame()

    srv = LoopbackServer(script)
    with caplog.at_level(logging.WARNING), conn_for(srv, sync_mode=True) as c:
        for _ in range(5):
            c.receive()
            c.end_cycle()
    srv.join()
    assert c.stats.lost == 2  # 5.02 -> 5.08 skips two cycles; a 0.03 step is rounding jitter
    assert "lost 2 cycle" in caplog.text


def test_over_cap_length_closes_without_allocating() -> None:
    def script(peer: Peer) -> None:
        peer.send(struct.pack(">I", 2**31) + b"(time")
        try:
            peer.read_frame()
        except (EOFError, OSError):
            pass

    srv = LoopbackServer(script)
    c = conn_for(srv, max_frame=1 << 20).connect()
    with pytest.raises(FrameTooLarge) as e:
        c.receive()
    assert e.value.length == 2**31 and e.value.cap == 1 << 20
    assert not c.connected
    srv.join()


def test_close_mid_frame_raises_server_closed() -> None:
    def script(peer: Peer) -> None:
        peer.send(frame(percept(1.0))[:-5])

    srv = LoopbackServer(script)
    c = conn_for(srv).connect()
    with pytest.raises(ServerClosed, match="middle of a frame"):
        c.receive()
    srv.join()
    with pytest.raises(ServerClosed):
        c.receive()


def test_clean_close_raises_server_closed() -> None:
    srv = LoopbackServer(lambda peer: None)
    c = conn_for(srv).connect()
    with pytest.raises(ServerClosed):
        c.receive()
    srv.join()


def test_receive_timeout() -> None:
    def script(peer: Peer) -> None:
        try:
            peer.read_frame()
        except EOFError:
            pass

    srv = LoopbackServer(script)
    c = conn_for(srv).connect()
    with pytest.raises(CycleTimeout):
        c.receive(timeout=0.05)
    c.close()
    srv.join()


def test_connect_retries_then_connect_error() -> None:
    s = socket.socket()
    s.bind(("127.0.0.1", 0))
    port = s.getsockname()[1]
    s.close()  # nothing listens there now
    c = Connection("127.0.0.1", port, retries=2, retry_delay=0.01, connect_timeout=0.5)
    with pytest.raises(ConnectError, match="after 3 attempts"):
        c.connect()


def test_handshake_and_sync_cycle(rcss_fixtures: Path) -> None:
    """Replays the recorded sync run: scene, first percept, init + syn, then (syn) every cycle."""
    recv = [m for _, m in load_tsv(rcss_fixtures / "sync/sync2_L_recv.txt")][:8]
    got: list[bytes] = []

    def script(peer: Peer) -> None:
        got.append(peer.read_frame())  # scene: nothing is sent before it
        for msg in recv:
            peer.send(frame(msg))
            got.append(peer.read_frame())

    srv = LoopbackServer(script)
    c = conn_for(srv, sync_mode=True)
    with c:
        p = c.handshake(robot_type=0, unum=1, team="SyncL")
        assert p.game_state.unum == 1 and p.game_state.side == "left"
        for _ in range(len(recv) - c.stats.received):
            c.step("(he1 0)")
        c.end_cycle("(he1 0)")
    srv.join()
    assert parse_sexprs(got[0]) == [("scene", "rsg/agent/nao/nao_hetero.rsg", "0")]
    assert parse_sexprs(got[1]) == [("init", ("unum", "1"), ("teamname", "SyncL")), ("syn",)]
    assert all(g.endswith(b"(syn)") for g in got[1:])  # one (syn) per received percept
    assert len(got) == len(recv) + 1


def test_handshake_refused_init() -> None:
    def script(peer: Peer) -> None:
        peer.read_frame()
        for i in range(4):  # GS never carries the uniform number: init was refused
            peer.send(frame(percept(1 + 0.02 * i)))
            peer.read_frame()

    srv = LoopbackServer(script)
    with pytest.raises(HandshakeError), conn_for(srv, sync_mode=True) as c:
        c.handshake(unum=3, team="X", max_cycles=3)
    srv.join()


def test_cli_ping_ok_and_failure(capsys: pytest.CaptureFixture[str]) -> None:
    gs_init = b"(GS (unum 2) (team right) (sl 0) (sr 0) (t 0.00) (pm BeforeKickOff))"

    def script(peer: Peer) -> None:
        peer.read_frame()
        peer.send(frame(percept(1.0)))
        peer.read_frame()
        peer.send(frame(percept(1.02, gs_init)))
        for i in range(3):
            peer.read_frame()
            peer.send(frame(percept(1.04 + 0.02 * i)))

    srv = LoopbackServer(script)
    rc = main(["ping", "--port", str(srv.port), "--sync", "--cycles", "3", "--unum", "2"])
    srv.join()
    out = capsys.readouterr().out
    assert rc == 0 and "unum 2 side right" in out
    rc = main(["ping", "--port", "1", "--retries", "0"])
    err = capsys.readouterr().err
    assert rc == 1 and err.count("\n") == 1 and "ConnectError" in err


def test_skipped_stale_frame_keeps_unum() -> None:
    """The GS with (unum)(team) comes once; skipping stale frames must not lose it."""
    gs_init = b"(GS (unum 5) (team left) (sl 0) (sr 0) (t 0.00) (pm BeforeKickOff))"
    sent = threading.Event()

    def script(peer: Peer) -> None:
        peer.send(frame(percept(1.0)))
        peer.read_frame()
        peer.send(frame(percept(1.02, gs_init)) + frame(percept(1.04)) + frame(percept(1.06)))
        sent.set()
        peer.read_frame()

    srv = LoopbackServer(script)
    with conn_for(srv) as c:
        c.receive()
        c.send("(he1 0)")
        assert sent.wait(10)  # the three frames are waiting in our socket
        p = c.receive()
        c.send("(he1 0)")
        assert (c.unum, c.side) == (5, "left") and p.time == pytest.approx(1.06)
        assert p.game_state.unum is None and c.stats.late == 2
        assert c.stats.lost == 0  # the time gap is explained by the skipped frames
    srv.join()


def test_malformed_perception_raises_or_is_skipped_with_syn() -> None:
    got: list[bytes] = []

    def script(peer: Peer) -> None:
        peer.send(frame(b"(time (now 1.00)"))  # cut short
        got.append(peer.read_frame())  # the (syn) for the skipped one
        peer.send(frame(percept(1.02)))
        got.append(peer.read_frame())

    srv = LoopbackServer(script)
    with conn_for(srv, sync_mode=True, skip_malformed=True) as c:
        p = c.receive()
        c.end_cycle()
    srv.join()
    assert p.time == pytest.approx(1.02) and c.stats.malformed == 1 and got == [b"(syn)"] * 2

    from agent.errors import ParseError

    srv = LoopbackServer(lambda peer: peer.send(frame(b"(time")))
    with pytest.raises(ParseError), conn_for(srv) as c:
        c.receive()
    srv.join()
