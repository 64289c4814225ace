"""Start the embedded simulator (mjsim) as a child process and talk to it over TCP.

``agent`` never imports ``mjsim``: the simulator runs as ``python -m mjsim`` on free ports and
the agent connects to it like to any rcssserver3d.
"""

from __future__ import annotations

import re
import subprocess
import sys
import threading
import time
from collections import deque
from types import TracebackType

from agent.errors import ConnectError

_READY = re.compile(r"agents on ([\d.]+):(\d+), monitor on ([\d.]+):(\d+)")


class EmbeddedServer:
    """``with EmbeddedServer(sync=True) as srv:`` → ``srv.host``, ``srv.port``, ``srv.monitor_port``."""

    def __init__(self, sync: bool = True, seed: int = 0, startup_timeout: float = 60.0,
                 noise: bool = True) -> None:
        self.sync, self.seed, self.startup_timeout, self.noise = sync, seed, startup_timeout, noise
        self.proc: subprocess.Popen[str] | None = None
        self.host = "127.0.0.1"
        self.port = 0
        self.monitor_port = 0
        self.log: deque[str] = deque(maxlen=50)  # the simulator's last output lines

    def start(self) -> EmbeddedServer:
        cmd = [sys.executable, "-m", "mjsim", "--agent-port", "0", "--monitor-port", "0",
               "--seed", str(self.seed)]
        cmd += ["--sync", "--no-realtime"] if self.sync else ["--realtime"]
        if not self.noise:
            cmd.append("--no-noise")
        self.proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        deadline = time.monotonic() + self.startup_timeout
        assert self.proc.stdout is not None
        seen: list[str] = []
        while time.monotonic() < deadline:
            line = self.proc.stdout.readline()
            if not line:
                break
            seen.append(line.strip())
            m = _READY.search(line)
            if m:
                self.host, self.port, self.monitor_port = m.group(1), int(m.group(2)), int(m.group(4))
                # keep reading its output (a full pipe would block the simulator); keep the tail
                threading.Thread(target=self._drain, daemon=True).start()
                return self
        self.stop()
        raise ConnectError("embedded simulator did not start: " + (" | ".join(seen[-3:]) or "no output"))

    def _drain(self) -> None:
        assert self.proc is not None and self.proc.stdout is not None
        for line in self.proc.stdout:
            self.log.append(line.rstrip())

    def stop(self) -> None:
        if self.proc is not None and self.proc.poll() is None:
            self.proc.terminate()
            try:
                self.proc.wait(timeout=10)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()
        self.proc = None

    def __enter__(self) -> EmbeddedServer:
        return self.start()

    def __exit__(self, t: type[BaseException] | None, e: BaseException | None, tb: TracebackType | None) -> None:
        self.stop()
