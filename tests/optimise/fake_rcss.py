"""A stand-in for the local rcssserver3d starter, for the tests of ``--server rcssserver3d`` jobs:
the embedded simulator behind the starter's interface (``NAO3D_RCSS_STARTER`` points here)."""

from __future__ import annotations

from agent.comm.embedded import EmbeddedServer


class Starter:
    """``Starter(sync=True).start()`` → host, agent_port, monitor_port; ``stop()``."""

    def __init__(self, sync: bool = True) -> None:
        self.srv = EmbeddedServer(sync=sync)
        self.host, self.agent_port, self.monitor_port = "127.0.0.1", 0, 0

    def start(self) -> Starter:
        self.srv.start()
        self.host, self.agent_port, self.monitor_port = self.srv.host, self.srv.port, self.srv.monitor_port
        return self

    def stop(self) -> None:
        self.srv.stop()
