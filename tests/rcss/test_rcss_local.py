"""agent.comm.rcss_local without a real server: discovery, the settings it writes, start/stop of a
stand-in binary (a Python script that listens on the ports it is given), and its errors."""

from __future__ import annotations

import os
import socket
import stat
import sys
from pathlib import Path

import pytest

from agent.comm.rcss_local import (
    DEFAULT_PREFIX,
    LocalRcssServer,
    LocalServerError,
    find_rcssserver3d,
    set_ruby_var,
)

SPARK_RB = """# stand-in of spark.rb
$agentPort = 3100
$agentSyncMode = false
$threadedAgentControl = true
$serverPort = 3200
$serverMultiThreadedMode = true
"""
RCSS_RB = """$recordLogfile = false
$enableRealTimeMode = true
sparkSetupServer()
"""

# listens on --agent-port and --server-port, prints its HOME's settings, exits 0 on SIGINT
FAKE = """#!{python}
import os, signal, socket, sys, time
args = sys.argv[1:]
if os.environ.get("FAKE_FAIL"):
    print("(SimSpark) cannot start: broken on purpose", flush=True)
    sys.exit(3)
ports = [int(args[args.index(f) + 1]) for f in ("--agent-port", "--server-port")]
socks = []
for p in ports:
    s = socket.socket()
    s.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
    s.bind(("", p))
    s.listen()
    socks.append(s)
dot = os.path.join(os.environ["HOME"], ".simspark")
for name in ("spark.rb", "rcssserver3d.rb"):
    print(name, open(os.path.join(dot, name)).read().replace("\\n", " | "), flush=True)
print("cwd", os.getcwd(), flush=True)
signal.signal(signal.SIGINT, lambda *a: (print("SIGINT: clean exit", flush=True), sys.exit(0)))
while True:
    time.sleep(0.1)
"""


def fake_install(root: Path) -> Path:
    """PREFIX/bin/rcssserver3d (the stand-in) and PREFIX/share/{simspark,rcssserver3d}/*.rb."""
    (root / "bin").mkdir(parents=True)
    (root / "share" / "simspark").mkdir(parents=True)
    (root / "share" / "rcssserver3d").mkdir(parents=True)
    (root / "share" / "simspark" / "spark.rb").write_text(SPARK_RB)
    (root / "share" / "rcssserver3d" / "rcssserver3d.rb").write_text(RCSS_RB)
    binary = root / "bin" / "rcssserver3d"
    binary.write_text(FAKE.format(python=sys.executable))
    binary.chmod(binary.stat().st_mode | stat.S_IXUSR)
    return binary


def test_discovery_order(tmp_path: Path) -> None:
    binary = fake_install(tmp_path / "a")
    other = fake_install(tmp_path / "b")
    env = {"RCSS_BIN": str(binary), "PATH": str(other.parent)}
    assert find_rcssserver3d(env).path == binary.resolve()
    found = find_rcssserver3d({"PATH": str(other.parent)})
    assert found.path == other.resolve() and "PATH" in found.reason
    bad = find_rcssserver3d({"RCSS_BIN": str(tmp_path / "nothing"), "PATH": str(other.parent)})
    assert bad.path is None and "not an executable" in bad.reason  # RCSS_BIN set: no fall-back
    none = find_rcssserver3d({"PATH": str(tmp_path / "empty")})
    prefixed = DEFAULT_PREFIX / "bin" / "rcssserver3d"
    if os.access(prefixed, os.X_OK):
        assert none.path == prefixed
    else:
        assert none.path is None and "install-rcssserver3d.sh" in none.reason


def test_set_ruby_var_replaces_only_that_assignment() -> None:
    text = set_ruby_var(SPARK_RB, "agentSyncMode", "true")
    assert "$agentSyncMode = true\n" in text and "$threadedAgentControl = true\n" in text
    assert text.count("\n") == SPARK_RB.count("\n")
    with pytest.raises(LocalServerError, match="no \\$missing"):
        set_ruby_var(SPARK_RB, "missing", "1")


@pytest.mark.parametrize("sync", [True, False])
def test_start_writes_settings_waits_for_ports_and_stops_cleanly(tmp_path: Path, sync: bool) -> None:
    binary = fake_install(tmp_path / "prefix")
    srv = LocalRcssServer(binary, sync=sync, workdir=tmp_path / "run")
    with srv:
        assert srv.running and srv.agent_port != srv.monitor_port
        for port in (srv.agent_port, srv.monitor_port):
            socket.create_connection(("127.0.0.1", port), timeout=2).close()
        log_path = srv.log_path
        assert log_path is not None
    assert not srv.running
    log = log_path.read_text()
    assert f"agent port {srv.agent_port}, monitor port {srv.monitor_port}" in log
    assert "$serverMultiThreadedMode = false" in log and "$threadedAgentControl = false" in log
    assert f"$agentSyncMode = {'true' if sync else 'false'}" in log
    assert f"$enableRealTimeMode = {'false' if sync else 'true'}" in log
    assert "SIGINT: clean exit" in log  # stopped with the server's own clean shutdown
    # the installed scripts are untouched
    assert (tmp_path / "prefix" / "share" / "simspark" / "spark.rb").read_text() == SPARK_RB


def test_fixed_ports_and_own_temporary_directory_removed(tmp_path: Path) -> None:
    binary = fake_install(tmp_path / "prefix")
    aport, mport = 0, 0
    with socket.socket() as a, socket.socket() as m:
        a.bind(("", 0))
        m.bind(("", 0))
        aport, mport = a.getsockname()[1], m.getsockname()[1]
    srv = LocalRcssServer(binary).start(sync=True, agent_port=aport, monitor_port=mport)
    work = srv.workdir
    assert (srv.agent_port, srv.monitor_port) == (aport, mport) and work.is_dir()
    assert srv.stop() == 0
    assert not work.exists() and srv.stop() is None  # idempotent


def test_a_server_that_exits_at_start_is_a_clear_error(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    binary = fake_install(tmp_path / "prefix")
    monkeypatch.setenv("FAKE_FAIL", "1")
    srv = LocalRcssServer(binary, workdir=tmp_path / "run")
    with pytest.raises(LocalServerError, match="exited with 3 during start-up.*broken on purpose"):
        srv.start()
    assert not srv.running


def test_missing_scripts_and_missing_binary(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    binary = fake_install(tmp_path / "prefix")
    (tmp_path / "prefix" / "share" / "rcssserver3d" / "rcssserver3d.rb").unlink()
    with pytest.raises(LocalServerError, match="rcssserver3d.rb not found"):
        LocalRcssServer(binary, workdir=tmp_path / "run").start()
    monkeypatch.setenv("RCSS_BIN", str(tmp_path / "nope"))
    with pytest.raises(LocalServerError, match="RCSS_BIN=.*not an executable"):
        LocalRcssServer()
