"""Start and stop a local rcssserver3d (SimSpark 0.3.2 / rcssserver3d 0.7.3) for tests and scripts.

Standard library only. Each server gets its own directory used as ``HOME``: the installed
``spark.rb`` and ``rcssserver3d.rb`` are copied into its ``~/.simspark`` (the server prefers those
user copies) with the project's settings, so several servers run side by side with their own
modes, on their own ports, without touching the installation::

    with LocalRcssServer(sync=True) as srv:       # free ports, sync mode
        run_walk(spec, srv.host, srv.agent_port, srv.monitor_port)

The binary is found by :func:`find_rcssserver3d`: ``RCSS_BIN``, else ``rcssserver3d`` on
``PATH``, else the install prefix ``/opt/rcssserver3d`` (scripts/install-rcssserver3d.sh).
"""

from __future__ import annotations

import os
import re
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from types import TracebackType

#: where scripts/install-rcssserver3d.sh installs by default
DEFAULT_PREFIX = Path("/opt/rcssserver3d")
BINARY = "rcssserver3d"


class LocalServerError(RuntimeError):
    """rcssserver3d could not be found, configured or started."""


@dataclass(frozen=True)
class Discovery:
    """Result of looking for the binary: ``path`` (None if not found) and how it was found or why not."""

    path: Path | None
    reason: str


def _executable(p: Path) -> bool:
    return p.is_file() and os.access(p, os.X_OK)


def find_rcssserver3d(env: Mapping[str, str] | None = None) -> Discovery:
    """Look for rcssserver3d: ``RCSS_BIN`` (must be valid when set), ``PATH``, then the prefix."""
    env = os.environ if env is None else env
    explicit = env.get("RCSS_BIN")
    if explicit:
        p = Path(explicit).expanduser()
        if _executable(p):
            return Discovery(p.resolve(), f"RCSS_BIN={explicit}")
        return Discovery(None, f"RCSS_BIN={explicit} is not an executable file")
    on_path = shutil.which(BINARY, path=env.get("PATH", os.defpath))
    if on_path:
        return Discovery(Path(on_path).resolve(), f"{BINARY} on PATH ({on_path})")
    p = DEFAULT_PREFIX / "bin" / BINARY
    if _executable(p):
        return Discovery(p, f"install prefix {DEFAULT_PREFIX}")
    return Discovery(None, f"no rcssserver3d: RCSS_BIN unset, none on PATH, none in {DEFAULT_PREFIX}/bin "
                           "(install it with scripts/install-rcssserver3d.sh)")


def free_port() -> int:
    """A TCP port nobody listens on right now (the server binds it a moment later)."""
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("", 0))
        return int(s.getsockname()[1])


def set_ruby_var(text: str, name: str, value: str) -> str:
    """Replace the top-level assignment ``$name = ...`` in a SimSpark Ruby script (it must exist)."""
    pattern = re.compile(rf"^\${re.escape(name)}\s*=.*$", re.MULTILINE)
    new, n = pattern.subn(f"${name} = {value}", text)
    if n == 0:
        raise LocalServerError(f"no ${name} assignment in the script")
    return new


def settings(sync: bool) -> dict[str, dict[str, str]]:
    """The project's settings per script: single-threaded; sync mode = agent sync, no real time."""
    return {
        "spark.rb": {"serverMultiThreadedMode": "false", "threadedAgentControl": "false",
                     "agentSyncMode": "true" if sync else "false"},
        "rcssserver3d.rb": {"enableRealTimeMode": "false" if sync else "true"},
    }


def installed_scripts(binary: Path) -> dict[str, Path]:
    """The installed spark.rb and rcssserver3d.rb next to ``binary`` (PREFIX/share/...)."""
    share = binary.resolve().parent.parent / "share"
    found = {"spark.rb": share / "simspark" / "spark.rb",
             "rcssserver3d.rb": share / "rcssserver3d" / "rcssserver3d.rb"}
    for name, p in found.items():
        if not p.is_file():
            raise LocalServerError(f"{name} not found at {p} (is {binary} an installed rcssserver3d?)")
    return found


def _die_with_parent() -> None:
    """In the child before exec (Linux): SIGKILL it when the thread that started it dies, so a
    killed test run leaves no server behind (in sync mode an idle one spins at full CPU)."""
    try:
        import ctypes

        ctypes.CDLL(None, use_errno=True).prctl(1, signal.SIGKILL)  # PR_SET_PDEATHSIG
    except (OSError, AttributeError):
        pass


def _accepts(host: str, port: int) -> bool:
    try:
        socket.create_connection((host, port), timeout=0.5).close()
        return True
    except OSError:
        return False


class LocalRcssServer:
    """A local rcssserver3d process: ``start()`` waits until both ports accept, ``stop()`` ends it.

    ``agent_port``/``monitor_port`` 0 pick free ports. ``workdir`` (default: a new temporary
    directory, removed by :meth:`stop` unless ``keep``) holds the ``HOME`` with its ``.simspark``
    settings and ``rcssserver3d.log`` (stdout and stderr of the server).
    """

    def __init__(self, binary: Path | str | None = None, *, sync: bool = True, agent_port: int = 0,
                 monitor_port: int = 0, workdir: Path | str | None = None, keep: bool = False,
                 startup_timeout: float = 30.0) -> None:
        if binary is None:
            found = find_rcssserver3d()
            if found.path is None:
                raise LocalServerError(found.reason)
            binary = found.path
        self.binary = Path(binary)
        self.sync, self.agent_port, self.monitor_port = sync, agent_port, monitor_port
        self.host = "127.0.0.1"
        self._workdir = Path(workdir) if workdir is not None else None
        self._own_workdir = workdir is None
        self.keep = keep
        self.startup_timeout = startup_timeout
        self.proc: subprocess.Popen[bytes] | None = None
        self.log_path: Path | None = None

    @property
    def workdir(self) -> Path:
        if self._workdir is None:
            self._workdir = Path(tempfile.mkdtemp(prefix="rcssserver3d-"))
        return self._workdir

    def configure(self) -> Path:
        """Write ``HOME/.simspark/{spark,rcssserver3d}.rb`` with the settings; return HOME."""
        home = self.workdir / "home"
        dot = home / ".simspark"
        dot.mkdir(parents=True, exist_ok=True)
        for name, src in installed_scripts(self.binary).items():
            text = src.read_text(encoding="utf-8")
            for var, value in settings(self.sync)[name].items():
                text = set_ruby_var(text, var, value)
            (dot / name).write_text(text, encoding="utf-8")
        return home

    def start(self, sync: bool | None = None, agent_port: int | None = None,
              monitor_port: int | None = None) -> LocalRcssServer:
        """Start the server (optionally overriding the constructor's mode and ports)."""
        if self.proc is not None:
            raise LocalServerError("already started")
        if sync is not None:
            self.sync = sync
        if agent_port is not None:
            self.agent_port = agent_port
        if monitor_port is not None:
            self.monitor_port = monitor_port
        pick = self.agent_port == 0 or self.monitor_port == 0
        home = self.configure()
        last = ""
        for _attempt in range(3 if pick else 1):  # a picked free port may be taken in between
            aport = self.agent_port or free_port()
            mport = self.monitor_port or free_port()
            while mport == aport:
                mport = free_port()
            last = self._launch(home, aport, mport)
            if not last:
                self.agent_port, self.monitor_port = aport, mport
                return self
        raise LocalServerError(last)

    def _launch(self, home: Path, aport: int, mport: int) -> str:
        """Run the binary on these ports; '' once both accept, else why not (process stopped)."""
        self.log_path = self.workdir / "rcssserver3d.log"
        log = self.log_path.open("ab")
        log.write(f"== {self.binary} agent port {aport}, monitor port {mport}, "
                  f"{'sync' if self.sync else 'real-time'} mode\n".encode())
        log.flush()
        env = dict(os.environ, HOME=str(home))
        # cwd: the server first looks for its scripts in ../../ of the working directory
        self.proc = subprocess.Popen([str(self.binary), "--agent-port", str(aport), "--server-port", str(mport)],
                                     cwd=home / ".simspark", env=env, stdin=subprocess.DEVNULL,
                                     stdout=log, stderr=subprocess.STDOUT,
                                     preexec_fn=_die_with_parent if sys.platform == "linux" else None)
        log.close()
        deadline = time.monotonic() + self.startup_timeout
        while time.monotonic() < deadline:
            if self.proc.poll() is not None:
                why = f"rcssserver3d exited with {self.proc.returncode} during start-up: {self.log_tail(5)}"
                self.proc = None
                return why
            if _accepts(self.host, aport) and _accepts(self.host, mport):
                return ""
            time.sleep(0.1)
        self._terminate()
        return f"rcssserver3d did not accept on ports {aport}/{mport} within {self.startup_timeout:.0f} s: " \
               f"{self.log_tail(5)}"

    def log_tail(self, lines: int = 50) -> str:
        """The last ``lines`` lines of the server's log ('' before start)."""
        if self.log_path is None or not self.log_path.exists():
            return ""
        text = self.log_path.read_bytes()[-200_000:].decode("utf-8", "replace")
        return "\n".join(text.splitlines()[-lines:])

    @property
    def running(self) -> bool:
        return self.proc is not None and self.proc.poll() is None

    def _terminate(self, timeout: float = 5.0) -> int | None:
        """SIGINT (the server's own clean shutdown; it catches SIGTERM through Ruby and never acts on
        it), then SIGKILL."""
        proc, self.proc = self.proc, None
        if proc is None:
            return None
        if proc.poll() is None:
            proc.send_signal(signal.SIGINT)
            try:
                proc.wait(timeout=timeout)
            except subprocess.TimeoutExpired:
                pass
        if proc.poll() is None:
            proc.kill()
            proc.wait()
        return proc.returncode

    def stop(self) -> int | None:
        """Stop the server (idempotent); remove an own temporary workdir unless ``keep``."""
        rc = self._terminate()
        if self._own_workdir and not self.keep and self._workdir is not None:
            shutil.rmtree(self._workdir, ignore_errors=True)
            self._workdir = None
            self.log_path = None
        return rc

    def __enter__(self) -> LocalRcssServer:
        return self.start() if self.proc is None else self

    def __exit__(self, t: type[BaseException] | None, e: BaseException | None, tb: TracebackType | None) -> None:
        self.stop()


def main(argv: list[str] | None = None) -> int:
    """``python -m agent.comm.rcss_local [--realtime] [--agent-port N] [--monitor-port M]``: run one
    server with the project's settings until Ctrl-C (or SIGTERM)."""
    import argparse

    ap = argparse.ArgumentParser(prog="python -m agent.comm.rcss_local", description=main.__doc__)
    ap.add_argument("--realtime", action="store_true", help="real-time mode (default: sync mode)")
    ap.add_argument("--agent-port", type=int, default=3100, help="0 picks a free port")
    ap.add_argument("--monitor-port", type=int, default=3200, help="0 picks a free port")
    ap.add_argument("--keep", action="store_true", help="keep the working directory with the log")
    a = ap.parse_args(argv)
    try:
        srv = LocalRcssServer(sync=not a.realtime, agent_port=a.agent_port, monitor_port=a.monitor_port,
                              keep=a.keep).start()
    except LocalServerError as e:
        print(f"error: {e}", file=sys.stderr)
        return 1
    signal.signal(signal.SIGTERM, lambda *_: sys.exit(0))
    print(f"rcssserver3d {srv.binary} in {'real-time' if a.realtime else 'sync'} mode: agents on "
          f"{srv.host}:{srv.agent_port}, monitor on {srv.host}:{srv.monitor_port}; log {srv.log_path}", flush=True)
    try:
        while srv.running:
            time.sleep(0.5)
        print(f"rcssserver3d stopped: {srv.log_tail(5)}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        return 0
    finally:
        srv.stop()


__all__ = ["DEFAULT_PREFIX", "Discovery", "LocalRcssServer", "LocalServerError", "find_rcssserver3d",
           "free_port", "installed_scripts", "set_ruby_var", "settings"]


if __name__ == "__main__":
    raise SystemExit(main())
