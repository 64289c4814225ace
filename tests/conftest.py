"""Shared pytest fixtures: the recorded rcssserver3d 0.7.3 data, and the servers under test.

Servers: ``server`` runs a test once on a fresh embedded simulator ("embedded") and once on a
fresh local rcssserver3d ("rcssserver3d", marker ``rcss``), both in sync mode. The local
rcssserver3d is found via ``RCSS_BIN``, ``PATH`` or the install prefix (agent/comm/rcss_local.py);
``RCSS_SERVER=host:port`` (monitor port ``RCSS_MONITOR_PORT``, default 3200) uses an external one
instead. Without any, the rcssserver3d runs skip with the reason; the header of the test run says
which applies. A failing test's report ends with the tail of the server's log (the whole log
stays in the test's tmp_path).
"""

from __future__ import annotations

import os
import socket
from collections.abc import Callable, Iterator
from pathlib import Path

import pytest

import mjsim
from agent.comm.rcss_local import LocalRcssServer, LocalServerError, find_rcssserver3d

from .servers import EMBEDDED, RCSS, ServerUnderTest, rcss_status

FIXTURES = Path(__file__).resolve().parent / "fixtures" / "rcssserver3d-0.7.3"


@pytest.fixture(scope="session")
def rcss_fixtures() -> Path:
    """Directory of the real rcssserver3d 0.7.3 recordings (see its README.txt)."""
    return FIXTURES


def pytest_report_header(config: pytest.Config) -> str:
    ok, why = rcss_status()
    return f"rcssserver3d tests: {'run' if ok else 'skipped'}: {why}"


def _external() -> ServerUnderTest:
    addr = os.environ["RCSS_SERVER"]
    host, _, port = addr.rpartition(":")
    mport = int(os.environ.get("RCSS_MONITOR_PORT", "3200"))
    try:
        socket.create_connection((host, int(port)), timeout=2.0).close()
    except (OSError, ValueError) as e:
        pytest.skip(f"RCSS_SERVER={addr} is not reachable: {e}")
    return ServerUnderTest(RCSS, host, int(port), mport)


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_makereport(item: pytest.Item, call: pytest.CallInfo[None]) -> Iterator[None]:
    """Append the tail of each local rcssserver3d's log to the report of a failing test."""
    outcome = yield
    rep = outcome.get_result()
    servers: list[LocalRcssServer] = getattr(item, "_rcss_servers", [])
    if rep.failed and servers:
        for srv in servers:
            rep.sections.append((f"rcssserver3d log ({srv.log_path}), last lines", srv.log_tail(40)))


@pytest.fixture
def start_rcss(request: pytest.FixtureRequest, tmp_path: Path) -> Iterator[Callable[..., ServerUnderTest]]:
    """``start_rcss(sync=True)`` → a fresh local rcssserver3d (free ports), stopped after the test
    whatever happens; ``sync=False`` for real-time mode. With RCSS_SERVER set: that server."""
    started: list[LocalRcssServer] = []
    request.node._rcss_servers = started

    def start(sync: bool = True) -> ServerUnderTest:
        if os.environ.get("RCSS_SERVER"):
            return _external()
        found = find_rcssserver3d()
        if found.path is None:
            if os.environ.get("RCSS_BIN"):
                pytest.fail(found.reason)
            pytest.skip(found.reason)
        srv = LocalRcssServer(found.path, sync=sync, workdir=tmp_path / f"rcssserver3d-{len(started)}")
        started.append(srv)
        try:
            srv.start()
        except LocalServerError as e:
            pytest.fail(str(e))
        return ServerUnderTest(RCSS, srv.host, srv.agent_port, srv.monitor_port, local=srv)

    try:
        yield start
    finally:
        for srv in started:
            srv.stop()


@pytest.fixture
def rcss_server(start_rcss: Callable[..., ServerUnderTest]) -> ServerUnderTest:
    """A fresh local rcssserver3d in sync mode (or RCSS_SERVER), or skip with the reason."""
    return start_rcss(sync=True)


@pytest.fixture(params=[EMBEDDED, pytest.param(RCSS, marks=pytest.mark.rcss)])
def server(request: pytest.FixtureRequest, start_rcss: Callable[..., ServerUnderTest]) -> Iterator[ServerUnderTest]:
    """Each test twice: a fresh embedded simulator and a fresh rcssserver3d, both in sync mode."""
    if request.param == EMBEDDED:
        with mjsim.start_server(sync=True, seed=0) as srv:
            yield ServerUnderTest(EMBEDDED, "127.0.0.1", srv.agent_port, srv.monitor_port, embedded=srv)
    else:
        yield start_rcss(sync=True)
